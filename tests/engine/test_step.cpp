#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/metrics.hpp"
#include "engine/perception.hpp"
#include "engine/rollout.hpp"
#include "engine/step.hpp"

namespace swarmsim::engine {
namespace {

Scene open_field(int agents, double spacing = 3.0) {
  Scene s;
  s.name = "open";
  for (int i = 0; i < agents; ++i) s.starts.push_back({spacing * i, 0.0, 3.0});
  s.waypoints.push_back({0.0, 20.0, 3.0});
  return s;
}

EngineConfig quiet() {
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  cfg.los.sigma_deg = 0;
  cfg.sim.t_max = 30;
  return cfg;
}

// Each agent flies at `speed` towards its migration point.
ActFn go_to_goal(const Model& m, double speed) {
  return [&m, speed](std::span<Data* const> live) {
    for (Data* d : live)
      for (int i = 0; i < d->n; ++i) d->action[i] = speed * reference_direction(m, *d, i);
  };
}

TEST(Step, GoalSeekingReachesTheWaypointAndSucceeds) {
  const Model m = compile(quiet(), open_field(1), false);
  Batch eps(m, 1, 1);
  rollout(m, eps, go_to_goal(m, 2.0));
  const Data& d = eps[0];
  EXPECT_TRUE(d.done);
  EXPECT_TRUE(d.success);
  EXPECT_EQ(d.waypoint[0], 1);
  // 17 m at 2 m/s plus the acceleration phase; the episode ends inside r_acc.
  EXPECT_GT(d.t, 8.5);
  EXPECT_LT(d.t, 10.5);
  EXPECT_LT((d.pos[0] - Vec3(0, 20, 3)).norm(), m.scene.acceptance_radius);
  EXPECT_NEAR(d.heading[0], M_PI / 2, 0.05);  // line of sight along the motion (+y)
}

TEST(Step, YawGlancesSweepTheHeadingAndTheBodyFollows) {
  EngineConfig cfg = quiet();
  cfg.los.glance_deg = 60;
  cfg.los.glance_period = 2.0;  // s = 20 ticks
  const Model m = compile(cfg, open_field(2), false);
  Data d = make_data(m, 7);
  double lo = 0, hi = 0, body_lo = 0, body_hi = 0;
  std::vector<double> offsets;  // heading - motion direction, agent 0, per tick
  for (int k = 0; k < 60; ++k) {
    observe(m, d);
    for (int i = 0; i < d.n; ++i) d.action[i] = Vec3(0, 2, 0);
    advance(m, d);
    if (k < 20) continue;  // up to speed: the motion direction is +y
    const double off = std::remainder(d.heading[0] - M_PI / 2, 2 * M_PI);
    const Vec3 x = d.att[0] * Vec3::UnitX();
    const double body = std::remainder(std::atan2(x.y(), x.x()) - M_PI / 2, 2 * M_PI);
    offsets.push_back(off);
    lo = std::min(lo, off), hi = std::max(hi, off);
    body_lo = std::min(body_lo, body), body_hi = std::max(body_hi, body);
  }
  // 60 deg sin(pi t + phase), sampled every 0.1 s: the extremes are within 1 - cos(9 deg) of 60.
  EXPECT_NEAR(hi, M_PI / 3, 0.02);
  EXPECT_NEAR(lo, -M_PI / 3, 0.02);
  for (std::size_t k = 20; k < offsets.size(); ++k) EXPECT_NEAR(offsets[k], offsets[k - 20], 1e-3);  // period 2 s
  // The camera is on the body: it follows the sweep with the attitude loop's small lag.
  EXPECT_GT(body_hi, 0.8 * M_PI / 3);
  EXPECT_LT(body_lo, -0.8 * M_PI / 3);
  // Each agent has its own phase.
  EXPECT_GT(std::abs(std::remainder(d.heading[0] - d.heading[1], 2 * M_PI)), 1e-3);
}

TEST(Step, CommandsAreLimitedBeforeTheyFly) {
  EngineConfig cfg = quiet();
  cfg.limits.v_max = 1.5;
  const Model m = compile(cfg, open_field(1), false);
  Data d = make_data(m, 0);
  for (int k = 0; k < 40; ++k) {
    observe(m, d);
    d.action[0] = Vec3(0, 10, 0);
    advance(m, d);
    ASSERT_LE(d.cmd[0].norm(), 1.5 + 1e-12);
  }
  EXPECT_NEAR(d.vel[0].y(), 1.5, 0.05);
}

TEST(Step, SameSeedSameDigestOtherSeedOtherDigest) {
  auto digest = [](std::uint64_t seed) {
    EngineConfig cfg;  // jitter on
    const Model m = compile(cfg, open_field(3), false);
    Batch eps(m, seed, 1);
    rollout(m, eps, go_to_goal(m, 2.0));
    return eps[0].digest.hex();
  };
  EXPECT_EQ(digest(5), digest(5));
  EXPECT_NE(digest(5), digest(6));
}

TEST(Step, DigestsDoNotDependOnThreadCount) {
  EngineConfig cfg;
  cfg.sim.t_max = 4;
  const Model m = compile(cfg, open_field(20, 2.0), false);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Batch eps(m, 10, 3);
    rollout(m, eps, go_to_goal(m, 2.5));
    std::vector<std::string> out;
    for (auto& d : eps.episodes()) out.push_back(d.digest.hex());
    return out;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);
}

TEST(Step, AnAgentsFlightDoesNotDependOnTheOthers) {
  const EngineConfig cfg = quiet();
  const Model alone = compile(cfg, open_field(1, 50.0), false);
  const Model crowd = compile(cfg, open_field(4, 50.0), false);
  Data a = make_data(alone, 3), c = make_data(crowd, 3);
  for (int k = 0; k < 30; ++k) {
    observe(alone, a), observe(crowd, c);
    a.action[0] = c.action[0] = Vec3(0.5, 1.0, 0.1);
    for (int i = 1; i < c.n; ++i) c.action[i] = Vec3(-1, 0, 0);
    advance(alone, a), advance(crowd, c);
  }
  EXPECT_EQ(a.pos[0], c.pos[0]);  // bit-identical
  EXPECT_EQ(a.vel[0], c.vel[0]);
}

TEST(Step, HeadOnDronesCrashAndEndTheEpisode) {
  Scene s = open_field(2, 6.0);
  const Model m = compile(quiet(), s, false);
  Data d = make_data(m, 0);
  while (!d.done) {
    observe(m, d);
    d.action[0] = Vec3(2, 0, 0), d.action[1] = Vec3(-2, 0, 0);
    advance(m, d);
  }
  EXPECT_EQ(d.crashed[0], 1);
  EXPECT_EQ(d.crashed[1], 1);
  EXPECT_FALSE(d.success);
  EXPECT_EQ(d.metrics.crashes, 2);
  // They meet near x = 3 after about 1.5 s of flight, not later.
  EXPECT_LT(d.t, 2.5);
  // Both hit a drone at the same inner tick of the last control tick, where their traces touch.
  EXPECT_EQ(d.crash_hit[0], CrashHit::kDrone);
  EXPECT_EQ(d.crash_hit[1], CrashHit::kDrone);
  EXPECT_EQ(d.crash_time[0], d.crash_time[1]);
  EXPECT_GT(d.crash_time[0], d.t - m.cfg.sim.dt_control);
  EXPECT_LE(d.crash_time[0], d.t + 1e-12);
  const int k = static_cast<int>(std::lround((d.crash_time[0] - (d.t - m.cfg.sim.dt_control)) / m.dt_inner)) - 1;
  const int steps = m.cfg.sim.inner_steps;
  const auto gap = [&](int tick) { return (d.inner_pos[tick] - d.inner_pos[steps + tick]).norm(); };
  EXPECT_LT(gap(k), 2 * m.cfg.quad.r_body);
  if (k > 0) {
    EXPECT_GE(gap(k - 1), 2 * m.cfg.quad.r_body);
  }
  const EpisodeMetrics e = episode_metrics(m, d);
  ASSERT_EQ(e.crash_log.size(), 2u);
  EXPECT_EQ(e.crash_log[0].agent, 0);
  EXPECT_EQ(e.crash_log[1].agent, 1);
  EXPECT_EQ(e.crash_log[0].hit, CrashHit::kDrone);
}

TEST(Step, FlyingIntoATreeOrTheGroundCrashes) {
  Scene s = open_field(2, 10.0);
  s.cylinders.push_back({0.0, 4.0, 1.0, 10.0, 1});
  const Model m = compile(quiet(), s, false);
  Data d = make_data(m, 0);
  for (int k = 0; k < 60 && !(d.crashed[0] && d.crashed[1]); ++k) {
    observe(m, d);
    d.action[0] = Vec3(0, 2, 0);   // straight into the trunk at y = 3
    d.action[1] = Vec3(0, 0, -2);  // straight down
    advance(m, d);
  }
  EXPECT_EQ(d.crashed[0], 1);
  EXPECT_LT(d.pos[0].y(), 4.0 - 1.0 - 0.25 + 0.05);
  EXPECT_EQ(d.crashed[1], 1);
  EXPECT_LT(d.pos[1].z(), 0.3);
  EXPECT_EQ(d.crash_hit[0], CrashHit::kObstacle);
  EXPECT_EQ(d.crash_hit[1], CrashHit::kGround);
  const EpisodeMetrics e = episode_metrics(m, d);
  ASSERT_EQ(e.crash_log.size(), 2u);
  EXPECT_LE(e.crash_log[0].t, e.crash_log[1].t);  // in the order they crashed
  for (const Crash& c : e.crash_log) {
    EXPECT_EQ(c.hit, d.crash_hit[c.agent]);
    EXPECT_EQ(c.t, d.crash_time[c.agent]);
    EXPECT_GT(c.t, 0.5);  // 2.75 m to either surface at 2 m/s, after the velocity loop's lag
  }
}

// Issue 30: whatever breaks the numbers stops the run naming the episode, the agent and the
// tick, in the parallel tick as in the single-episode advance; nothing flies on as NaN.
std::string fault_of(const Model& m, Batch& eps, const ActFn& act) {
  try {
    rollout(m, eps, act);
  } catch (const NumericFault& e) {
    return e.what();
  }
  return "";
}

TEST(NumericFaults, ANonFiniteCommandNamesEpisodeAgentAndTick) {
  omp_set_num_threads(2);
  const Model m = compile(quiet(), open_field(4), false);
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Batch eps(m, 7, 2);
    const std::string what = fault_of(m, eps, [&](std::span<Data* const> live) {
      go_to_goal(m, 2.0)(live);
      for (Data* d : live)
        if (d->seed == 8 && d->step == 12) d->action[2].y() = bad;
    });
    EXPECT_NE(what.find("episode seed 8, agent 2, tick 12"), std::string::npos) << what;
    EXPECT_NE(what.find("non-finite velocity"), std::string::npos) << what;
  }
}

TEST(NumericFaults, AnIntegratorFailureOrADivergedStateIsAFault) {
  const Model m = compile(quiet(), open_field(3), false);
  Data d = make_data(m, 5);
  observe(m, d);
  d.action.assign(3, Vec3(1, 0, 0));
  d.rate[1] = Vec3(1e300, 0, 0);  // no step size CVODE can take
  try {
    advance(m, d);
    ADD_FAILURE() << "no fault";
  } catch (const NumericFault& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("episode seed 5, agent 1, tick 0"), std::string::npos) << what;
    EXPECT_TRUE(what.find("integrator failed") != std::string::npos || what.find("diverged") != std::string::npos)
        << what;
  }
  Data far = make_data(m, 5);
  observe(m, far);
  far.action.assign(3, Vec3(1, 0, 0));
  far.pos[2] = Vec3(2e7, 0, 3);  // finite, but beyond any flight
  EXPECT_THROW(advance(m, far), NumericFault);
  EXPECT_NE(far.fault[2].find("diverged"), std::string::npos) << far.fault[2];
  EXPECT_TRUE(far.fault[0].empty() && far.fault[1].empty());
}

TEST(Perception, FovNeighbourSetFollowsEquationOne) {
  Scene s;
  s.starts = {{0, 0, 3}, {5, 0, 3}, {0, 5, 3}, {-5, 0, 3}, {15, 1, 3}, {4, 4.2, 3}};
  s.waypoints = {{100, 0, 3}};
  s.cylinders.push_back({2.0, 2.0, 0.5, 10.0, 1});  // on the line from 0 to agent 5
  EngineConfig cfg = quiet();
  cfg.fov.omega_deg = 120;
  cfg.fov.range = 10;
  const Model m = compile(cfg, s, false);
  Data d = make_data(m, 0);
  d.heading[0] = 0;  // looking along +x
  EXPECT_TRUE(in_fov(m, d, 0, 1));   // ahead, 5 m
  EXPECT_FALSE(in_fov(m, d, 0, 2));  // 90 deg off the line of sight
  EXPECT_FALSE(in_fov(m, d, 0, 3));  // behind
  EXPECT_FALSE(in_fov(m, d, 0, 4));  // beyond R
  EXPECT_FALSE(in_fov(m, d, 0, 5));  // 46 deg off but behind the trunk
  neighbour_set(m, d);
  const std::vector<int> n0(d.nb_index.begin() + d.nb_offset[0], d.nb_index.begin() + d.nb_offset[1]);
  EXPECT_EQ(n0, std::vector<int>{1});
}

TEST(Perception, FovMemoryHoldsADroneSeenRecentlyWhileWithinRange) {
  Scene s;
  s.starts = {{0, 0, 3}, {5, 0, 3}, {0, 6, 3}};
  s.waypoints = {{100, 0, 3}};
  EngineConfig cfg = quiet();
  cfg.fov.omega_deg = 120;
  cfg.fov.range = 10;
  cfg.fov.memory = 1.0;  // s = 10 ticks at dt_control 0.1
  const Model m = compile(cfg, s, false);
  ASSERT_EQ(m.fov_memory_ticks, 10);
  Data d = make_data(m, 0);
  auto n0 = [&] {  // what agent 0 knows of; N_i(t) itself never remembers
    neighbour_set(m, d);
    const std::span<const int> known = known_neighbours(m, d, 0), fov = fov_neighbours(d, 0);
    EXPECT_TRUE(std::includes(known.begin(), known.end(), fov.begin(), fov.end()));
    EXPECT_EQ(fov.size(), in_fov(m, d, 0, 1) ? 1u : 0u);
    return std::vector<int>(known.begin(), known.end());
  };
  d.heading[0] = 0;  // agent 1 ahead; agent 2 beside, never seen
  EXPECT_EQ(n0(), std::vector<int>{1});
  d.heading[0] = M_PI;  // turn away: 1 is remembered for 10 ticks, not 11
  for (d.step = 1; d.step <= 10; ++d.step) EXPECT_EQ(n0(), std::vector<int>{1}) << d.step;
  EXPECT_TRUE(n0().empty());
  d.heading[0] = 0;  // seen again at tick 11, then out of range at tick 12 although remembered
  EXPECT_EQ(n0(), std::vector<int>{1});
  d.heading[0] = M_PI;
  d.step = 12;
  d.pos[1] = Vec3(10.5, 0, 3);
  EXPECT_TRUE(n0().empty());
  reset(m, d, 1);  // a new episode forgets
  d.heading[0] = M_PI;
  EXPECT_TRUE(n0().empty());
}

TEST(Perception, ImuCarriesStateAndReferenceDirection) {
  const Model m = compile(quiet(), open_field(1), false);
  Data d = make_data(m, 0);
  d.vel[0] = Vec3(1, 2, 3);
  imu_sample(m, d, 0);
  EXPECT_FLOAT_EQ(d.imu[1], 2.0f);
  // The start faces the waypoint (+y): R = Rz(90 deg), stored row-major.
  EXPECT_NEAR(d.imu[6 + 1], -1.0f, 1e-6);  // R(0, 1)
  EXPECT_NEAR(d.imu[6 + 3], 1.0f, 1e-6);   // R(1, 0)
  EXPECT_NEAR(d.imu[6 + 8], 1.0f, 1e-6);   // R(2, 2)
  EXPECT_NEAR(d.imu[15 + 1], 1.0f, 1e-6);  // reference direction +y
  EXPECT_NEAR(d.imu[15 + 0], 0.0f, 1e-6);
}

}  // namespace
}  // namespace swarmsim::engine
