// The NMPC problem on its own: derivatives, behaviour in free space, safety constraints,
// failure reporting, and the binary request/response form.
#include "expert/nmpc.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace swarmsim::expert {
namespace {

// A drone at p0 with velocity v0 bound for goal, alone.
Problem flight(const Vec3& p0, const Vec3& v0, const Vec3& goal) {
  Problem p;
  p.p0 = p0;
  p.v0 = v0;
  p.goal = goal;
  return p;
}

// A drone among two neighbours, a tree and a building wall, with a non-trivial warm start
// (so that the derivative check runs away from symmetric points and box kinks).
Problem crowded_problem(const ExpertConfig& cfg) {
  Problem p = flight({0.0, 0.0, 5.0}, {1.5, 0.3, 0.1}, {30.0, 5.0, 5.0});
  p.neighbours = {{{1.5, 1.8, 5.2}, {1.4, 0.2, 0.0}}, {{-0.7, -2.1, 4.9}, {1.6, 0.5, 0.05}}};
  ObstacleShape tree;
  tree.kind = ObstacleShape::kCylinder;
  tree.a = {4.0, 1.7, 0.8};
  tree.b = {0, 0, 0};
  ObstacleShape wall;
  wall.kind = ObstacleShape::kBox;
  wall.a = {1.1, -6.0, 0.0};
  wall.b = {4.3, -2.9, 10.0};
  p.obstacles = {tree, wall};
  p.warm_u.resize(3 * cfg.horizon);
  for (std::size_t k = 0; k < p.warm_u.size(); ++k) p.warm_u[k] = 0.7 * std::sin(0.37 * k + 0.2);
  return p;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Over the paper's cost and with the altitude term (expert.w_alt).
class NmpcDerivatives : public ::testing::TestWithParam<bool> {};

TEST_P(NmpcDerivatives, DerivativeCheckerFindsNoErrors) {
  ExpertConfig cfg;
  cfg.w_alt = GetParam() ? 0.3 : 0.0;
  cfg.prune_margin = 100;  // keep every safety row so that all of them are checked
  cfg.agent_penalty = cfg.obstacle_penalty = 10;  // slack terms are linear; a 1e5 cost swamps f's finite differences
  const std::string log = std::string(SWARMSIM_BINARY_DIR) + "/nmpc_derivative_test_" +
                          (GetParam() ? "altitude" : "paper") + ".log";
  std::remove(log.c_str());
  NmpcSolver solver(cfg, {{"derivative_test", "second-order"},
                          {"derivative_test_tol", "1e-5"},
                          {"derivative_test_perturbation", "1e-6"},
                          {"output_file", log},
                          {"file_print_level", "5"},
                          {"max_iter", "1"}});
  solver.solve(crowded_problem(cfg));
  const std::string out = slurp(log);
  ASSERT_NE(out.find("Starting derivative checker for second derivatives"), std::string::npos)
      << out.substr(0, 2000);
  EXPECT_NE(out.find("No errors detected by derivative checker"), std::string::npos)
      << out.substr(0, 8000);
  EXPECT_EQ(out.find("Derivative checker detected"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Nmpc, NmpcDerivatives, ::testing::Bool());

// Closed loop on the prediction model itself: execute u_0, shift, re-solve; returns the state
// after `ticks` control periods.
Problem fly(const ExpertConfig& cfg, Problem p, int ticks) {
  NmpcSolver solver(cfg);
  for (int t = 0; t < ticks; ++t) {
    const Solution s = solver.solve(p);
    EXPECT_TRUE(s.ok()) << "status " << s.status << " at tick " << t;
    p.p0 = s.p(1);
    p.v0 = s.v(1);
    p.warm_u.assign(s.x.size() / 3, 0.0);
    for (int l = 0; l + 1 < cfg.horizon; ++l)
      for (int c = 0; c < 3; ++c) p.warm_u[3 * l + c] = s.u(l + 1)[c];
  }
  return p;
}

// A drone 1 m above the route's altitude, 60 m from its point: eq. (6) alone brings it down at
// v_ref / |r| (3.4 cm/s, 0.14 m in 4 s); w_alt 0.3 takes it 0.8 m down in that time.
TEST(Nmpc, AltitudeTermBringsADroneBackToTheRoutesHeight) {
  ExpertConfig cfg;
  const Problem high = flight({0, 0, 6}, {2, 0, 0}, {60, 0, 5});
  const double paper = fly(cfg, high, 40).p0.z();
  cfg.w_alt = 0.3;
  const double level = fly(cfg, high, 40).p0.z();
  EXPECT_GT(paper, 5.8);
  EXPECT_LT(level, 5.3);
  EXPECT_GT(level, 5.0);  // no overshoot below the route
}

TEST(Nmpc, FreeSpaceFliesToTheGoalAtVref) {
  const ExpertConfig cfg;
  const Problem p = fly(cfg, flight({0, 0, 5}, {0, 0, 0}, {200, 30, 5}), 80);
  const Vec3 dir = (p.goal - p.p0).normalized();
  EXPECT_NEAR(p.v0.norm(), cfg.v_ref, 0.03 * cfg.v_ref);
  EXPECT_GT(p.v0.normalized().dot(dir), 0.999);
  EXPECT_NEAR(p.p0.z(), 5.0, 1e-3);
}

// With safety_stride s the rows sit at steps 1, 1 + s, ...: there the distances hold to the
// solver's tolerance, and in between this plan cuts corners by millimetres (3 mm at stride 3;
// the bound is the sagitta (s dt v_rel / 2)^2 / (2 d): 6 cm for drones closing at 4 m/s, s = 2).
class NmpcSafetyStride : public ::testing::TestWithParam<int> {};

TEST_P(NmpcSafetyStride, HeadOnSafetyConstraintsHold) {
  ExpertConfig cfg;
  cfg.safety_stride = GetParam();
  cfg.d_agent_safety = 1.2;  // the geometry below is crafted for these distances
  cfg.d_obs_safety = 1.4;
  NmpcSolver solver(cfg);
  Problem p = flight({0, 0, 5}, {2, 0, 0}, {50, 0, 5});
  p.neighbours = {{{5.0, 0.05, 5.0}, {-2.0, 0.0, 0.0}}};  // flying straight at us
  ObstacleShape tree;
  tree.kind = ObstacleShape::kCylinder;
  tree.a = {3.5, -0.1, 0.9};
  tree.b = {0, 0, 0};
  ObstacleShape wall;
  wall.kind = ObstacleShape::kBox;
  wall.a = {0.0, -5.0, 0.0};
  wall.b = {6.0, -2.5, 10.0};
  p.obstacles = {tree, wall};
  const Solution s = solver.solve(p);
  ASSERT_TRUE(s.ok()) << "status " << s.status;
  double closest_agent = 1e9;
  for (int l = 1; l <= cfg.horizon; ++l) {
    const double tol = (l - 1) % cfg.safety_stride == 0 ? 1e-3 : 0.01;
    const Vec3 q = p.neighbours[0].p + l * cfg.dt * p.neighbours[0].v;
    closest_agent = std::min(closest_agent, (s.p(l) - q).norm());
    EXPECT_GE((s.p(l) - q).norm(), cfg.d_agent_safety - tol) << "step " << l;
    const Vec3 d = s.p(l) - tree.a;
    EXPECT_GE(std::hypot(d.x(), d.y()) - tree.a.z(), cfg.d_obs_safety - tol) << "step " << l;
    Vec3 off;
    for (int c = 0; c < 3; ++c)
      off[c] = std::max({0.0, wall.a[c] - s.p(l)[c], s.p(l)[c] - wall.b[c]});
    EXPECT_GE(off.norm(), cfg.d_obs_safety - tol) << "step " << l;
  }
  EXPECT_LT(closest_agent, cfg.d_agent_safety + 0.5);  // the constraint was actually binding
  EXPECT_LT(s.max_slack, 1e-6);  // the L1 penalty is exact on a feasible problem
  // Fewer rows, another optimum: the stride reaches the problem (a solve is a pure function).
  ExpertConfig every_step = cfg;
  every_step.safety_stride = 1;
  const Solution all = NmpcSolver(every_step).solve(p);
  double moved = 0;
  for (int l = 1; l <= cfg.horizon; ++l) moved = std::max(moved, (s.p(l) - all.p(l)).norm());
  if (cfg.safety_stride == 1) EXPECT_EQ(moved, 0.0);
  else EXPECT_GT(moved, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Nmpc, NmpcSafetyStride, ::testing::Values(1, 2, 3));

// Eq. (4) averages over N_i(t) only; a neighbour outside it (privileged, beside or behind)
// still gets the eq. (8) rows.
TEST(Nmpc, UnseenNeighboursAreAvoidedButDoNotAttract) {
  ExpertConfig cfg;
  cfg.safety_stride = 1;  // rows at every step, where the closest approach below is checked
  NmpcSolver solver(cfg);
  Problem alone = flight({0, 0, 5}, {2, 0, 0}, {50, 0, 5});
  const Solution free = solver.solve(alone);
  ASSERT_TRUE(free.ok());
  Problem beside = alone;  // flying parallel 3.5 m to the left: farther than d_ref
  beside.neighbours = {{{0.0, 3.5, 5.0}, {2.0, 0.0, 0.0}, true}};
  const Solution drawn = solver.solve(beside);
  ASSERT_TRUE(drawn.ok());
  EXPECT_GT(drawn.p(cfg.horizon).y(), 0.1);  // seen: pulled towards d_ref
  beside.neighbours[0].seen = false;
  const Solution ignored = solver.solve(beside);
  ASSERT_TRUE(ignored.ok());
  for (int l = 1; l <= cfg.horizon; ++l)
    EXPECT_NEAR((ignored.p(l) - free.p(l)).norm(), 0.0, 1e-3) << "step " << l;

  Problem head_on = alone;
  head_on.neighbours = {{{5.0, 0.05, 5.0}, {-2.0, 0.0, 0.0}, false}};
  const Solution s = solver.solve(head_on);
  ASSERT_TRUE(s.ok());
  double closest = 1e9;
  for (int l = 1; l <= cfg.horizon; ++l)
    closest = std::min(closest, (s.p(l) - (head_on.neighbours[0].p + l * cfg.dt * head_on.neighbours[0].v)).norm());
  EXPECT_GE(closest, cfg.d_agent_safety - 1e-3);
  EXPECT_LT(closest, cfg.d_agent_safety + 0.5);
}

// The real drone tracks plans imperfectly and can end up where no plan meets the hard
// constraints: inside a tree's safety distance and heading in, below z_min, above v_max.
TEST(Nmpc, AStateThatViolatesTheConstraintsStillGetsARecoveringPlan) {
  ExpertConfig cfg;
  NmpcSolver solver(cfg);
  Problem p = flight({0, 0, 0.8}, {cfg.v_max + 0.3, 0, 0}, {40, 0, 3});
  ObstacleShape tree;
  tree.kind = ObstacleShape::kCylinder;
  tree.a = {0.5, 2.5, 1.0};  // surface 1.55 m away, inside d_obs_safety = 1.8
  tree.b = {0, 0, 0};
  p.obstacles = {tree};
  p.neighbours = {{{0.2, -1.2, 0.8}, {cfg.v_max, 0.4, 0}}};  // 1.2 m away and closing
  const Solution s = solver.solve(p);
  ASSERT_TRUE(s.ok()) << "status " << s.status;
  EXPECT_GT(s.max_slack, 0.0);  // the first steps cannot be made safe
  const int P = cfg.horizon;
  const Vec3 d = s.p(P) - tree.a;
  EXPECT_GE(std::hypot(d.x(), d.y()) - tree.a.z(), cfg.d_obs_safety - 1e-3);
  EXPECT_GE((s.p(P) - (p.neighbours[0].p + P * cfg.dt * p.neighbours[0].v)).norm(),
            cfg.d_agent_safety - 1e-3);
  EXPECT_GE(s.p(P).z(), cfg.z_min - 1e-6);
  EXPECT_LE(s.v(P).x(), cfg.v_max + 1e-6);
  EXPECT_LT(s.v(1).x(), p.v0.x());  // braking back under v_max from the first step
}

TEST(Nmpc, IterationLimitIsReportedAsFailure) {
  ExpertConfig cfg;
  cfg.ipopt.max_iter = 1;
  NmpcSolver solver(cfg);
  const Solution s = solver.solve(crowded_problem(cfg));
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.iterations, 2);  // the first attempt, then the retry
  cfg.ipopt.retry = false;
  EXPECT_EQ(NmpcSolver(cfg).solve(crowded_problem(cfg)).iterations, 1);
}

TEST(Nmpc, SolveIsAPureFunctionOfItsInputs) {
  ExpertConfig cfg;
  NmpcSolver a(cfg), b(cfg);
  const Problem p = crowded_problem(cfg);
  Problem other = p;
  other.p0.x() += 0.3;
  a.solve(other);  // a different history must not change the next result
  const Solution sa = a.solve(p), sb = b.solve(p);
  ASSERT_TRUE(sa.ok());
  EXPECT_EQ(sa.x, sb.x);
  EXPECT_EQ(sa.objective, sb.objective);
  EXPECT_EQ(sa.duals.lambda, sb.duals.lambda);
  Problem warm = p;  // likewise from warm multipliers, after a cold solve
  warm.warm_duals = sa.duals;
  ASSERT_TRUE(warm_starts_duals(cfg, warm));
  const Solution wa = a.solve(warm), wb = b.solve(warm);
  ASSERT_TRUE(wa.ok());
  EXPECT_EQ(wa.x, wb.x);
  EXPECT_EQ(wa.duals.z_l, wb.duals.z_l);
}

TEST(Nmpc, BinaryFormRoundTrips) {
  ExpertConfig cfg;
  Problem p = crowded_problem(cfg);
  p.neighbours[1].seen = false;
  p.warm_duals = {{0.5, 0.25}, {1.5}, {-2.0, 3.0, 4.0}};
  std::vector<char> buf;
  serialize(p, buf);
  Problem q;
  ASSERT_TRUE(deserialize(buf.data(), buf.size(), q));
  EXPECT_EQ(q.p0, p.p0);
  EXPECT_EQ(q.neighbours.size(), 2u);
  EXPECT_EQ(q.neighbours[1].v, p.neighbours[1].v);
  EXPECT_TRUE(q.neighbours[0].seen);
  EXPECT_FALSE(q.neighbours[1].seen);
  EXPECT_EQ(q.obstacles[1].kind, ObstacleShape::kBox);
  EXPECT_EQ(q.obstacles[1].b, p.obstacles[1].b);
  EXPECT_EQ(q.warm_u, p.warm_u);
  EXPECT_EQ(q.warm_duals.z_l, p.warm_duals.z_l);
  EXPECT_EQ(q.warm_duals.z_u, p.warm_duals.z_u);
  EXPECT_EQ(q.warm_duals.lambda, p.warm_duals.lambda);
  EXPECT_FALSE(deserialize(buf.data(), buf.size() - 1, q));  // truncated
  Solution s;
  s.status = 1;
  s.iterations = 7;
  s.objective = 2.5;
  s.max_slack = 0.25;
  s.x = {1, 2, 3};
  s.duals = {{0.125}, {}, {7.0, -8.0}};
  serialize(s, buf);
  Solution t;
  ASSERT_TRUE(deserialize(buf.data(), buf.size(), t));
  EXPECT_EQ(t.status, 1);
  EXPECT_EQ(t.iterations, 7);
  EXPECT_EQ(t.max_slack, 0.25);
  EXPECT_EQ(t.x, s.x);
  EXPECT_EQ(t.duals.z_l, s.duals.z_l);
  EXPECT_TRUE(t.duals.z_u.empty());
  EXPECT_EQ(t.duals.lambda, s.duals.lambda);
  EXPECT_FALSE(deserialize(buf.data(), buf.size() - 1, t));  // truncated
}

}  // namespace
}  // namespace swarmsim::expert
