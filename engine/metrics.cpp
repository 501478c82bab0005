#include "engine/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/failure.hpp"
#include "engine/perception.hpp"

namespace swarmsim::engine {

void accumulate_metrics(const Model& m, Data& d) {
  auto& s = d.metrics;
  const World& w = *d.world;
  double group = 0, order = 0, speed = 0;
  int with_neighbours = 0, flying = 0;
  for (int i = 0; i < d.n; ++i) {
    if (d.crashed[i] || failed(d, i)) continue;  // survivors only
    ++flying;
    speed += d.vel[i].norm();
    if (w.scene.obstacle_metric && !w.obstacles.empty())
      s.d_min_obs = std::min(s.d_min_obs, w.obstacles.distance(w.scene, d.pos[i], s.d_min_obs));
    for (int j = i + 1; j < d.n; ++j)
      if (!d.crashed[j] && !failed(d, j)) s.d_min_uav = std::min(s.d_min_uav, (d.pos[j] - d.pos[i]).norm());
    const std::span<const int> nb = fov_neighbours(d, i);
    double dist = 0, align = 0;
    std::size_t survivors = 0;
    for (int j : nb) {
      if (failed(d, j)) continue;  // a hovering failed drone is seen but is not the group
      ++survivors;
      dist += (d.pos[j] - d.pos[i]).norm();
      const double norms = d.vel[i].norm() * d.vel[j].norm();
      align += norms > 1e-9 ? d.vel[i].dot(d.vel[j]) / norms : 1.0;
    }
    if (survivors == 0) continue;
    group += dist / static_cast<double>(survivors);
    order += align / static_cast<double>(survivors);
    ++with_neighbours;
  }
  if (with_neighbours > 0) {
    s.group_sum += group / with_neighbours;
    s.order_sum += order / with_neighbours;
    ++s.group_ticks;
  }
  if (flying > 0) s.speed_sum += speed / flying;
  ++s.ticks;
}

EpisodeMetrics episode_metrics(const Model& m, const Data& d) {
  const auto& s = d.metrics;
  EpisodeMetrics e;
  if (d.world->scene.obstacle_metric && !d.world->obstacles.empty()) e.d_min_obs = s.d_min_obs;
  e.d_min_uav = d.n > 1 ? s.d_min_uav : 0.0;
  e.d_g = s.group_ticks ? s.group_sum / s.group_ticks : 0.0;
  e.phi_order = s.group_ticks ? s.order_sum / s.group_ticks : 0.0;
  e.speed = s.ticks ? s.speed_sum / s.ticks : 0.0;
  e.success = d.success;
  e.crashes = s.crashes;
  for (int i = 0; i < d.n; ++i)
    if (d.crashed[i]) e.crash_log.push_back({i, d.crash_time[i], d.crash_hit[i]});
  std::stable_sort(e.crash_log.begin(), e.crash_log.end(), [](const Crash& a, const Crash& b) { return a.t < b.t; });
  e.policy_failures = d.policy_failures;
  e.sim_time_s = d.t;
  if (m.cfg.failure.count > 0) {
    e.failed_agents.emplace();
    for (int i = 0; i < d.n; ++i)
      if (failed(d, i)) e.failed_agents->push_back({i, d.fail_time[i], name_of(m.cfg.failure.mode)});
  }
  return e;
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd r;
  r.count = static_cast<int>(values.size());
  if (values.empty()) return r;
  for (double v : values) r.mean += v;
  r.mean /= r.count;
  double var = 0;
  for (double v : values) var += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(var / r.count);
  return r;
}

}  // namespace swarmsim::engine
