// The reward terms against their closed forms (eqs. 4-9, crash, waypoint).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/failure.hpp"
#include "engine/reward.hpp"

namespace swarmsim::engine {
namespace {

Model two_agents(const RewardConfig& reward = {}, std::vector<Cylinder> trees = {}) {
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  cfg.reward = reward;
  Scene s;
  s.name = "open";
  s.starts = {{0.0, 0.0, 3.0}, {3.0, 0.0, 3.0}};
  s.waypoints = {{0.0, 40.0, 3.0}, {0.0, 80.0, 3.0}};
  s.cylinders = std::move(trees);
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
  EXPECT_EQ(r[kClearance], 0.0);  // off by default
  EXPECT_EQ(r[kCrash], 0.0);
  EXPECT_EQ(r[kWaypoint], 0.0);
  EXPECT_EQ(reward_terms(m, d, 1, agent_before(d, 1))[kSeparation], 0.0);  // no neighbours
}

// Agent 0 at (0, 0, 3): its neighbour 3 m away, a tree's surface 4 m away (axis at y = 5,
// radius 1), the ground 3 m below; each limit set 1 m beyond, so each shortfall is 1 m.
TEST(Reward, ClearancePenalisesEachShortfallSquared) {
  RewardConfig c;
  c.w_agent = 2.0, c.d_agent = 4.0;
  c.w_obstacle = 3.0, c.d_obstacle = 5.0, c.z_min = 4.0;
  const Model m = two_agents(c, {Cylinder{.x = 0.0, .y = 5.0, .radius = 1.0}});
  Data d = make_data(m, 1);
  EXPECT_NEAR(reward_terms(m, d, 0, agent_before(d, 0))[kClearance], -(2.0 * 1.0 + 3.0 * (1.0 + 1.0)), 1e-12);
  d.pos[0] = Vec3(0.0, 0.5, 3.5);  // 0.5 m nearer the tree and 0.5 m higher: shortfalls 1.5 and 0.5 m
  const double agent = 4.0 - std::sqrt(9.0 + 0.25 + 0.25);
  EXPECT_NEAR(reward_terms(m, d, 0, agent_before(d, 0))[kClearance],
              -(2.0 * agent * agent + 3.0 * (1.5 * 1.5 + 0.5 * 0.5)), 1e-12);
  d.failed[1] = kGone;  // a drone that left the world is no obstacle
  EXPECT_NEAR(reward_terms(m, d, 0, agent_before(d, 0))[kClearance], -3.0 * (1.5 * 1.5 + 0.5 * 0.5), 1e-12);
  d.pos[0] = Vec3(-20.0, 0.0, 30.0);  // clear of all: no penalty
  EXPECT_EQ(reward_terms(m, d, 0, agent_before(d, 0))[kClearance], 0.0);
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
