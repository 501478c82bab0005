#include "policies/nn/sample.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/config_io.hpp"

namespace swarmsim::policies {

void Sequence::push_back(const InputTick& tick, const engine::Vec3& action) {
  const int count = std::min(tick.count(), max_boxes);
  detections.insert(detections.end(), tick.boxes.begin(), tick.boxes.begin() + std::size_t(count) * engine::kBoxSize);
  detections.resize(detections.size() + std::size_t(max_boxes - count) * engine::kBoxSize, 0.0f);
  detection_count.push_back(count);
  depth.insert(depth.end(), tick.depth.begin(), tick.depth.end());
  if (int(tick.imu.size()) != imu_size)
    throw std::invalid_argument("Sequence::push_back: an IMU vector of " + std::to_string(tick.imu.size()) +
                                " entries where the sequence holds " + std::to_string(imu_size));
  imu.insert(imu.end(), tick.imu.begin(), tick.imu.end());
  for (int k = 0; k < 3; ++k) actions.push_back(float(action[k]));
  ++ticks;
}

InputTick Sequence::tick(int t) const {
  const std::size_t pixels = depth.size() / std::size_t(ticks);
  return {std::span(detections).subspan(std::size_t(t) * max_boxes * engine::kBoxSize,
                                        std::size_t(detection_count[t]) * engine::kBoxSize),
          std::span(depth).subspan(std::size_t(t) * pixels, pixels),
          std::span(imu).subspan(std::size_t(t) * imu_size, std::size_t(imu_size))};
}

namespace {
struct Moments {
  double n = 0, sum = 0, sq = 0;
  void add(double x) {
    n += 1;
    sum += x;
    sq += x * x;
  }
  void write(float& mean, float& sd) const {
    if (n == 0) return;
    const double m = sum / n, var = std::max(0.0, sq / n - m * m);
    mean = float(m);
    sd = var > 1e-12 ? float(std::sqrt(var)) : 1.0f;
  }
};
}  // namespace

void mirror_observation(const float* boxes, int count, const float* depth, int height, int width,
                        const float* imu, int imu_size, float* boxes_out, float* depth_out, float* imu_out) {
  for (int b = 0; b < count; ++b) {
    const float* in = boxes + b * engine::kBoxSize;
    float* out = boxes_out + b * engine::kBoxSize;
    out[0] = 1.0f - in[0];
    std::copy(in + 1, in + engine::kBoxSize, out + 1);
  }
  for (int r = 0; r < height; ++r)
    std::reverse_copy(depth + std::size_t(r) * width, depth + std::size_t(r + 1) * width,
                      depth_out + std::size_t(r) * width);
  // Sign of each IMU entry under y -> -y: v (3), a (3), R row-major (9, entry (r, c) gets
  // s_r * s_c), waypoint direction (3); see engine::kImuSize.
  static constexpr float kSign[engine::kImuSize] = {1, -1, 1,  1, -1, 1,  1, -1, 1, -1, 1, -1, 1, -1, 1,
                                                    1, -1, 1};
  for (int k = 0; k < engine::kImuSize; ++k) imu_out[k] = kSign[k] * imu[k];
  std::copy(imu + engine::kImuSize, imu + imu_size, imu_out + engine::kImuSize);  // the altitude
}

InputStats fit_stats(std::span<const Sequence> data, const BoxFeatures& features) {
  const int F = features.size();
  const int I = data.empty() ? engine::kImuSize : data.front().imu_size;
  std::vector<Moments> box(static_cast<std::size_t>(F)), imu(static_cast<std::size_t>(I));
  Moments depth;
  std::vector<float> f(static_cast<std::size_t>(F));
  for (const Sequence& s : data) {
    if (s.imu_size != I)
      throw engine::ConfigError("student training: sequences with " + std::to_string(I) + " and with " +
                                std::to_string(s.imu_size) + " IMU entries a tick (student.altitude_input) mixed");
    for (int t = 0; t < s.ticks; ++t) {
      for (int b = 0; b < s.detection_count[t]; ++b) {
        features.encode(&s.detections[(std::size_t(t) * s.max_boxes + b) * engine::kBoxSize], f.data());
        for (int k = 0; k < F; ++k) box[k].add(f[k]);
      }
      for (int k = 0; k < I; ++k) imu[k].add(s.imu[std::size_t(t) * I + k]);
    }
  }
  for (const Sequence& s : data)
    for (float v : s.depth) depth.add(v);
  InputStats st(F, I);
  for (int k = 0; k < F; ++k) box[k].write(st.box_mean[k], st.box_std[k]);
  for (int k = 0; k < I; ++k) imu[k].write(st.imu_mean[k], st.imu_std[k]);
  depth.write(st.depth_mean, st.depth_std);
  return st;
}

}  // namespace swarmsim::policies
