// Static-obstacle queries on a uniform 2-D grid: distances, nearest obstacles, and whether
// a segment is blocked. Cost per query is independent of the number of obstacles.
#pragma once

#include <vector>

#include "engine/scene.hpp"
#include "engine/types.hpp"

namespace swarmsim::engine {

// One obstacle as the expert and the metrics see it.
struct ObstacleRef {
  enum Kind { kCylinder, kBox } kind;
  int index;         // into Scene::cylinders or Scene::boxes
  double distance;   // m, from the query point to the obstacle surface (negative inside)
};

class ObstacleIndex {
 public:
  ObstacleIndex() = default;
  ObstacleIndex(const Scene& scene, double cell = 4.0);

  // Distance from p to the nearest obstacle surface (cylinders and boxes, not the ground);
  // +infinity when the scene has none within `horizon`.
  double distance(const Scene& scene, const Vec3& p, double horizon = 1e9) const;
  // Obstacles whose surface is within `radius` of p, nearest first (ties by kind, index).
  void near(const Scene& scene, const Vec3& p, double radius, std::vector<ObstacleRef>& out) const;
  // True when the open segment a -> b passes through an obstacle.
  bool blocked(const Scene& scene, const Vec3& a, const Vec3& b) const;

  bool empty() const { return cells_.empty(); }

 private:
  template <class F>
  void for_cells(double x0, double y0, double x1, double y1, F&& f) const;

  static constexpr double kMaxCellsPerAxis = 1024;

  double cell_ = 4.0;  // m, grown for scenes wider than kMaxCellsPerAxis cells
  double x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;  // obstacle ids: cylinder i -> i, box j -> ncyl + j
  int ncyl_ = 0;
};

double cylinder_distance(const Cylinder& c, const Vec3& p);
// Unit vector pointing from the obstacle's closest surface point towards p.
Vec3 obstacle_normal(const Scene& scene, const ObstacleRef& ref, const Vec3& p);
double box_distance(const Box& b, const Vec3& p);

}  // namespace swarmsim::engine
