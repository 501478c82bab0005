// Little-endian binary files with a trailing XXH3-64 checksum (student weights, RL actors): the
// writing, reading and checking every such file shares, with errors that name the file and what
// kind of file it was meant to be.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include <yaml-cpp/yaml.h>

#include "engine/config_io.hpp"

namespace swarmsim::policies::binary {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
void put_floats(std::string& out, const float* v, std::size_t n);
// A u64 length, then that many bytes.
void put_block(std::string& out, const std::string& block);

// Appends the XXH3-64 of `out` and writes it with engine::write_file_atomic (WriteError naming
// `path` when it cannot).
void write_checked(const std::string& path, std::string out);

// The bytes of `path` after checking that they start with `magic` (8 bytes); throws
// engine::ConfigError naming the file otherwise.
std::string read_magic(const std::string& path, const char (&magic)[8], const std::string& what);

// Sequential reader over the bytes past the magic; running past the end is a truncated file.
// Read the version first, then check_sum() (another version may be laid out otherwise).
struct Reader {
  const std::string& bytes;
  const std::string& path;
  const std::string& what;
  std::size_t at = 8;
  std::size_t end = bytes.size();
  // Verifies the trailing checksum over everything before it and stops reading there.
  void check_sum();
  void need(std::size_t n) const {
    if (end - at < n) throw engine::ConfigError(path + ": truncated " + what);
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string get_block();
  void get_floats(float* v, std::size_t n);
  // Throws when bytes are left before the checksum.
  void finish() const;
};

// A config struct from a YAML block embedded in a file, validated as a config file would be.
template <class T>
T parse_block(const std::string& yaml, const std::string& path, const std::string& block) {
  try {
    return engine::read_config<T>(YAML::Load(yaml), path + " (embedded " + block + ")");
  } catch (const YAML::Exception& e) {
    throw engine::ConfigError(path + ": unreadable embedded " + block + ": " + e.what());
  }
}

}  // namespace swarmsim::policies::binary
