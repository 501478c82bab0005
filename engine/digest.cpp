#include "engine/digest.hpp"

#include <cstdio>

#include <xxhash.h>

namespace swarmsim::engine {

struct Digest::Impl {
  XXH3_state_t* state = XXH3_createState();
  ~Impl() { XXH3_freeState(state); }
};

Digest::Digest() : impl_(std::make_unique<Impl>()) { reset(); }
Digest::~Digest() = default;
Digest::Digest(Digest&&) noexcept = default;
Digest& Digest::operator=(Digest&&) noexcept = default;

void Digest::reset() { XXH3_128bits_reset(impl_->state); }

void Digest::update(const void* bytes, std::size_t size) {
  XXH3_128bits_update(impl_->state, bytes, size);
}

static std::string to_hex(XXH128_hash_t h) {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return buf;
}

std::string Digest::hex() const { return to_hex(XXH3_128bits_digest(impl_->state)); }

std::string combine_digests(const std::vector<std::string>& hex_digests) {
  Digest d;
  for (const auto& h : hex_digests) d.update(h.data(), h.size());
  return d.hex();
}

}  // namespace swarmsim::engine
