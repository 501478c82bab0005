// What the student learns from: sequences of observations with expert labels (one agent's
// track, or a piece of it), the input normalisation fitted on them, and the conversion of raw
// observations into the network's normalised Inputs.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/config.hpp"
#include "engine/data.hpp"
#include "policies/nn/network.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies {

// One agent's consecutive control ticks. Depth is stored already pooled to the student's
// depth_height x depth_width (see pool_depth), so a tick costs ~4 KB instead of ~200 KB.
struct Sequence {
  int ticks = 0;
  int max_boxes = 8;                 // K, boxes per tick in `detections`
  std::vector<float> detections;     // (ticks * K * 4) [x, y, size_x, size_y] in [0, 1]
  std::vector<int> detection_count;  // (ticks) valid boxes, <= K
  std::vector<float> depth;          // (ticks * depth_height * depth_width) m, pooled
  std::vector<float> imu;            // (ticks * engine::kImuSize) see engine::kImuSize
  std::vector<float> actions;        // (ticks * 3) m/s, expert labels
  std::vector<float> weight;         // (ticks) loss weight of each tick; empty = 1 everywhere
  float weight_at(int tick) const { return weight.empty() ? 1.0f : weight[tick]; }
  // Appends one tick; `depth_pooled` has depth_height * depth_width values.
  void push_back(std::span<const float> boxes, int count, std::span<const float> depth_pooled,
                 std::span<const float> imu_tick, const engine::Vec3& action);
};

// What the detection branch reads of a box (StudentConfig::det_features). "box": the detector's
// [x, y, size_x, size_y]. "bearing": the unit direction of the box centre in the camera frame
// (forward, right, up) and the box's extent in u and v (rad on a panorama; see
// engine::CameraRays), so a drone right behind or overhead moves the features smoothly.
class BoxFeatures {
 public:
  BoxFeatures() = default;  // "box"
  // `gray` is the camera the boxes were detected on; "bearing" throws engine::ConfigError without.
  BoxFeatures(const StudentConfig& cfg, const engine::CameraConfig* gray);
  int size() const { return bearing_ ? nn::kBearingFeatures : nn::kBoxSize; }
  // One raw box [x, y, size_x, size_y] to size() features.
  void encode(const float* box, float* out) const;

 private:
  bool bearing_ = false;
  engine::CameraConfig gray_;  // bearing: the camera the boxes were detected on
};

// The same agent-step in the world mirrored across its x-z plane (world y -> -y): every camera
// is symmetric about its optical axis and mounted in the body's x-z plane, so the mirrored
// drone sees each frame flipped left to right. Boxes [x, y, size_x, size_y] get x -> 1 - x; the
// pooled depth frame (height x width) has its columns reversed; the world-frame IMU vector (v, a,
// waypoint direction) has y negated and R becomes S R S with S = diag(1, -1, 1). The expert's
// command mirrors as `mirror_action`. Applying either twice gives the input back.
void mirror_observation(const float* boxes, int count, const float* depth, int height, int width,
                        const float* imu, float* boxes_out, float* depth_out, float* imu_out);
inline void mirror_action(const float* action, float* out) {
  out[0] = action[0];
  out[1] = -action[1];
  out[2] = action[2];
}

// Per-feature affine normalisation x -> (x - mean) / std, fitted on training data.
struct InputStats {
  explicit InputStats(int box_features = nn::kBoxSize)
      : box_mean(std::size_t(box_features), 0.0f), box_std(std::size_t(box_features), 1.0f) {
    imu_std.fill(1);
  }
  std::vector<float> box_mean, box_std;  // (box features)
  float depth_mean = 0, depth_std = 1;
  std::array<float, engine::kImuSize> imu_mean{}, imu_std{};
  bool operator==(const InputStats&) const = default;
};

// Mean and standard deviation over every tick (boxes: over the valid boxes' features) of `data`,
// summed in sequence order; a constant feature gets std 1.
InputStats fit_stats(std::span<const Sequence> data, const BoxFeatures& features = {});

// Pools a raw h x w depth frame (row-major, metres) to cfg.depth_height x cfg.depth_width by
// min or mean over equal-as-possible blocks. Throws engine::ConfigError if the frame is smaller.
void pool_depth(const float* raw, int height, int width, const StudentConfig& cfg, float* out);

// Sizes `in` for `columns` columns with `boxes` valid boxes in total; then fill columns in order.
template <class T>
void reset_inputs(nn::Inputs<T>& in, int columns, int boxes, int box_features, int depth_pixels);
template <class T>
void fill_column(nn::Inputs<T>& in, const InputStats& st, const BoxFeatures& features, int column,
                 const float* boxes, int count, const float* depth_pooled, int depth_pixels,
                 const float* imu);

}  // namespace swarmsim::policies
