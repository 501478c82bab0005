#include <gtest/gtest.h>

#include <cmath>

#include "engine/metrics.hpp"
#include "engine/perception.hpp"

namespace swarmsim::engine {
namespace {

TEST(Metrics, OneTickMatchesEquationsTwelveToEighteen) {
  Scene s;
  s.starts = {{0, 0, 3}, {2, 0, 3}, {0, 3, 3}};
  s.waypoints = {{0, 100, 3}};
  s.cylinders.push_back({10.0, 0.0, 1.0, 10.0, 1});
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  const Model m = compile(cfg, s, false);
  Data d = make_data(m, 0);
  d.vel = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  // N_0 = {1, 2}, N_1 = {2}, N_2 = {} (hand-made, not from eq. 1).
  d.nb_offset = {0, 2, 3, 3};
  d.nb_index = {1, 2, 2};
  accumulate_metrics(m, d);
  const auto e = episode_metrics(m, d);
  ASSERT_TRUE(e.d_min_obs.has_value());
  EXPECT_DOUBLE_EQ(*e.d_min_obs, 7.0);   // agent 1 to the trunk surface
  EXPECT_DOUBLE_EQ(e.d_min_uav, 2.0);
  const double d12 = std::hypot(2.0, 3.0);
  EXPECT_DOUBLE_EQ(e.d_g, ((2.0 + 3.0) / 2 + d12) / 2);  // agents without neighbours skipped
  const double c = 1 / std::sqrt(2.0);
  EXPECT_DOUBLE_EQ(e.phi_order, ((0.0 + c) / 2 + c) / 2);
  EXPECT_DOUBLE_EQ(e.speed, (1 + 1 + std::sqrt(2.0)) / 3);
}

TEST(Metrics, ObstacleMetricIsNullWhereTheSceneSaysSo) {
  Scene s;
  s.starts = {{0, 0, 3}};
  s.waypoints = {{0, 10, 3}};
  s.boxes.push_back({{5, -1, 0}, {6, 1, 5}, 2});
  s.obstacle_metric = false;
  const Model m = compile(EngineConfig{}, s, false);
  Data d = make_data(m, 0);
  accumulate_metrics(m, d);
  EXPECT_FALSE(episode_metrics(m, d).d_min_obs.has_value());
}

TEST(Metrics, MeanStdIsThePopulationStatistic) {
  const auto r = mean_std({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(r.mean, 2.5);
  EXPECT_DOUBLE_EQ(r.std, std::sqrt(1.25));
  EXPECT_EQ(r.count, 4);
}

}  // namespace
}  // namespace swarmsim::engine
