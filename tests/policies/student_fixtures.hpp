// Shared fixtures of the student tests: a tiny architecture and synthetic sequences.
#pragma once

#include <vector>

#include "engine/rng.hpp"
#include "policies/nn/network.hpp"
#include "policies/nn/sample.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies::testing {

// Every branch and layer kind present, small enough for finite differences in double.
inline StudentConfig tiny_config() {
  StudentConfig c;
  c.depth_height = 8;
  c.depth_width = 8;
  c.det_layers = {5, 6};
  c.det_fc = 4;
  c.depth_stem = 3;
  c.depth_blocks = {4};
  c.depth_conv1d = {5, 4};
  c.depth_fc = 4;
  c.imu_layers = {6, 5};
  c.imu_fc = 4;
  c.tcn_channels = 6;
  c.head_layers = {5};
  c.dropout = 0.2;
  return c;
}

inline double draw(std::uint64_t seed, std::uint64_t a, std::uint64_t b, double lo, double hi) {
  return lo + (hi - lo) * engine::uniform({seed, a, b, engine::Stream::kUser}, 0);
}

// Random observations; the label is the linear policy a = A * imu + c (m/s, |a| < 2) of the
// IMU's first velocity/acceleration entries and the reference direction. Without distractors the
// frames are empty (no boxes, depth at 10 m) and only the IMU entries the label reads vary. With
// cfg.altitude_input each tick also has an altitude of 1-5 m, and a_z holds the drone at 3 m.
inline Sequence random_sequence(const StudentConfig& cfg, int ticks, std::uint64_t seed, int K = 3,
                                bool distractors = true) {
  Sequence s;
  s.max_boxes = K;
  s.imu_size = nn::imu_inputs(cfg);
  const int pixels = cfg.depth_height * cfg.depth_width;
  std::uint64_t n = 0;
  for (int t = 0; t < ticks; ++t) {
    std::vector<float> boxes(std::size_t(K) * engine::kBoxSize), depth(pixels), imu(std::size_t(s.imu_size));
    const int count = distractors ? int(draw(seed, t, n++, 0, K + 0.999)) : 0;
    for (auto& b : boxes) b = float(draw(seed, t, n++, 0, 1));
    for (auto& d : depth) d = distractors ? float(draw(seed, t, n++, 0.5, 20)) : 10.0f;
    for (int k = 0; k < engine::kImuSize; ++k)
      imu[k] = distractors || k < 4 || k >= 15 ? float(draw(seed, t, n++, -1, 1)) : 0.0f;
    engine::Vec3 a(0.8 * imu[0] - 0.4 * imu[1] + 0.3 * imu[15] + 0.2,
                   0.5 * imu[2] + 0.6 * imu[16] - 0.1,
                   -0.3 * imu[3] + 0.4 * imu[17]);
    if (cfg.altitude_input) {
      imu[engine::kImuSize] = float(draw(seed, t, n++, 1, 5));
      a.z() -= 0.4 * (imu[engine::kImuSize] - 3.0);
    }
    s.push_back({std::span(boxes).first(std::size_t(count) * engine::kBoxSize), depth, imu}, a);
  }
  return s;
}

}  // namespace swarmsim::policies::testing
