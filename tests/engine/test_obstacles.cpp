#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/obstacles.hpp"

namespace swarmsim::engine {
namespace {

Scene two_obstacles() {
  Scene s;
  s.cylinders.push_back({0.0, 0.0, 1.0, 10.0, 1});
  s.boxes.push_back({{10.0, -1.0, 0.0}, {12.0, 1.0, 5.0}, 2});
  return s;
}

TEST(Obstacles, DistancesMatchClosedForm) {
  const Scene s = two_obstacles();
  EXPECT_DOUBLE_EQ(cylinder_distance(s.cylinders[0], Vec3(3, 4, 2)), 4.0);
  EXPECT_DOUBLE_EQ(cylinder_distance(s.cylinders[0], Vec3(0.5, 0, 2)), -0.5);
  EXPECT_DOUBLE_EQ(cylinder_distance(s.cylinders[0], Vec3(4, 0, 13)), std::hypot(3.0, 3.0));
  EXPECT_DOUBLE_EQ(box_distance(s.boxes[0], Vec3(8, 0, 1)), 2.0);
  EXPECT_DOUBLE_EQ(box_distance(s.boxes[0], Vec3(13, 2, 6)), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(box_distance(s.boxes[0], Vec3(11, 0, 1)), -1.0);
}

TEST(Obstacles, IndexAgreesWithBruteForce) {
  Scene s;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) s.cylinders.push_back({3.5 + 7 * i, 7.5 + 10 * j, 1.0, 12.0, 1});
  const ObstacleIndex index(s);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(-5 + 0.13 * k, -3 + 0.17 * k, 3.0);
    double brute = 1e300;
    for (const auto& c : s.cylinders) brute = std::min(brute, cylinder_distance(c, p));
    ASSERT_DOUBLE_EQ(index.distance(s, p), brute) << "at " << p.transpose();
    std::vector<ObstacleRef> near;
    index.near(s, p, 4.0, near);
    int expected = 0;
    for (const auto& c : s.cylinders) expected += cylinder_distance(c, p) <= 4.0;
    ASSERT_EQ(static_cast<int>(near.size()), expected);
    for (std::size_t i = 1; i < near.size(); ++i) ASSERT_LE(near[i - 1].distance, near[i].distance);
  }
}

// A scene 200 km wide gets a coarser grid, not 2.5e9 cells, and far queries stay exact.
TEST(Obstacles, AVastSceneKeepsExactDistancesOnABoundedGrid) {
  Scene s;
  s.cylinders.push_back({-1e5, 0.0, 1.0, 10.0, 1});
  s.cylinders.push_back({1e5, 3.0, 1.0, 10.0, 1});
  const ObstacleIndex index(s);
  EXPECT_DOUBLE_EQ(index.distance(s, Vec3(-1e5 + 5, 0, 2)), 4.0);
  EXPECT_DOUBLE_EQ(index.distance(s, Vec3(1e5, 3 + 2.5, 2)), 1.5);
  EXPECT_DOUBLE_EQ(index.distance(s, Vec3(1e5 + 1000, 3, 2)), 999.0);
  EXPECT_EQ(index.distance(s, Vec3(1e30, 3, 2)), std::numeric_limits<double>::infinity());  // past its reach
  std::vector<ObstacleRef> near;
  index.near(s, Vec3(1e5 + 1.5, 3, 2), 1.0, near);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].index, 1);
}

TEST(Obstacles, SegmentsAreBlockedOnlyThroughObstacles) {
  const Scene s = two_obstacles();
  const ObstacleIndex index(s);
  EXPECT_TRUE(index.blocked(s, Vec3(-3, 0, 2), Vec3(3, 0, 2)));
  EXPECT_FALSE(index.blocked(s, Vec3(-3, 1.5, 2), Vec3(3, 1.5, 2)));
  EXPECT_FALSE(index.blocked(s, Vec3(-3, 0, 11), Vec3(3, 0, 11)));  // over the trunk
  EXPECT_TRUE(index.blocked(s, Vec3(9, 0, 1), Vec3(13, 0, 1)));
  EXPECT_FALSE(index.blocked(s, Vec3(9, 0, 6), Vec3(13, 0, 6)));     // over the box
  EXPECT_FALSE(index.blocked(s, Vec3(3, -5, 2), Vec3(8, 5, 2)));     // between them
}

TEST(Obstacles, NormalPointsAwayFromTheSurface) {
  const Scene s = two_obstacles();
  const Vec3 n = obstacle_normal(s, {ObstacleRef::kCylinder, 0, 0}, Vec3(0, 3, 2));
  EXPECT_NEAR((n - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  const Vec3 b = obstacle_normal(s, {ObstacleRef::kBox, 0, 0}, Vec3(8, 0, 2));
  EXPECT_NEAR((b - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace swarmsim::engine
