#include "policies/encoder.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "engine/config_io.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"

namespace swarmsim::policies {

ObservationEncoder::ObservationEncoder(const StudentConfig& cfg)
    : cfg_(cfg), pooled_(std::size_t(cfg.depth_height) * cfg.depth_width),
      imu_(cfg.altitude_input ? std::size_t(imu_inputs(cfg)) : 0) {}

InputTick ObservationEncoder::operator()(const engine::Model& m, const engine::Data& d, int i) {
  const auto& cam = m.cfg.sensors.depth;
  pool_depth(engine::depth_of(m, d, i).data(), cam.height, cam.width, cfg_, pooled_.data());
  const std::span<const float> imu = engine::imu_of(d, i);
  if (!cfg_.altitude_input) return {engine::detections_of(m, d, i), pooled_, imu};
  std::copy(imu.begin(), imu.end(), imu_.begin());
  imu_[engine::kImuSize] = engine::altitude(d, i);
  return {engine::detections_of(m, d, i), pooled_, imu_};
}

BoxFeatures::BoxFeatures(const StudentConfig& cfg, const engine::CameraConfig* gray)
    : bearing_(cfg.det_features == DetFeatures::kBearing) {
  if (!bearing_) return;
  if (!gray)
    throw engine::ConfigError("student.det_features: bearing needs the gray camera the boxes were "
                              "detected on, and none is known here");
  gray_ = *gray;
}

void BoxFeatures::encode(const float* box, float* out) const {
  if (!bearing_) {
    std::copy(box, box + engine::kBoxSize, out);
    return;
  }
  const engine::Vec3 ray = engine::image_direction(gray_, box[0], box[1]);
  for (int k = 0; k < 3; ++k) out[k] = float(ray[k]);
  out[3] = float(2.0 * box[2] * gray_.half_width());
  out[4] = float(2.0 * box[3] * gray_.half_height());
}

void pool_depth(const float* raw, int height, int width, const StudentConfig& cfg, float* out) {
  const int oh = cfg.depth_height, ow = cfg.depth_width;
  if (height < oh || width < ow)
    throw engine::ConfigError("student: depth frame " + std::to_string(width) + "x" +
                              std::to_string(height) + " is smaller than student.depth_width x "
                              "depth_height " + std::to_string(ow) + "x" + std::to_string(oh));
  const bool use_min = cfg.depth_pool == DepthPool::kMin;
  for (int i = 0; i < oh; ++i) {
    const int y0 = i * height / oh, y1 = (i + 1) * height / oh;
    for (int j = 0; j < ow; ++j) {
      const int x0 = j * width / ow, x1 = (j + 1) * width / ow;
      // A 0 is a pixel with no return (a render never gives one: its rays start past the body), so
      // it is skipped: dropout thins a block's samples instead of putting a wall at 0 m.
      float acc = use_min ? std::numeric_limits<float>::infinity() : 0.0f;
      int valid = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const float v = raw[std::size_t(y) * width + x];
          if (v <= 0.0f) continue;
          acc = use_min ? std::min(acc, v) : acc + v;
          ++valid;
        }
      out[i * ow + j] = valid == 0 ? 0.0f : use_min ? acc : acc / float(valid);  // no return at all: 0
    }
  }
}

template <class T>
void reset_inputs(nn::Inputs<T>& in, int columns, int boxes, int box_features, int depth_pixels, int imu_size) {
  in.columns = columns;
  in.boxes.resize(box_features, boxes);
  in.box_offsets.assign(std::size_t(columns) + 1, 0);
  in.depth.resize(1, Eigen::Index(columns) * depth_pixels);
  in.imu.resize(imu_size, columns);
}

template <class T>
void fill_column(nn::Inputs<T>& in, const InputStats& st, const BoxFeatures& features, int column,
                 const InputTick& tick) {
  const int b0 = in.box_offsets[column], F = features.size(), count = tick.count();
  in.box_offsets[column + 1] = b0 + count;
  float f[nn::kBearingFeatures];  // the larger encoding
  for (int b = 0; b < count; ++b) {
    features.encode(tick.boxes.data() + b * engine::kBoxSize, f);
    for (int k = 0; k < F; ++k) in.boxes(k, b0 + b) = T((f[k] - st.box_mean[k]) / st.box_std[k]);
  }
  const std::size_t pixels = tick.depth.size();
  T* d = in.depth.data() + column * pixels;
  for (std::size_t k = 0; k < pixels; ++k) d[k] = T((tick.depth[k] - st.depth_mean) / st.depth_std);
  eigen_assert(tick.imu.size() == st.imu_mean.size());
  for (std::size_t k = 0; k < st.imu_mean.size(); ++k)
    in.imu(Eigen::Index(k), column) = T((tick.imu[k] - st.imu_mean[k]) / st.imu_std[k]);
}

template void reset_inputs<float>(nn::Inputs<float>&, int, int, int, int, int);
template void reset_inputs<double>(nn::Inputs<double>&, int, int, int, int, int);
template void fill_column<float>(nn::Inputs<float>&, const InputStats&, const BoxFeatures&, int,
                                 const InputTick&);
template void fill_column<double>(nn::Inputs<double>&, const InputStats&, const BoxFeatures&, int,
                                  const InputTick&);

}  // namespace swarmsim::policies
