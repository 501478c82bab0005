#include "engine/reward.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/failure.hpp"
#include "engine/perception.hpp"
#include "engine/world.hpp"

namespace swarmsim::engine {

namespace {

double shortfall2(double limit, double distance) {
  const double s = std::max(0.0, limit - distance);
  return s * s;
}

double clearance_penalty(const Model& m, const Data& d, int i) {
  const RewardConfig& c = m.cfg.reward;
  double p = 0;
  if (c.w_agent > 0) {
    double agents = 0;
    for (int j = 0; j < d.n; ++j)
      if (j != i && !gone(d, j)) agents += shortfall2(c.d_agent, (d.pos[i] - d.pos[j]).norm());
    p += c.w_agent * agents;
  }
  if (c.w_obstacle > 0) {
    const World& w = *d.world;
    // The index answers +infinity beyond its horizon (or with no obstacles): no shortfall.
    const double obstacle = w.obstacles.distance(w.scene, d.pos[i], c.d_obstacle);
    p += c.w_obstacle * (shortfall2(c.d_obstacle, obstacle) + (w.scene.ground ? shortfall2(c.z_min, d.pos[i].z()) : 0.0));
  }
  return p;
}

}  // namespace

AgentBefore agent_before(const Data& d, int i) { return {d.vel[i], d.waypoint[i], d.crashed[i]}; }

std::array<double, kRewardTerms> reward_terms(const Model& m, const Data& d, int i, const AgentBefore& before) {
  const RewardConfig& c = m.cfg.reward;
  std::array<double, kRewardTerms> r{};
  if (before.crashed) return r;
  if (const std::span<const int> nb = fov_neighbours(d, i); !nb.empty()) {
    double sep = 0;
    for (int j : nb) {
      const double a = (d.pos[i] - d.pos[j]).squaredNorm() - c.d_ref * c.d_ref;
      sep += a * a;
    }
    r[kSeparation] = -c.w_sep * sep / static_cast<double>(nb.size());
  }
  const Vec3 to_goal = to_vec(current_waypoint(m, d, i)) - d.pos[i];
  const Vec3 v_star = c.v_ref * to_goal / std::sqrt(to_goal.squaredNorm() + c.goal_smoothing * c.goal_smoothing);
  r[kMigration] = -c.w_mig * (d.vel[i] - v_star).squaredNorm();
  r[kControl] = -c.w_u * ((d.cmd[i] - before.vel) / m.cfg.sim.dt_control).squaredNorm();
  r[kClearance] = -clearance_penalty(m, d, i);
  if (d.crashed[i]) r[kCrash] = -c.crash_penalty;
  r[kWaypoint] = c.waypoint_bonus * (d.waypoint[i] - before.waypoint);
  return r;
}

}  // namespace swarmsim::engine
