// Counter-based random numbers (Madrona habit): a draw is a pure function of its key
// (seed, agent, step, stream, index), so results never depend on thread count, shard
// count or the order in which episodes run. There is no generator state to share.
#pragma once

#include <cmath>
#include <cstdint>

namespace swarmsim::engine {

// Independent purposes draw from independent streams.
enum class Stream : std::uint32_t {
  kStart = 1,      // start-position jitter
  kLos = 2,        // eq. (2) heading jitter
  kDepthNoise = 3,
  kDetection = 4,  // dropout and box jitter
  kDropout = 5,    // network dropout during training
  kShuffle = 6,    // minibatch order
  kScene = 7,      // random forest generator
  kSceneDraw = 20,  // seeds of the scene generators drawn per episode (Scene::per_episode)
  kMirror = 8,     // which training chunks are mirrored (student.train.mirror)
  kGlance = 9,     // phase of each agent's yaw glances (los.glance_deg)
  kFailure = 10,   // which drones fail and when (failure)
  kFalseBox = 11,  // spurious detections (faults.false_positives)
  kDepthDropout = 12,
  kFrameDrop = 13,
  kWind = 14,      // Dryden gusts
  kUser = 100,     // first stream free for later stages
};

struct RngKey {
  std::uint64_t seed = 0;   // the episode's seed
  std::uint64_t agent = 0;
  std::uint64_t step = 0;   // control tick (or iteration, epoch...)
  Stream stream = Stream::kUser;
};

// SplitMix64 finaliser: a bijective, well-avalanched 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

constexpr std::uint64_t hash_key(const RngKey& k, std::uint64_t index) {
  std::uint64_t h = mix64(k.seed);
  h = mix64(h ^ k.agent);
  h = mix64(h ^ k.step);
  h = mix64(h ^ static_cast<std::uint64_t>(k.stream));
  return mix64(h ^ index);
}

// Uniform in [0, 1) with 53 random bits.
constexpr double uniform(const RngKey& k, std::uint64_t index = 0) {
  return static_cast<double>(hash_key(k, index) >> 11) * 0x1.0p-53;
}

// Standard normal via Box-Muller on draws 2*index and 2*index+1.
inline double normal(const RngKey& k, std::uint64_t index = 0) {
  const double u1 = 1.0 - uniform(k, 2 * index);  // (0, 1]
  const double u2 = uniform(k, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace swarmsim::engine
