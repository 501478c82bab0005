// The worker pool returns exactly what an in-process solver returns, whatever the number of
// workers, and survives a worker that dies.
#include "expert/solver_pool.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace swarmsim::expert {
namespace {

// A batch of varied problems: different neighbours, obstacles and warm starts.
std::vector<Problem> batch(const ExpertConfig& cfg, int count) {
  std::vector<Problem> out;
  for (int k = 0; k < count; ++k) {
    Problem p;
    p.p0 = {0.3 * k, -0.2 * k, 3.0};
    p.v0 = {1.5, 0.1 * (k % 3), 0.0};
    p.goal = {30.0, 4.0 * (k % 2), 3.0};
    for (int j = 0; j < k % 4; ++j)
      p.neighbours.push_back({{p.p0.x() + 1.5 + j, p.p0.y() + (j % 2 ? 1.8 : -1.8), 3.0},
                              {1.4, 0.0, 0.0}});
    ObstacleShape tree;
    tree.kind = ObstacleShape::kCylinder;
    tree.a = {p.p0.x() + 4.0, p.p0.y() + 0.4 * (k % 3) - 0.4, 1.0};
    tree.b = {0, 0, 0};
    p.obstacles.push_back(tree);
    if (k % 2) {
      p.warm_u.resize(3 * cfg.horizon);
      for (std::size_t i = 0; i < p.warm_u.size(); ++i) p.warm_u[i] = 0.3 * std::cos(0.5 * i + k);
    }
    out.push_back(p);
  }
  return out;
}

void expect_same(const std::vector<Solution>& a, const std::vector<Solution>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].status, b[k].status) << "problem " << k;
    EXPECT_EQ(a[k].iterations, b[k].iterations) << "problem " << k;
    EXPECT_EQ(a[k].x, b[k].x) << "problem " << k;  // bit-identical
  }
}

std::vector<Solution> run(SolverPool& pool, const std::vector<Problem>& problems) {
  std::vector<Solution> out(problems.size());
  pool.solve(problems, out);
  return out;
}

TEST(SolverPool, WorkersMatchInProcessBitForBit) {
  ExpertConfig cfg;
  const std::vector<Problem> problems = batch(cfg, 9);
  cfg.workers = 0;
  SolverPool local(cfg);
  cfg.workers = 1;
  SolverPool one(cfg);
  cfg.workers = 2;
  SolverPool two(cfg);
  EXPECT_EQ(local.workers(), 0);
  EXPECT_EQ(two.workers(), 2);
  const std::vector<Solution> ref = run(local, problems);
  for (const Solution& s : ref) EXPECT_TRUE(s.ok()) << s.status;
  expect_same(run(one, problems), ref);
  expect_same(run(two, problems), ref);
  // Again, now that every worker has a different history.
  std::vector<Problem> reversed(problems.rbegin(), problems.rend());
  run(two, reversed);
  expect_same(run(two, problems), ref);
}

TEST(SolverPool, SurvivesAWorkerCrash) {
  ExpertConfig cfg;
  cfg.workers = 2;
  const std::vector<Problem> problems = batch(cfg, 5);
  SolverPool pool(cfg);
  const std::vector<Solution> ref = run(pool, problems);
  pool.kill_worker(0);
  const std::vector<Solution> after = run(pool, problems);
  int crashed = 0;
  for (std::size_t k = 0; k < after.size(); ++k) {
    if (after[k].status == Solution::kCrashed) {
      ++crashed;
      EXPECT_FALSE(after[k].ok());
    } else {
      EXPECT_EQ(after[k].x, ref[k].x);
    }
  }
  EXPECT_EQ(crashed, 1);
  EXPECT_EQ(pool.respawns(), 1);
  expect_same(run(pool, problems), ref);  // the respawned worker solves normally
}

}  // namespace
}  // namespace swarmsim::expert
