#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scenes/random_street.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::scenes {
namespace {

const std::string kScenes = std::string(SWARMSIM_SOURCE_DIR) + "/scenes/";

engine::Scene street_of(const engine::RandomStreet& p) {
  engine::Scene s = load_scene(kScenes + "street.yaml");
  s.boxes.clear();
  add_street(p, s);
  return s;
}

// The default layout is the paper's street: same block footprints, same migration points.
TEST(RandomStreet, DefaultLayoutIsThePapersStreet) {
  const engine::Scene paper = load_scene(kScenes + "street.yaml");
  engine::RandomStreet p;
  p.enabled = true;
  const engine::Scene s = street_of(p);
  ASSERT_EQ(s.boxes.size(), paper.boxes.size());
  auto footprint = [](const engine::Box& b) { return std::array{b.min[0], b.min[1], b.max[0], b.max[1]}; };
  std::vector<std::array<double, 4>> a, b;
  for (std::size_t k = 0; k < s.boxes.size(); ++k) a.push_back(footprint(s.boxes[k])), b.push_back(footprint(paper.boxes[k]));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_EQ(s.waypoints, paper.waypoints);
  EXPECT_EQ(s.starts, paper.starts);
  for (const auto& box : s.boxes) {
    EXPECT_GE(box.max[2], p.height.lo);
    EXPECT_LE(box.max[2], p.height.hi);
  }
}

TEST(RandomStreet, LeftTurnIsTheMirrorImage) {
  engine::RandomStreet p;
  p.enabled = true;
  const engine::Scene right = street_of(p);
  p.turn = engine::Turn::kLeft;
  const engine::Scene left = street_of(p);
  ASSERT_EQ(left.boxes.size(), right.boxes.size());
  for (std::size_t k = 0; k < left.boxes.size(); ++k) {
    EXPECT_EQ(left.boxes[k].min[0], -right.boxes[k].max[0]);
    EXPECT_EQ(left.boxes[k].max[0], -right.boxes[k].min[0]);
    EXPECT_EQ(left.boxes[k].max[2], right.boxes[k].max[2]);  // same heights: same draws
  }
  for (std::size_t k = 0; k < left.waypoints.size(); ++k) EXPECT_EQ(left.waypoints[k][0], -right.waypoints[k][0]);
  EXPECT_LT(left.waypoints.back()[0], -30.0);
  for (std::size_t k = 0; k < left.starts.size(); ++k) EXPECT_EQ(left.starts[k][0], -right.starts[k][0]);
}

// Drawn widths and junctions: the waypoints stay in the streets, clear of every block.
TEST(RandomStreet, DrawnLayoutsKeepTheRouteInsideTheStreets) {
  engine::RandomStreet p;
  p.enabled = true;
  p.turn = engine::Turn::kEither;
  p.width = {10, 24};
  p.cross_width = {10, 20};
  p.cross_at = {30, 70};
  int lefts = 0;
  std::vector<double> widths;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    p.seed = seed;
    const engine::Scene s = street_of(p);
    lefts += s.waypoints.back()[0] < 0;
    double half = 1e9;  // the kerb nearest the main street's axis
    for (const auto& b : s.boxes) half = std::min({half, std::abs(b.min[0]), std::abs(b.max[0])});
    widths.push_back(2 * half);
    for (const auto& q : s.waypoints)
      for (const auto& b : s.boxes) {
        const bool inside = q[0] > b.min[0] - 2 && q[0] < b.max[0] + 2 && q[1] > b.min[1] - 2 && q[1] < b.max[1] + 2;
        EXPECT_FALSE(inside) << "seed " << seed << ": waypoint (" << q[0] << ", " << q[1] << ") near a block";
      }
  }
  EXPECT_GT(lefts, 10);
  EXPECT_LT(lefts, 30);
  EXPECT_GE(*std::min_element(widths.begin(), widths.end()), 10.0);
  EXPECT_LE(*std::max_element(widths.begin(), widths.end()), 24.0);
  EXPECT_GT(*std::max_element(widths.begin(), widths.end()) - *std::min_element(widths.begin(), widths.end()), 5.0);
}

}  // namespace
}  // namespace swarmsim::scenes
