#include "policies/nn/sample.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/config_io.hpp"
#include "engine/render.hpp"

namespace swarmsim::policies {

void Sequence::push_back(std::span<const float> boxes, int count, std::span<const float> depth_pooled,
                         std::span<const float> imu_tick, const engine::Vec3& action) {
  detections.insert(detections.end(), boxes.begin(), boxes.begin() + std::size_t(max_boxes) * nn::kBoxSize);
  detection_count.push_back(count);
  depth.insert(depth.end(), depth_pooled.begin(), depth_pooled.end());
  imu.insert(imu.end(), imu_tick.begin(), imu_tick.begin() + engine::kImuSize);
  for (int k = 0; k < 3; ++k) actions.push_back(float(action[k]));
  ++ticks;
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

BoxFeatures::BoxFeatures(const StudentConfig& cfg, const engine::CameraConfig* gray)
    : bearing_(cfg.det_features == "bearing") {
  if (!bearing_) return;
  if (!gray)
    throw engine::ConfigError("student.det_features: bearing needs the gray camera the boxes were "
                              "detected on, and none is known here");
  gray_ = *gray;
}

void BoxFeatures::encode(const float* box, float* out) const {
  if (!bearing_) {
    std::copy(box, box + nn::kBoxSize, out);
    return;
  }
  const engine::Vec3 ray = engine::image_direction(gray_, box[0], box[1]);
  for (int k = 0; k < 3; ++k) out[k] = float(ray[k]);
  out[3] = float(2.0 * box[2] * gray_.u_max());
  out[4] = float(2.0 * box[3] * gray_.v_max());
}

void mirror_observation(const float* boxes, int count, const float* depth, int height, int width,
                        const float* imu, float* boxes_out, float* depth_out, float* imu_out) {
  for (int b = 0; b < count; ++b) {
    const float* in = boxes + b * nn::kBoxSize;
    float* out = boxes_out + b * nn::kBoxSize;
    out[0] = 1.0f - in[0];
    std::copy(in + 1, in + nn::kBoxSize, out + 1);
  }
  for (int r = 0; r < height; ++r)
    std::reverse_copy(depth + std::size_t(r) * width, depth + std::size_t(r + 1) * width,
                      depth_out + std::size_t(r) * width);
  // Sign of each IMU entry under y -> -y: v (3), a (3), R row-major (9, entry (r, c) gets
  // s_r * s_c), waypoint direction (3); see engine::kImuSize.
  static constexpr float kSign[engine::kImuSize] = {1, -1, 1,  1, -1, 1,  1, -1, 1, -1, 1, -1, 1, -1, 1,
                                                    1, -1, 1};
  for (int k = 0; k < engine::kImuSize; ++k) imu_out[k] = kSign[k] * imu[k];
}

InputStats fit_stats(std::span<const Sequence> data, const BoxFeatures& features) {
  const int F = features.size();
  std::vector<Moments> box(static_cast<std::size_t>(F));
  std::array<Moments, engine::kImuSize> imu;
  Moments depth;
  std::vector<float> f(static_cast<std::size_t>(F));
  for (const Sequence& s : data)
    for (int t = 0; t < s.ticks; ++t) {
      for (int b = 0; b < s.detection_count[t]; ++b) {
        features.encode(&s.detections[(std::size_t(t) * s.max_boxes + b) * nn::kBoxSize], f.data());
        for (int k = 0; k < F; ++k) box[k].add(f[k]);
      }
      for (int k = 0; k < engine::kImuSize; ++k)
        imu[k].add(s.imu[std::size_t(t) * engine::kImuSize + k]);
    }
  for (const Sequence& s : data)
    for (float v : s.depth) depth.add(v);
  InputStats st(F);
  for (int k = 0; k < F; ++k) box[k].write(st.box_mean[k], st.box_std[k]);
  for (int k = 0; k < engine::kImuSize; ++k) imu[k].write(st.imu_mean[k], st.imu_std[k]);
  depth.write(st.depth_mean, st.depth_std);
  return st;
}

void pool_depth(const float* raw, int height, int width, const StudentConfig& cfg, float* out) {
  const int oh = cfg.depth_height, ow = cfg.depth_width;
  if (height < oh || width < ow)
    throw engine::ConfigError("student: depth frame " + std::to_string(width) + "x" +
                              std::to_string(height) + " is smaller than student.depth_width x "
                              "depth_height " + std::to_string(ow) + "x" + std::to_string(oh));
  const bool use_min = cfg.depth_pool == "min";
  for (int i = 0; i < oh; ++i) {
    const int y0 = i * height / oh, y1 = (i + 1) * height / oh;
    for (int j = 0; j < ow; ++j) {
      const int x0 = j * width / ow, x1 = (j + 1) * width / ow;
      float acc = use_min ? raw[std::size_t(y0) * width + x0] : 0.0f;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const float v = raw[std::size_t(y) * width + x];
          acc = use_min ? std::min(acc, v) : acc + v;
        }
      out[i * ow + j] = use_min ? acc : acc / float((y1 - y0) * (x1 - x0));
    }
  }
}

template <class T>
void reset_inputs(nn::Inputs<T>& in, int columns, int boxes, int box_features, int depth_pixels) {
  in.columns = columns;
  in.boxes.resize(box_features, boxes);
  in.box_offsets.assign(std::size_t(columns) + 1, 0);
  in.depth.resize(1, Eigen::Index(columns) * depth_pixels);
  in.imu.resize(engine::kImuSize, columns);
}

template <class T>
void fill_column(nn::Inputs<T>& in, const InputStats& st, const BoxFeatures& features, int column,
                 const float* boxes, int count, const float* depth_pooled, int depth_pixels,
                 const float* imu) {
  const int b0 = in.box_offsets[column], F = features.size();
  in.box_offsets[column + 1] = b0 + count;
  float f[nn::kBearingFeatures];  // the larger encoding
  for (int b = 0; b < count; ++b) {
    features.encode(boxes + b * nn::kBoxSize, f);
    for (int k = 0; k < F; ++k) in.boxes(k, b0 + b) = T((f[k] - st.box_mean[k]) / st.box_std[k]);
  }
  T* d = in.depth.data() + std::size_t(column) * depth_pixels;
  for (int k = 0; k < depth_pixels; ++k) d[k] = T((depth_pooled[k] - st.depth_mean) / st.depth_std);
  for (int k = 0; k < engine::kImuSize; ++k)
    in.imu(k, column) = T((imu[k] - st.imu_mean[k]) / st.imu_std[k]);
}

template void reset_inputs<float>(nn::Inputs<float>&, int, int, int, int);
template void reset_inputs<double>(nn::Inputs<double>&, int, int, int, int);
template void fill_column<float>(nn::Inputs<float>&, const InputStats&, const BoxFeatures&, int,
                                 const float*, int, const float*, int, const float*);
template void fill_column<double>(nn::Inputs<double>&, const InputStats&, const BoxFeatures&, int,
                                  const float*, int, const float*, int, const float*);

}  // namespace swarmsim::policies
