// What the student learns from: sequences of observations with expert labels (one agent's
// track, or a piece of it), their mirror images, and the input normalisation fitted on them.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/data.hpp"
#include "policies/encoder.hpp"

namespace swarmsim::policies {

// One agent's consecutive control ticks. Depth is stored already pooled to the student's
// depth_height x depth_width (see pool_depth), so a tick costs ~4 KB instead of ~200 KB.
struct Sequence {
  int ticks = 0;
  int max_boxes = 8;                 // K, boxes per tick in `detections`
  int imu_size = engine::kImuSize;   // entries per tick in `imu` (imu_inputs of the student it was recorded for)
  std::vector<float> detections;     // (ticks * K * engine::kBoxSize) boxes, zero past the count
  std::vector<int> detection_count;  // (ticks) valid boxes, <= K
  std::vector<float> depth;          // (ticks * depth_height * depth_width) m, pooled
  std::vector<float> imu;            // (ticks * imu_size) see imu_inputs
  std::vector<float> actions;        // (ticks * 3) m/s, expert labels
  std::vector<float> weight;         // (ticks) loss weight of each tick; empty = 1 everywhere
  float weight_at(int tick) const { return weight.empty() ? 1.0f : weight[tick]; }
  // Appends one tick (at most K boxes) with its label; its IMU vector must have imu_size entries.
  void push_back(const InputTick& tick, const engine::Vec3& action);
  InputTick tick(int t) const;  // views of tick t
};

// The same agent-step in the world mirrored across its x-z plane (world y -> -y): every camera
// is symmetric about its optical axis and mounted in the body's x-z plane, so the mirrored
// drone sees each frame flipped left to right. Boxes [x, y, size_x, size_y] get x -> 1 - x; the
// pooled depth frame (height x width) has its columns reversed; the world-frame IMU vector (v, a,
// waypoint direction) has y negated and R becomes S R S with S = diag(1, -1, 1); the altitude
// past it (imu_size > kImuSize) stays. The expert's command mirrors as `mirror_action`. Applying
// either twice gives the input back.
void mirror_observation(const float* boxes, int count, const float* depth, int height, int width,
                        const float* imu, int imu_size, float* boxes_out, float* depth_out, float* imu_out);
inline void mirror_action(const float* action, float* out) {
  out[0] = action[0];
  out[1] = -action[1];
  out[2] = action[2];
}

// Mean and standard deviation over every tick (boxes: over the valid boxes' features) of `data`,
// summed in sequence order; a constant feature gets std 1. Every sequence has the first one's
// imu_size (engine::ConfigError otherwise).
InputStats fit_stats(std::span<const Sequence> data, const BoxFeatures& features = {});

}  // namespace swarmsim::policies
