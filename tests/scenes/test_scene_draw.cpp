#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/config_io.hpp"
#include "scenes/random_forest.hpp"
#include "scenes/scene_draw.hpp"
#include "scenes/scene_loader.hpp"
#include "scene_text.hpp"

namespace swarmsim::scenes {
namespace {

const std::string kStarts = "starts: [[20, -5, 3], [22, -5, 3]]\nwaypoints: [[20, 70, 3]]\n";
const std::string kForest =
    kStarts + "per_episode: true\n"
              "random_forest: {enabled: true, density: [0.008, 0.02], min_gap: [2, 4], seed: 5,\n"
              "                keep_clear: [[21, -5, 4], [20, 70, 4]]}\n";

// Ranges written in the scene and the seed of every tree: what a draw must reproduce.
std::string text_of(const engine::Scene& s) { return engine::write_config(s); }

// A fixed random forest is the one drawn before ranges existed (pinned from commit d657681).
TEST(SceneDraw, FixedForestIsUnchanged) {
  const auto s = from_text("starts: [[20, -5, 3]]\nwaypoints: [[20, 70, 3]]\n"
                           "random_forest: {enabled: true, seed: 9, density: 0.013, keep_clear: [[20.0, 0.0, 6.0]]}\n");
  ASSERT_EQ(s.cylinders.size(), 48u);
  EXPECT_EQ(s.cylinders.front().x, 17.020089786270066);
  EXPECT_EQ(s.cylinders.front().y, 29.5619990998712);
  EXPECT_EQ(s.cylinders.back().radius, 0.560176514073652);
  EXPECT_FALSE(s.per_episode);
}

TEST(SceneDraw, PerEpisodeSceneStaysADistribution) {
  const auto s = from_text(kForest);
  EXPECT_TRUE(s.per_episode);
  EXPECT_TRUE(s.random_forest.enabled);
  EXPECT_TRUE(s.cylinders.empty());
  EXPECT_EQ(s.random_forest.density.lo, 0.008);
  EXPECT_EQ(s.random_forest.density.hi, 0.02);
}

TEST(SceneDraw, EachEpisodeSeedDrawsItsOwnForestReproducibly) {
  const auto dist = from_text(kForest);
  const auto a = draw_scene(dist, 3), again = draw_scene(dist, 3), b = draw_scene(dist, 4);
  EXPECT_EQ(text_of(a), text_of(again));
  EXPECT_NE(text_of(a), text_of(b));
  EXPECT_FALSE(a.per_episode);
  EXPECT_FALSE(a.random_forest.enabled);
  EXPECT_EQ(a.starts, dist.starts);
  // Another family (random_forest.seed) draws other forests for the same episode seeds.
  auto other = dist;
  other.random_forest.seed = 6;
  EXPECT_NE(text_of(draw_scene(other, 3)), text_of(a));
}

TEST(SceneDraw, DrawnDensitiesAndGapsSpanTheirRanges) {
  const auto dist = from_text(kForest);
  const double area = 49.0 * 75.0;
  double lo = 1, hi = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const auto s = draw_scene(dist, seed);
    const double density = static_cast<double>(s.cylinders.size()) / area;
    lo = std::min(lo, density), hi = std::max(hi, density);
    EXPECT_LE(density, 0.02 + 1.0 / area) << "seed " << seed;
    for (std::size_t i = 0; i < s.cylinders.size(); ++i)
      for (std::size_t j = i + 1; j < s.cylinders.size(); ++j) {
        const auto &p = s.cylinders[i], &q = s.cylinders[j];
        EXPECT_GE(std::hypot(p.x - q.x, p.y - q.y), p.radius + q.radius + 2.0) << "seed " << seed;
      }
  }
  EXPECT_LT(lo, 0.011);  // the low end of the range is drawn...
  EXPECT_GT(hi, 0.016);  // ...and the high end
}

TEST(SceneDraw, StreetLayoutsAreDrawnPerEpisode) {
  const auto dist = from_text(
      "starts: [[-2.5, 0, 5], [2.5, 0, 5]]\nper_episode: true\n"
      "random_street: {enabled: true, turn: either, width: [12, 20], cross_at: [36, 52]}\n");
  EXPECT_TRUE(dist.boxes.empty());
  int lefts = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto s = draw_scene(dist, seed);
    ASSERT_EQ(s.boxes.size(), 6u);
    ASSERT_EQ(s.waypoints.size(), 3u);
    lefts += s.waypoints.back()[0] < 0;
  }
  EXPECT_GT(lefts, 2);
  EXPECT_LT(lefts, 18);
}

// The resolved config (write_config) reads back as the same distribution.
TEST(SceneDraw, DistributionRoundTrips) {
  const auto dist = from_text(kForest);
  const auto back = from_text(text_of(dist));
  EXPECT_EQ(text_of(back), text_of(dist));
  EXPECT_EQ(text_of(draw_scene(back, 11)), text_of(draw_scene(dist, 11)));
  EXPECT_NE(text_of(dist).find("density: [0.0080000000000000002, 0.02]"), std::string::npos) << text_of(dist);
}

TEST(SceneDraw, BadRangesNameFileAndKey) {
  const std::string e1 = error_of(kStarts + "random_forest: {enabled: true, density: [0.02, 0.01]}\n");
  EXPECT_NE(e1.find("bad.yaml:3"), std::string::npos) << e1;
  EXPECT_NE(e1.find("key 'random_forest.density': min 0.02 exceeds max 0.01"), std::string::npos) << e1;
  const std::string e2 = error_of(kStarts + "random_forest: {enabled: true, density: -0.1}\n");
  EXPECT_NE(e2.find("key 'random_forest.density': value -0.1 is out of range"), std::string::npos) << e2;
  const std::string e3 = error_of(kStarts + "random_forest: {enabled: true, min_gap: [1, -2]}\n");
  EXPECT_NE(e3.find("random_forest.min_gap[1]"), std::string::npos) << e3;
  const std::string e4 = error_of(kStarts + "random_forest: {enabled: true, density: [0.01, 0.02, 0.03]}\n");
  EXPECT_NE(e4.find("expected a number or a range [min, max]"), std::string::npos) << e4;
  const std::string e5 = error_of(kStarts + "random_street: {enabled: true, widht: 12}\n");
  EXPECT_NE(e5.find("unknown key 'random_street.widht'"), std::string::npos) << e5;
  const std::string e6 = error_of(kStarts + "random_street: {enabled: true, turn: north}\n");
  EXPECT_NE(e6.find("'north' is not one of: right, left, either"), std::string::npos) << e6;
  const std::string e7 = error_of(kStarts + "random_street: {enabled: true, cross_at: [60, 40]}\n");
  EXPECT_NE(e7.find("key 'random_street.cross_at': min 60 exceeds max 40"), std::string::npos) << e7;
  const std::string e8 = error_of("starts: [[-2.5, 0, 5], [2.5, 0, 5]]\nrandom_street: {enabled: true, width: [6, 20]}\n");
  EXPECT_NE(e8.find("bad.yaml: key 'random_street.width': the narrowest street (6 m)"), std::string::npos) << e8;
  const std::string e9 = error_of(kStarts + "per_episode: true\n");
  EXPECT_NE(e9.find("key 'per_episode': nothing to draw"), std::string::npos) << e9;
}

TEST(SceneDraw, StartsAndWaypointsAreDrawnWithinBounds) {
  const auto dist = from_text(
      "per_episode: true\nwaypoints: [[20, 30, 3], [35, 52, 3]]\n"
      "random_starts: {enabled: true, count: 8, region_min: [15, -8, 2], region_max: [27, -1, 4], min_separation: 2}\n"
      "waypoint_jitter: {enabled: true, offset: [3, 2, 0]}\n");
  ASSERT_EQ(dist.starts.size(), 8u);  // the template's: the swarm size every draw keeps
  std::set<std::string> formations;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto s = draw_scene(dist, seed);
    ASSERT_EQ(s.starts.size(), 8u);
    for (std::size_t i = 0; i < s.starts.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(s.starts[i][k], dist.random_starts.region_min[k]);
        EXPECT_LE(s.starts[i][k], dist.random_starts.region_max[k]);
      }
      for (std::size_t j = i + 1; j < s.starts.size(); ++j)
        EXPECT_GE(std::hypot(s.starts[i][0] - s.starts[j][0], s.starts[i][1] - s.starts[j][1], s.starts[i][2] - s.starts[j][2]), 2.0);
    }
    ASSERT_EQ(s.waypoints.size(), 2u);
    EXPECT_LE(std::abs(s.waypoints[1][0] - 35), 3.0);
    EXPECT_LE(std::abs(s.waypoints[1][1] - 52), 2.0);
    EXPECT_EQ(s.waypoints[1][2], 3.0);
    EXPECT_NE(s.waypoints[0][0], 20.0);
    formations.insert(text_of(s));
  }
  EXPECT_EQ(formations.size(), 10u);
  const std::string crowded = error_of(
      "waypoints: [[0, 9, 1]]\nrandom_starts: {enabled: true, count: 20, region_min: [0, 0, 1], region_max: [4, 4, 1]}\n");
  EXPECT_NE(crowded.find("key 'random_starts.count': 20 drones do not fit in the region 2 m apart"), std::string::npos) << crowded;
}

TEST(SceneDraw, ASwarmSizeRangeDrawsTheSizePerEpisodeAndEachSizeIsItsOwnDistribution) {
  const auto dist = from_text(
      "per_episode: true\nwaypoints: [[20, 30, 3]]\n"
      "random_starts: {enabled: true, count: [3, 8], region_min: [-8, -8, 2], region_max: [8, 0, 2]}\n"
      "random_forest: {enabled: true, density: [0.005, 0.01], keep_clear: [[0, -4, 10]]}\n");
  ASSERT_TRUE(draws_swarm_size(dist));
  std::set<int> sizes;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const int n = drawn_swarm_size(dist, seed);
    const auto s = draw_scene(dist, seed);
    ASSERT_EQ(static_cast<int>(s.starts.size()), n) << seed;
    sizes.insert(n);
    // The Model of size n draws the very episode the full distribution draws for this seed.
    EXPECT_EQ(text_of(draw_scene(with_swarm_size(dist, n), seed)), text_of(s)) << seed;
  }
  EXPECT_EQ(*sizes.begin(), 3);
  EXPECT_EQ(*sizes.rbegin(), 8);
  EXPECT_EQ(sizes.size(), 6u);
  const auto five = with_swarm_size(dist, 5);
  EXPECT_FALSE(draws_swarm_size(five));
  EXPECT_EQ(five.starts.size(), 5u);
  // A fixed count draws no size, and a range is checked at its largest swarm.
  EXPECT_FALSE(draws_swarm_size(from_text("per_episode: true\nwaypoints: [[0, 9, 1]]\n"
                                          "random_starts: {enabled: true, count: 4}\n")));
  const std::string crowded = error_of(
      "waypoints: [[0, 9, 1]]\nrandom_starts: {enabled: true, count: [2, 20], region_min: [0, 0, 1], region_max: [4, 4, 1]}\n");
  EXPECT_NE(crowded.find("key 'random_starts.count': 20 drones do not fit"), std::string::npos) << crowded;
}

}  // namespace
}  // namespace swarmsim::scenes
