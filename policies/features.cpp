#include "policies/features.hpp"

#include <algorithm>
#include <numeric>

#include "policies/nn/network.hpp"

namespace swarmsim::policies {

namespace {
// The student's encoder settings that the feature layout shares.
StudentConfig encoder_config(const FeatureLayout& l) {
  StudentConfig c;
  c.depth_height = l.depth_height;
  c.depth_width = l.depth_width;
  c.depth_pool = l.depth_pool;
  c.det_features = l.det_features;
  c.altitude_input = l.altitude;
  return c;
}
}  // namespace

int box_feature_size(const FeatureLayout& l) { return nn::box_features(encoder_config(l)); }

int feature_size(const FeatureLayout& l) {
  return nn::imu_inputs(encoder_config(l)) + l.boxes * (box_feature_size(l) + 1) + l.depth_height * l.depth_width;
}

FeatureEncoder::FeatureEncoder(const FeatureLayout& l, const engine::CameraConfig& gray)
    : layout_(l), size_(feature_size(l)), encoder_(encoder_config(l)), box_features_(encoder_config(l), &gray) {}

void FeatureEncoder::operator()(const engine::Model& m, const engine::Data& d, int i, float* out) {
  const InputTick tick = encoder_(m, d, i);
  out = std::copy(tick.imu.begin(), tick.imu.end(), out);
  const float* boxes = tick.boxes.data();
  order_.resize(tick.count());
  std::iota(order_.begin(), order_.end(), 0);
  // Nearer drones look larger: they take the first slots (stable, so ties keep detector order).
  const auto area = [&](int b) { return boxes[b * engine::kBoxSize + 2] * boxes[b * engine::kBoxSize + 3]; };
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return area(a) > area(b); });
  const int F = box_feature_size(layout_);
  for (int s = 0; s < layout_.boxes; ++s, out += F + 1) {
    if (s >= tick.count()) {
      std::fill(out, out + F + 1, 0.0f);
      continue;
    }
    box_features_.encode(boxes + order_[s] * engine::kBoxSize, out);
    out[F] = 1.0f;
  }
  std::copy(tick.depth.begin(), tick.depth.end(), out);
}

}  // namespace swarmsim::policies
