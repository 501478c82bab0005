// Shared by the fuzz targets: the loaders read files, so each input is written into a private
// folder laid out like the repository (experiments/, scenes/ and tests/experiments/ linked in),
// where the relative paths of the committed files (scene: ../scenes/forest.yaml, base: tiny.yaml)
// resolve as they do in the source tree.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <xxhash.h>

namespace swarmsim::fuzz {

class Sandbox {
 public:
  Sandbox() : root_(std::filesystem::temp_directory_path() / ("swarmsim_fuzz_" + std::to_string(::getpid()))) {
    namespace fs = std::filesystem;
    const fs::path src = SWARMSIM_SOURCE_DIR;
    fs::remove_all(root_);
    fs::create_directories(dir());
    for (const char* d : {"experiments", "scenes"}) fs::create_directory_symlink(src / d, root_ / d);
    fs::create_directory_symlink(src / "scenes", root_ / "tests" / "scenes");
    // Inputs sit beside the committed experiments and test files, as if they were one of them.
    for (const fs::path& folder : {src / "experiments", src / "tests" / "experiments"})
      for (const auto& f : fs::directory_iterator(folder))
        if (f.path().extension() == ".yaml" && !fs::exists(dir() / f.path().filename()))
          fs::create_symlink(f.path(), dir() / f.path().filename());
  }
  ~Sandbox() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  // tests/experiments in the sandbox: where inputs are written.
  std::filesystem::path dir() const { return root_ / "tests" / "experiments"; }
  // Writes `bytes` to dir()/name and returns its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const std::filesystem::path p = dir() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
    return p.string();
  }

 private:
  std::filesystem::path root_;
};

inline const Sandbox& sandbox() {
  static const Sandbox s;
  return s;
}

// The input split at NUL bytes: a file, then extra strings (overrides, a second file).
inline std::vector<std::string> split_nul(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> parts(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0)
      parts.emplace_back();
    else
      parts.back() += char(data[i]);
  }
  return parts;
}

// The input with its last 8 bytes replaced by the XXH3-64 of the rest, as the binary files
// (weights, RL actors) end: the fuzzer then reaches the parser behind the checksum.
inline std::string with_checksum(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8) {
    const std::uint64_t sum = XXH3_64bits(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  return bytes;
}

}  // namespace swarmsim::fuzz
