#include "policies/binary_file.hpp"

#include <fstream>
#include <iterator>

#include <xxhash.h>

#include "engine/atomic_file.hpp"

namespace swarmsim::policies::binary {

void put_floats(std::string& out, const float* v, std::size_t n) {
  out.append(reinterpret_cast<const char*>(v), n * sizeof(float));
}

void put_block(std::string& out, const std::string& block) {
  put(out, std::uint64_t(block.size()));
  out += block;
}

void write_checked(const std::string& path, std::string out) {
  put(out, std::uint64_t(XXH3_64bits(out.data(), out.size())));
  engine::write_file_atomic(path, out);
}

std::string read_magic(const std::string& path, const char (&magic)[8], const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw engine::ConfigError(path + ": cannot open " + what);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(magic) || std::memcmp(bytes.data(), magic, sizeof(magic)) != 0)
    throw engine::ConfigError(path + ": not a " + what + " (bad magic)");
  return bytes;
}

void Reader::check_sum() {
  need(8);
  end = bytes.size() - 8;  // the checksum trails everything it covers
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + end, 8);
  if (stored != XXH3_64bits(bytes.data(), end))
    throw engine::ConfigError(path + ": " + what + " is corrupt or truncated (checksum mismatch)");
}

std::string Reader::get_block() {
  const auto n = get<std::uint64_t>();
  need(n);
  at += n;
  return bytes.substr(at - n, n);
}

void Reader::get_floats(float* v, std::size_t n) {
  if (n == 0) return;  // v may be an empty vector's null data(), which memcpy must not get
  if (n > (end - at) / sizeof(float)) need(n * sizeof(float));
  std::memcpy(v, bytes.data() + at, n * sizeof(float));
  at += n * sizeof(float);
}

void Reader::finish() const {
  if (at != end) throw engine::ConfigError(path + ": trailing bytes in " + what);
}

}  // namespace swarmsim::policies::binary
