#include "policies/baselines.hpp"

#include <algorithm>
#include <vector>

#include "engine/failure.hpp"
#include "engine/perception.hpp"

namespace swarmsim::policies {

using engine::Vec3;

void GoalPolicy::act(const engine::Model& m, std::span<engine::Data* const> live) {
  for (engine::Data* d : live)
    for (int i = 0; i < d->n; ++i) d->action[i] = cfg_.v_ref * engine::reference_direction(m, *d, i);
}

Vec3 FlockingPolicy::command(const engine::Model& m, const engine::Data& d, int i) const {
  const Vec3 p = d.pos[i];
  Vec3 migrate = cfg_.v_ref * engine::reference_direction(m, d, i);
  Vec3 social = Vec3::Zero();
  Vec3 mean_v = Vec3::Zero();
  int count = 0;
  auto react = [&](int j) {
    const Vec3 away = p - d.pos[j];
    const double dist = std::max(away.norm(), 1e-6);
    const double gap = dist - cfg_.d_ref;
    social += (gap < 0 ? -cfg_.k_rep * gap / dist : -cfg_.k_att * gap) * away / dist;
    mean_v += d.vel[j];
    ++count;
  };
  if (cfg_.omnidirectional) {
    for (int j = 0; j < d.n; ++j)
      if (j != i && !d.crashed[j] && !engine::gone(d, j) && (d.pos[j] - p).norm() <= m.cfg.fov.range) react(j);
  } else {
    for (int j : engine::fov_neighbours(d, i)) react(j);
  }
  if (count > 0) social += cfg_.k_align * (mean_v / count - d.vel[i]);
  thread_local std::vector<engine::ObstacleRef> near;
  const Vec3 ahead = p + cfg_.lookahead * d.vel[i];
  const engine::World& w = *d.world;
  w.obstacles.near(w.scene, ahead, cfg_.obs_range, near);
  Vec3 push = Vec3::Zero();
  for (const auto& o : near) {
    Vec3 n = engine::obstacle_normal(w.scene, o, ahead);
    n.z() = 0;
    if (n.norm() < 1e-9) continue;
    n.normalize();
    push += cfg_.k_obs * (cfg_.obs_range - o.distance) * n;
    // Slide around the trunk: turn the part of the migration that points into it sideways.
    const double into = migrate.dot(n);
    if (into < 0) {
      Vec3 side(-n.y(), n.x(), 0.0);
      if (side.dot(migrate) < 0) side = -side;
      migrate += cfg_.slip * (-into) * (n + side);
    }
  }
  return migrate + social + push;
}

void FlockingPolicy::act(const engine::Model& m, std::span<engine::Data* const> live) {
  for (engine::Data* d : live)
    for (int i = 0; i < d->n; ++i) d->action[i] = command(m, *d, i);
}

}  // namespace swarmsim::policies
