// 128-bit xxHash (XXH3) over the episode's state, tick by tick (ARCHITECTURE.md, Determinism).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swarmsim::engine {

class Digest {
 public:
  Digest();
  ~Digest();
  Digest(Digest&&) noexcept;
  Digest& operator=(Digest&&) noexcept;

  void reset();
  void update(const void* bytes, std::size_t size);
  template <class T>
  void update(const std::vector<T>& v) { update(v.data(), v.size() * sizeof(T)); }
  template <class T>
  void update(std::span<T> v) { update(v.data(), v.size_bytes()); }
  std::string hex() const;  // 32 hex digits

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Folds several digests (episodes in order) into one.
std::string combine_digests(const std::vector<std::string>& hex_digests);

}  // namespace swarmsim::engine
