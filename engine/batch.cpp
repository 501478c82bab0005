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
  episodes_.reserve(seeds.size());
  for (std::uint64_t seed : seeds) episodes_.push_back(make_data(m, seed));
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
