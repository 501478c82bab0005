// The batch and the tick loop: slots, live episodes, and a timer that only watches.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "engine/batch.hpp"
#include "engine/perception.hpp"
#include "engine/rollout.hpp"
#include "engine/timers.hpp"

namespace swarmsim::engine {
namespace {

// Two drones 3 m apart; the waypoint `distance` m ahead.
Model two_drones(double distance, bool frames) {
  EngineConfig cfg;
  cfg.sim.t_max = 20;
  cfg.sensors.gray = {.width = 32, .height = 24, .hfov_deg = 90.0};
  cfg.sensors.depth = {.width = 16, .height = 16, .hfov_deg = 90.0};
  Scene s;
  s.name = "open";
  s.starts = {{0.0, 0.0, 3.0}, {0.0, 3.0, 3.0}};
  s.waypoints.push_back({distance, 1.5, 3.0});
  return compile(cfg, s, frames);
}

ActFn go_to_goal(const Model& m, double speed) {
  return [&m, speed](std::span<Data* const> live) {
    for (Data* d : live)
      for (int i = 0; i < d->n; ++i) d->action[i] = speed * reference_direction(m, *d, i);
  };
}

TEST(Batch, NumbersSlotsAndSeedsInOrder) {
  const Model m = two_drones(10, false);
  const std::vector<std::uint64_t> seeds = {7, 3, 9};
  Batch b(m, seeds);
  ASSERT_EQ(b.size(), 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(b[k].slot, k);
    EXPECT_EQ(b[k].seed, seeds[k]);
    EXPECT_EQ(b.all()[k], &b[k]);
  }
  Batch c(m, 5, 2);
  EXPECT_EQ(c[1].seed, 6u);
  c.reset(m, 40);
  EXPECT_EQ(c[0].seed, 40u);
  EXPECT_EQ(c[1].seed, 41u);
}

TEST(Batch, LiveSkipsFinishedEpisodesAndTickStopsAtTheEnd) {
  const Model m = two_drones(10, false);
  Batch b(m, 1, 3);
  b[1].done = true;
  const auto live = b.live();
  ASSERT_EQ(live.size(), 2u);
  EXPECT_EQ(live[0], &b[0]);
  EXPECT_EQ(live[1], &b[2]);
  int ticks = 0;
  while (!tick(m, b, go_to_goal(m, 3.0)).empty()) ++ticks;
  EXPECT_GT(ticks, 10);
  EXPECT_EQ(b[1].step, 0);  // never ticked
  EXPECT_TRUE(b[0].success && b[2].success);
  EXPECT_EQ(std::max(b[0].step, b[2].step), ticks);  // the last one to arrive ends the loop
}

TEST(TickTimer, TimedTicksGiveTheSameEpisodesAndCoverEveryStage) {
  const Model m = two_drones(30, true);
  Batch timed(m, 4, 2), plain(m, 4, 2);
  TickTimer timer;
  for (int k = 0; k < 5; ++k) {
    tick(m, timed, go_to_goal(m, 2.0), &timer);
    tick(m, plain, go_to_goal(m, 2.0));
  }
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(timed[e].digest.hex(), plain[e].digest.hex());
    EXPECT_TRUE(std::ranges::equal(timed[e].gray, plain[e].gray));
  }
  for (int s = 0; s < kStageCount; ++s) EXPECT_GT(timer.times.seconds[s], 0) << kStageNames[s];
  EXPECT_GT(timer.times.idle_estimate, 0);
}

TEST(Timers, MakespanReplaysDynamicScheduleInOrder) {
  const std::vector<double> five{1, 1, 1, 1, 1};
  EXPECT_DOUBLE_EQ(makespan(five, 1), 5);
  EXPECT_DOUBLE_EQ(makespan(five, 2), 3);  // 5 agents on 2 threads: 3 + 2
  EXPECT_DOUBLE_EQ(makespan(std::vector<double>{3, 1, 1, 1}, 2), 3);
  EXPECT_DOUBLE_EQ(makespan(std::vector<double>{1, 1, 3}, 2), 4);  // the last big item lands late
  EXPECT_DOUBLE_EQ(makespan(std::vector<double>{}, 2), 0);
}

}  // namespace
}  // namespace swarmsim::engine
