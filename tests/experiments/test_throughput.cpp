// StepBench's timed ticks must be engine::tick() untimed: same states, same frames.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <string>

#include "engine/rollout.hpp"
#include "experiments/throughput.hpp"

namespace {

using namespace swarmsim;

experiments::Experiment small_forest() {
  return experiments::load_experiment(
      std::string(SWARMSIM_SOURCE_DIR) + "/experiments/forest.yaml",
      {"sensors.render=always", "sensors.gray.width=48", "sensors.gray.height=24", "sensors.depth.width=32",
       "sensors.depth.height=32"});
}

TEST(Throughput, TimedTickMatchesEngineTick) {
  omp_set_num_threads(1);  // the process's CPU is then the one thread's the stages book
  experiments::Workload w;
  w.policy = "flocking";
  w.episodes = 2;
  w.steps = 4;
  experiments::StepBench timed(small_forest(), w), plain(small_forest(), w);
  const experiments::Figures f = timed.run();
  plain.reset();
  const auto act = [&](std::span<engine::Data* const> l) { plain.policy().act(plain.model(), l); };
  for (int k = 0; k < w.steps; ++k) engine::tick(plain.model(), plain.batch(), act);
  for (int e = 0; e < w.episodes; ++e) {
    EXPECT_EQ(timed.episodes()[e].digest.hex(), plain.episodes()[e].digest.hex()) << "episode " << e;
    EXPECT_TRUE(std::ranges::equal(timed.episodes()[e].gray, plain.episodes()[e].gray));
    EXPECT_TRUE(std::ranges::equal(timed.episodes()[e].depth, plain.episodes()[e].depth));
  }
  EXPECT_EQ(f.agent_steps, 2L * 5 * 4);
  EXPECT_NEAR(f.sim_s, 2 * 4 * 0.1, 1e-9);
  EXPECT_GT(f.times.seconds[engine::kRender], 0);
  EXPECT_GT(f.times.seconds[engine::kDynamics], 0);
  // The stages lie inside the tick and cover most of it. Coverage is checked on CPU time, which
  // preemption by a shared machine's neighbours does not move (a wall-clock check failed in CI);
  // the thread-CPU clock reads are system calls and cost 5-10 % themselves, outside the stages.
  EXPECT_LE(f.times.total(), f.wall_s * (1 + 1e-12));
  EXPECT_LE(f.times.cpu_total(), f.cpu_s);
  EXPECT_GT(f.times.cpu_total(), 0.8 * f.cpu_s);
}

TEST(Throughput, RunsRestartFromTheSameState) {
  experiments::Workload w;
  w.policy = "goal";
  w.steps = 3;
  experiments::StepBench b(small_forest(), w);
  b.run();
  const std::string first = b.episodes()[0].digest.hex();
  b.run();
  EXPECT_EQ(b.episodes()[0].digest.hex(), first);
}

TEST(Throughput, GridStartsAreSeparatedAndBehindTheSceneStarts) {
  const experiments::Experiment e = small_forest();
  const auto starts = experiments::grid_starts(e.scene, 100);
  ASSERT_EQ(starts.size(), 100u);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    EXPECT_LT(starts[i][1], 0.0) << "start " << i << " inside the forest (y >= 0)";
    for (std::size_t j = i + 1; j < starts.size(); ++j)
      EXPECT_GE(std::hypot(starts[i][0] - starts[j][0], starts[i][1] - starts[j][1]), 2.5 - 1e-9);
  }
  experiments::Workload w;
  w.agents = 20;
  w.steps = 1;
  experiments::StepBench b(e, w);
  EXPECT_EQ(b.model().n_agents, 20);
  EXPECT_EQ(b.report(b.run()).at("agents"), 20);
}

}  // namespace
