// From engine observations to the student network's inputs: one definition for the student at
// run time, the DAgger recorder that records what it will train on, and the trainer that
// normalises recorded ticks into network columns.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "engine/config.hpp"
#include "engine/data.hpp"
#include "engine/model.hpp"
#include "policies/nn/network.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies {

using nn::imu_inputs;

// One agent-step as the student reads it, before normalisation.
struct InputTick {
  std::span<const float> boxes;  // (count * engine::kBoxSize) the detector's valid boxes
  std::span<const float> depth;  // (depth_height * depth_width) m, pooled (see pool_depth)
  std::span<const float> imu;    // (imu_inputs) see imu_inputs
  int count() const { return static_cast<int>(boxes.size()) / engine::kBoxSize; }
};

// Reads agent i's tick out of an episode: boxes and IMU are views of the episode's buffers, the
// pooled depth is the encoder's own; both stay valid until the next call or the next observe().
class ObservationEncoder {
 public:
  explicit ObservationEncoder(const StudentConfig& cfg);
  InputTick operator()(const engine::Model& m, const engine::Data& d, int i);

 private:
  StudentConfig cfg_;
  std::vector<float> pooled_;  // (depth_height * depth_width) m
  std::vector<float> imu_;     // (imu_inputs) the IMU vector and the altitude; empty without altitude_input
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
  int size() const { return bearing_ ? nn::kBearingFeatures : engine::kBoxSize; }
  // One raw box [x, y, size_x, size_y] to size() features.
  void encode(const float* box, float* out) const;

 private:
  bool bearing_ = false;
  engine::CameraConfig gray_;  // bearing: the camera the boxes were detected on
};

// Per-feature affine normalisation x -> (x - mean) / std, fitted on training data.
struct InputStats {
  explicit InputStats(int box_features = engine::kBoxSize, int imu_size = engine::kImuSize)
      : box_mean(std::size_t(box_features), 0.0f), box_std(std::size_t(box_features), 1.0f),
        imu_mean(std::size_t(imu_size), 0.0f), imu_std(std::size_t(imu_size), 1.0f) {}
  std::vector<float> box_mean, box_std;  // (box features)
  float depth_mean = 0, depth_std = 1;
  std::vector<float> imu_mean, imu_std;  // (imu_inputs)
  bool operator==(const InputStats&) const = default;
};

// Pools a raw h x w depth frame (row-major, metres) to cfg.depth_height x cfg.depth_width by
// min or mean over equal-as-possible blocks. A pixel of 0 has no return and is skipped; a block with
// no return at all reads 0. Throws engine::ConfigError if the frame is smaller.
void pool_depth(const float* raw, int height, int width, const StudentConfig& cfg, float* out);

// Sizes `in` for `columns` columns with `boxes` valid boxes in total; then fill columns in order.
template <class T>
void reset_inputs(nn::Inputs<T>& in, int columns, int boxes, int box_features, int depth_pixels, int imu_size);
// Column `column` of `in`: the tick's features, normalised by `st`.
template <class T>
void fill_column(nn::Inputs<T>& in, const InputStats& st, const BoxFeatures& features, int column,
                 const InputTick& tick);

}  // namespace swarmsim::policies
