#include "engine/batch.hpp"

namespace swarmsim::engine {

namespace {
std::vector<std::uint64_t> consecutive(std::uint64_t first, int count) {
  std::vector<std::uint64_t> seeds(count);
  for (int k = 0; k < count; ++k) seeds[k] = first + k;
  return seeds;
}
}  // namespace

Batch::Batch(const Model& m, std::span<const std::uint64_t> seeds) {
  const std::size_t E = seeds.size();
  const ObservedSizes z = observed_sizes(m);
  imu_.resize(E * z.imu), gray_.resize(E * z.gray), depth_.resize(E * z.depth);
  detections_.resize(E * z.detections), counts_.resize(E * z.detection_count);
  episodes_.reserve(E);
  for (std::size_t k = 0; k < E; ++k) {
    const Observed into{{imu_.data() + k * z.imu, z.imu},
                        {gray_.data() + k * z.gray, z.gray},
                        {depth_.data() + k * z.depth, z.depth},
                        {detections_.data() + k * z.detections, z.detections},
                        {counts_.data() + k * z.detection_count, z.detection_count}};
    episodes_.emplace_back(m, &into);
    engine::reset(m, episodes_.back(), seeds[k]);
  }
  for (int k = 0; k < size(); ++k) {
    episodes_[k].slot = k;
    all_.push_back(&episodes_[k]);
  }
}

Batch::Batch(const Model& m, std::uint64_t first_seed, int count)
    : Batch(m, consecutive(first_seed, count)) {}

void Batch::reset(const Model& m, std::uint64_t first_seed) {
  for (int k = 0; k < size(); ++k) engine::reset(m, episodes_[k], first_seed + k);
}

std::span<Data* const> Batch::live() {
  live_.clear();
  live_agents_.clear();
  for (Data* d : all_) {
    if (d->done) continue;
    for (int i = 0; i < d->n; ++i) live_agents_.emplace_back(static_cast<int>(live_.size()), i);
    live_.push_back(d);
  }
  return live_;
}

}  // namespace swarmsim::engine
