#include "engine/reward.hpp"

#include <cmath>
#include <span>

#include "engine/perception.hpp"

namespace swarmsim::engine {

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
  if (d.crashed[i]) r[kCrash] = -c.crash_penalty;
  r[kWaypoint] = c.waypoint_bonus * (d.waypoint[i] - before.waypoint);
  return r;
}

}  // namespace swarmsim::engine
