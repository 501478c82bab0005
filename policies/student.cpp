#include "policies/student.hpp"

#include <omp.h>

#include <algorithm>

#include "engine/config_io.hpp"
#include "policies/encoder.hpp"

namespace swarmsim::policies {

StudentPolicy::StudentPolicy(const std::string& weights_path)
    : StudentPolicy(load_weights(weights_path), weights_path) {}

StudentPolicy::StudentPolicy(Weights w, std::string source)
    : w_(std::move(w)), source_(std::move(source)), net_(w_.config, w_.output_scale) {}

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
  columns_.clear();
  for (engine::Data* d : live)
    for (int i = 0; i < d->n; ++i) columns_.emplace_back(d, i);
  const int total = static_cast<int>(columns_.size());
  const int n_shares = std::clamp(omp_get_max_threads(), 1, std::max(total, 1));
  while (static_cast<int>(shares_.size()) < n_shares) shares_.emplace_back(w_.config);
#pragma omp parallel for schedule(static, 1)
  for (int s = 0; s < n_shares; ++s) {
    Share& sh = shares_[s];
    const int c0 = total * s / n_shares, c1 = total * (s + 1) / n_shares, n = c1 - c0;
    int boxes = 0;
    for (int c = c0; c < c1; ++c) boxes += columns_[c].first->detection_count[columns_[c].second];
    reset_inputs(sh.in, n, boxes, features_.size(), pixels);
    sh.rings.resize(n);
    sh.ticks.resize(n);
    for (int k = 0; k < n; ++k) {
      const auto [d, i] = columns_[c0 + k];
      fill_column(sh.in, w_.stats, features_, k, sh.encoder(m, *d, i));
      sh.rings[k] = history_.at(d->slot).data() + std::size_t(i) * net_.history_size();
      sh.ticks[k] = ticks_[d->slot];
    }
    net_.step(w_.params.data(), sh.in, std::span<float* const>(sh.rings), std::span<const int>(sh.ticks),
              sh.tape);
    for (int k = 0; k < n; ++k) {
      const auto [d, i] = columns_[c0 + k];
      d->action[i] = engine::Vec3(sh.tape.out(0, k), sh.tape.out(1, k), sh.tape.out(2, k));
    }
  }
  for (engine::Data* d : live) ++ticks_[d->slot];
}

}  // namespace swarmsim::policies
