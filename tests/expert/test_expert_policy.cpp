// The expert as a policy in the forest: actions, plans, fallbacks and failure counts.
#include "expert/expert_policy.hpp"

#include <gtest/gtest.h>

#include "engine/perception.hpp"
#include "engine/step.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::expert {
namespace {

engine::Model forest() {
  const engine::Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
  return engine::compile(engine::EngineConfig{}, scene, false);
}

// Runs `ticks` control ticks of one episode under `policy`, returning every action taken.
std::vector<Vec3> fly(const engine::Model& m, ExpertPolicy& policy, int ticks, engine::Data& d) {
  engine::Data* live[] = {&d};
  policy.begin(m, live);
  std::vector<Vec3> actions;
  for (int t = 0; t < ticks; ++t) {
    engine::observe(m, d);
    policy.act(m, live);
    actions.insert(actions.end(), d.action.begin(), d.action.end());
    engine::advance(m, d);
  }
  return actions;
}

TEST(ExpertPolicy, HeadsForTheFirstMigrationPoint) {
  const engine::Model m = forest();
  ExpertConfig cfg;
  cfg.workers = 0;
  ExpertPolicy policy(cfg);
  engine::Data d = engine::make_data(m, 1);
  fly(m, policy, 15, d);
  engine::observe(m, d);
  engine::Data* live[] = {&d};
  const std::vector<std::vector<Plan>> plans = policy.plan(m, live);
  EXPECT_EQ(d.policy_failures, 0);
  for (int i = 0; i < d.n; ++i) {
    const Plan& p = plans[0][i];
    EXPECT_TRUE(p.solved);
    ASSERT_EQ(static_cast<int>(p.positions.size()), cfg.horizon);
    const Vec3 to_goal = (engine::to_vec(engine::current_waypoint(m, d, i)) - d.pos[i]).normalized();
    EXPECT_GT(p.command.normalized().dot(to_goal), 0.7) << "agent " << i;
    EXPECT_GT(p.command.norm(), 0.5 * cfg.v_ref) << "agent " << i;
    EXPECT_LT(p.command.norm(), cfg.v_max * std::sqrt(3.0));
  }
}

// "range": every flying drone within R enters the problem, nearest first, flagged whether it
// is in N_i(t); "fov": N_i(t) alone.
TEST(ExpertPolicy, SafetyNeighboursAreTheDronesInRangeOrInTheSector) {
  const engine::Model m = forest();  // the engine's default 120 deg sector
  engine::Data d = engine::make_data(m, 3);
  engine::observe(m, d);
  ExpertConfig range, fov;
  fov.safety_neighbours = NeighbourSet::kFov;
  range.separation_neighbours = fov.separation_neighbours = NeighbourSet::kFov;  // `seen` marks N_i(t)
  int unseen = 0;
  for (int i = 0; i < d.n; ++i) {
    const int in_sector = d.nb_offset[i + 1] - d.nb_offset[i];
    const Problem a = make_problem(range, m, d, i, WarmStart{});
    const Problem b = make_problem(fov, m, d, i, WarmStart{});
    int in_range = 0, seen = 0;
    for (int j = 0; j < d.n; ++j) in_range += j != i && (d.pos[j] - d.pos[i]).norm() <= m.cfg.fov.range;
    for (std::size_t k = 0; k < a.neighbours.size(); ++k) {
      seen += a.neighbours[k].seen;
      if (k > 0) {
        EXPECT_LE((a.neighbours[k - 1].p - d.pos[i]).norm(), (a.neighbours[k].p - d.pos[i]).norm());
      }
    }
    EXPECT_EQ(static_cast<int>(a.neighbours.size()), in_range) << "agent " << i;
    EXPECT_EQ(seen, in_sector) << "agent " << i;
    EXPECT_EQ(static_cast<int>(b.neighbours.size()), in_sector) << "agent " << i;
    for (const NeighbourState& s : b.neighbours) EXPECT_TRUE(s.seen);
    unseen += in_range - in_sector;
  }
  EXPECT_GT(unseen, 0);  // the start formation has drones beside and behind each other
}

// separation_neighbours "range" puts every drone of the safety set into eq. (4), beside and
// behind too; the set itself and its order stay those of safety_neighbours.
TEST(ExpertPolicy, SeparationOverRangeSeparatesFromEverySafetyNeighbour) {
  const engine::Model m = forest();
  engine::Data d = engine::make_data(m, 3);
  engine::observe(m, d);
  ExpertConfig sector, all;
  sector.separation_neighbours = NeighbourSet::kFov;
  int unseen = 0;
  for (int i = 0; i < d.n; ++i) {
    const Problem a = make_problem(sector, m, d, i, WarmStart{});
    const Problem b = make_problem(all, m, d, i, WarmStart{});
    ASSERT_EQ(a.neighbours.size(), b.neighbours.size());
    for (std::size_t k = 0; k < a.neighbours.size(); ++k) {
      EXPECT_EQ(a.neighbours[k].p, b.neighbours[k].p);
      EXPECT_TRUE(b.neighbours[k].seen);
      unseen += !a.neighbours[k].seen;
    }
  }
  EXPECT_GT(unseen, 0);
}

// separation_same_way: a drone flying away from i's migration point leaves eq. (4) but keeps
// its safety rows; one flying towards it stays.
TEST(ExpertPolicy, SeparationSameWayDropsDronesFlyingTheOtherWay) {
  const engine::Model m = forest();
  engine::Data d = engine::make_data(m, 3);
  const engine::Vec3 to_goal = engine::to_vec(engine::current_waypoint(m, d, 0)) - d.pos[0];
  for (int j = 0; j < d.n; ++j) d.vel[j] = (j % 2 ? -0.5 : 0.5) * to_goal.normalized();
  engine::observe(m, d);
  ExpertConfig all, same_way;
  same_way.separation_same_way = true;
  const Problem a = make_problem(all, m, d, 0, WarmStart{});
  const Problem b = make_problem(same_way, m, d, 0, WarmStart{});
  ASSERT_EQ(a.neighbours.size(), b.neighbours.size());
  int dropped = 0;
  for (std::size_t k = 0; k < b.neighbours.size(); ++k) {
    const bool away = b.neighbours[k].v.dot(to_goal) < 0;
    EXPECT_TRUE(a.neighbours[k].seen);
    EXPECT_EQ(b.neighbours[k].seen, !away) << "neighbour " << k;
    dropped += away;
  }
  EXPECT_GT(dropped, 0);
}

// separation_away_speed: only a drone whose velocity along i's way is below -speed flies "the
// other way"; a hovering one stays in eq. (4) then (at 0 it left it, which is still the default).
TEST(ExpertPolicy, SeparationAwaySpeedKeepsHoveringAndSlowDrones) {
  const engine::Model m = forest();
  engine::Data d = engine::make_data(m, 3);
  const engine::Vec3 way = (engine::to_vec(engine::current_waypoint(m, d, 0)) - d.pos[0]).normalized();
  const double along[] = {-2.0, -0.3, 0.0, 0.5};  // m/s, drones 1..4
  ASSERT_EQ(d.n, 5);
  for (int j = 1; j < d.n; ++j) d.vel[j] = along[j - 1] * way;
  engine::observe(m, d);
  ExpertConfig strict, lenient;
  strict.separation_same_way = lenient.separation_same_way = true;
  lenient.separation_away_speed = 0.5;
  const Problem a = make_problem(strict, m, d, 0, WarmStart{});
  const Problem b = make_problem(lenient, m, d, 0, WarmStart{});
  ASSERT_EQ(a.neighbours.size(), b.neighbours.size());
  int kept_only_by_lenient = 0;
  for (std::size_t k = 0; k < b.neighbours.size(); ++k) {
    const double v = b.neighbours[k].v.dot(way);
    EXPECT_EQ(a.neighbours[k].seen, v > 0) << "neighbour " << k;
    EXPECT_EQ(b.neighbours[k].seen, v > -0.5) << "neighbour " << k;
    kept_only_by_lenient += b.neighbours[k].seen && !a.neighbours[k].seen;
  }
  EXPECT_GT(kept_only_by_lenient, 0);
}

TEST(ExpertPolicy, WorkerPoolActsExactlyLikeInProcess) {
  const engine::Model m = forest();
  ExpertConfig cfg;
  cfg.workers = 0;
  ExpertPolicy local(cfg);
  cfg.workers = 2;
  ExpertPolicy pooled(cfg);
  engine::Data a = engine::make_data(m, 7), b = engine::make_data(m, 7);
  EXPECT_EQ(fly(m, local, 12, a), fly(m, pooled, 12, b));
  EXPECT_EQ(a.policy_failures, b.policy_failures);
}

// Along one forest flight (flown on the primal-only expert's commands), the expert that also
// starts from the previous plan's multipliers needs fewer iterations for the same commands. The
// problem is not convex: while the start formation spreads out, one drone's two solves fall into
// different local optima for a few ticks (ticks 4-8 of agent 2 here, up to 0.99 m/s apart).
TEST(ExpertPolicy, MultiplierWarmStartSavesIterationsNotAccuracy) {
  const engine::Model m = forest();
  ExpertConfig dual, primal;
  primal.ipopt.warm_start_duals = false;
  NmpcSolver sd(dual), sp(primal);
  engine::Data d = engine::make_data(m, 1);
  std::vector<WarmStart> wd(d.n), wp(d.n);
  int iter_dual = 0, iter_primal = 0, solves = 0, apart = 0;
  for (int t = 0; t < 40; ++t) {
    engine::observe(m, d);
    for (int i = 0; i < d.n; ++i) {
      const Problem pp = make_problem(primal, m, d, i, wp[i]), pd = make_problem(dual, m, d, i, wd[i]);
      EXPECT_TRUE(pp.warm_duals.lambda.empty());
      EXPECT_EQ(pd.warm_duals.lambda.empty(), t == 0);
      const Solution a = sp.solve(pp), b = sd.solve(pd);
      if (t > 0) iter_primal += a.iterations, iter_dual += b.iterations;  // tick 0: both cold
      d.action[i] = make_plan(primal, pp, a, wp[i]).command;
      apart += (make_plan(dual, pd, b, wd[i]).command - d.action[i]).norm() > 0.01;  // m/s
      ++solves;
    }
    engine::advance(m, d);
  }
  EXPECT_LT(iter_dual, 0.95 * iter_primal);
  EXPECT_LE(apart, solves / 20);
}

TEST(ExpertPolicy, FailedSolvesBrakeAndAreCounted) {
  const engine::Model m = forest();
  ExpertConfig cfg;
  cfg.workers = 0;
  cfg.ipopt.max_iter = 1;  // no solve converges
  ExpertPolicy policy(cfg);
  engine::Data d = engine::make_data(m, 1);
  const std::vector<Vec3> actions = fly(m, policy, 2, d);
  for (const Vec3& a : actions) EXPECT_EQ(a, Vec3::Zero());  // no plan to shift: brake
  EXPECT_EQ(d.policy_failures, 2 * d.n);
}

TEST(ExpertPolicy, FallbackShiftsThePreviousPlanThenBrakes) {
  ExpertConfig cfg;
  Problem pr;
  pr.p0 = {0, 0, 3};
  pr.v0 = {1, 0, 0};
  pr.goal = {20, 0, 3};
  WarmStart warm;
  Solution good;
  good.status = 0;
  std::vector<double> u(3 * cfg.horizon, 0.0);
  for (int l = 0; l < cfg.horizon; ++l) u[3 * l] = 0.5;  // accelerate along x
  good.x = rollout(cfg, pr.p0, pr.v0, u);
  const Plan solved = make_plan(cfg, pr, good, warm);
  EXPECT_TRUE(solved.solved);
  EXPECT_NEAR(solved.command.x(), 1.0 + cfg.command_step * cfg.dt * 0.5, 1e-12);
  EXPECT_EQ(warm.u, u);

  Solution bad;  // e.g. Maximum_Iterations_Exceeded
  bad.status = -1;
  pr.warm_u = std::vector<double>(u.begin() + 3, u.end());
  pr.warm_u.insert(pr.warm_u.end(), {0.0, 0.0, 0.0});
  const Plan shifted = make_plan(cfg, pr, bad, warm);
  EXPECT_FALSE(shifted.solved);
  EXPECT_EQ(warm.age, 1);
  EXPECT_NEAR(shifted.command.x(), 1.0 + cfg.command_step * cfg.dt * 0.5, 1e-12);
  EXPECT_EQ(shifted.positions.size(), static_cast<std::size_t>(cfg.horizon));

  // Once the shifted plan no longer reaches past the executed step: brake.
  warm.age = cfg.horizon;
  const Plan brake = make_plan(cfg, pr, bad, warm);
  EXPECT_FALSE(brake.solved);
  EXPECT_EQ(brake.command, Vec3::Zero());
  EXPECT_TRUE(warm.u.empty());
  EXPECT_LT(brake.positions.back().x() - pr.p0.x(), pr.v0.x() * cfg.horizon * cfg.dt);
}

}  // namespace
}  // namespace swarmsim::expert
