// The episodes of one lockstep batch: it owns their Data, numbers their slots 0..size-1 (the
// key of every policy's per-episode state) and yields the live ones tick by tick.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

class Batch {
 public:
  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;
  // Episode k (slot k) starts from seeds[k].
  Batch(const Model& m, std::span<const std::uint64_t> seeds);
  // Episode k (slot k) starts from first_seed + k.
  Batch(const Model& m, std::uint64_t first_seed, int count);

  // Every episode back to its start, episode k from first_seed + k.
  void reset(const Model& m, std::uint64_t first_seed);

  int size() const { return static_cast<int>(episodes_.size()); }
  Data& operator[](int slot) { return episodes_[slot]; }
  const Data& operator[](int slot) const { return episodes_[slot]; }
  std::span<Data> episodes() { return episodes_; }
  std::span<const Data> episodes() const { return episodes_; }
  // Every episode in slot order: what Policy::begin() is given.
  std::span<Data* const> all() const { return all_; }
  // The episodes not done yet, in slot order; valid until the next call.
  std::span<Data* const> live();
  // What the last live() returned: the episodes of the tick under way.
  std::span<Data* const> ticking() const { return live_; }
  // Every episode's observations end to end, in slot order: episode k's are its Observed spans
  // (imu (E * n * kImuSize), gray, depth, detections, detection_count).
  const std::vector<float>& imu() const { return imu_; }
  const std::vector<std::uint8_t>& gray() const { return gray_; }
  const std::vector<float>& depth() const { return depth_; }
  const std::vector<float>& detections() const { return detections_; }
  const std::vector<int>& detection_count() const { return counts_; }

  // Every (index into live(), agent) pair of the last live(), so that threads share work evenly
  // whether there is one large episode or many small ones.
  std::span<const std::pair<int, int>> live_agents() const { return live_agents_; }

 private:
  std::vector<float> imu_, depth_, detections_;  // declared before the episodes that point into them
  std::vector<std::uint8_t> gray_;
  std::vector<int> counts_;
  std::vector<Data> episodes_;
  std::vector<Data*> all_;
  std::vector<Data*> live_;
  std::vector<std::pair<int, int>> live_agents_;
};

}  // namespace swarmsim::engine
