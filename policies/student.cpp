#include "policies/student.hpp"

#include <algorithm>

#include "engine/config_io.hpp"
#include "policies/encoder.hpp"

namespace swarmsim::policies {

StudentPolicy::StudentPolicy(const std::string& weights_path)
    : StudentPolicy(load_weights(weights_path), weights_path) {}

StudentPolicy::StudentPolicy(Weights w, std::string source)
    : w_(std::move(w)), source_(std::move(source)), net_(w_.config, w_.output_scale), encoder_(w_.config) {}

void StudentPolicy::check(const engine::EngineConfig& cfg) const {
  if (w_.frames) check_frames(*w_.frames, cfg.sensors, source_);
  const auto& cam = cfg.sensors.depth;
  if (cam.height < w_.config.depth_height || cam.width < w_.config.depth_width)
    throw engine::ConfigError("sensors.depth: " + std::to_string(cam.width) + "x" +
                              std::to_string(cam.height) + " frames are smaller than the student's " +
                              std::to_string(w_.config.depth_width) + "x" +
                              std::to_string(w_.config.depth_height) + " input");
}

void StudentPolicy::begin(const engine::Model& m, std::span<engine::Data* const> episodes) {
  check(m.cfg);
  features_ = BoxFeatures(w_.config, &m.cfg.sensors.gray);  // the recorded camera, checked above
  for (const engine::Data* d : episodes) {
    if (d->slot >= int(history_.size())) {
      history_.resize(d->slot + 1);
      ticks_.resize(d->slot + 1);
    }
    history_[d->slot].assign(std::size_t(d->n) * net_.history_size(), 0.0f);
    ticks_[d->slot] = 0;
  }
}

void StudentPolicy::act(const engine::Model& m, std::span<engine::Data* const> live) {
  const int pixels = w_.config.depth_height * w_.config.depth_width;
  int columns = 0, boxes = 0;
  for (const engine::Data* d : live) {
    columns += d->n;
    for (int i = 0; i < d->n; ++i) boxes += d->detection_count[i];
  }
  reset_inputs(in_, columns, boxes, features_.size(), pixels, imu_inputs(w_.config));
  rings_.resize(columns);
  col_ticks_.resize(columns);
  int c = 0;
  for (engine::Data* d : live) {
    float* hist = history_.at(d->slot).data();
    for (int i = 0; i < d->n; ++i, ++c) {
      fill_column(in_, w_.stats, features_, c, encoder_(m, *d, i));
      rings_[c] = hist + std::size_t(i) * net_.history_size();
      col_ticks_[c] = ticks_[d->slot];
    }
  }
  net_.step(w_.params.data(), in_, std::span<float* const>(rings_), std::span<const int>(col_ticks_),
            tape_);
  c = 0;
  for (engine::Data* d : live) {
    for (int i = 0; i < d->n; ++i, ++c)
      d->action[i] = engine::Vec3(tape_.out(0, c), tape_.out(1, c), tape_.out(2, c));
    ++ticks_[d->slot];
  }
}

}  // namespace swarmsim::policies
