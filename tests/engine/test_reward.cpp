// The reward terms against their closed forms (eqs. 4-7, crash, waypoint).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/reward.hpp"

namespace swarmsim::engine {
namespace {

Model two_agents() {
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  Scene s;
  s.name = "open";
  s.starts = {{0.0, 0.0, 3.0}, {3.0, 0.0, 3.0}};
  s.waypoints = {{0.0, 40.0, 3.0}, {0.0, 80.0, 3.0}};
  return compile(cfg, s, false);
}

TEST(Reward, TermsMatchTheirClosedForms) {
  const Model m = two_agents();
  const RewardConfig& c = m.cfg.reward;
  Data d = make_data(m, 1);
  d.nb_offset = {0, 1, 1};  // agent 0 sees agent 1, agent 1 sees nobody
  d.nb_index = {1};
  d.vel[0] = Vec3(0.0, 1.0, 0.0);
  d.cmd[0] = Vec3(0.0, 1.3, 0.0);
  const AgentBefore before{Vec3(0.0, 0.9, 0.0), 0, 0};
  const auto r = reward_terms(m, d, 0, before);
  const double a = 9.0 - c.d_ref * c.d_ref;
  EXPECT_DOUBLE_EQ(r[kSeparation], -c.w_sep * a * a);
  const double rn = 40.0, vs = c.v_ref * rn / std::sqrt(rn * rn + c.goal_smoothing * c.goal_smoothing);
  EXPECT_NEAR(r[kMigration], -c.w_mig * (1.0 - vs) * (1.0 - vs), 1e-12);
  EXPECT_NEAR(r[kControl], -c.w_u * 16.0, 1e-9);  // (1.3 - 0.9) / 0.1 = 4 m/s^2
  EXPECT_EQ(r[kCrash], 0.0);
  EXPECT_EQ(r[kWaypoint], 0.0);
  EXPECT_EQ(reward_terms(m, d, 1, agent_before(d, 1))[kSeparation], 0.0);  // no neighbours
}

TEST(Reward, CrashAndWaypointCountOnTheirTickOnly) {
  const Model m = two_agents();
  Data d = make_data(m, 1);
  d.waypoint[0] = 2;
  d.crashed[1] = 1;
  EXPECT_EQ(reward_terms(m, d, 0, {d.vel[0], 0, 0})[kWaypoint], 2 * m.cfg.reward.waypoint_bonus);
  EXPECT_EQ(reward_terms(m, d, 1, {d.vel[1], 0, 0})[kCrash], -m.cfg.reward.crash_penalty);
  for (double term : reward_terms(m, d, 1, agent_before(d, 1))) EXPECT_EQ(term, 0.0);  // crashed before
}

}  // namespace
}  // namespace swarmsim::engine
