// What the world is made of: static obstacles, start poses and the migration route.
// Loaded from scenes/*.yaml by scenes/scene_loader; the engine only consumes it.
#pragma once

#include <string>
#include <vector>

#include "engine/config_io.hpp"
#include "engine/types.hpp"

namespace swarmsim::engine {

// Vertical cylinder standing on the ground (trees in the forest).
struct Cylinder {
  double x = 0, y = 0;   // axis position, m
  double radius = 1.0;   // m
  double height = 10.0;  // m, from z = 0
  int material = 1;      // index into Scene::albedo
  template <class V>
  void visit(V& v) {
    v("x", x);
    v("y", y);
    v("radius", radius, Range{0.01, 100});
    v("height", height, Range{0.01, 1000});
    v("material", material, Range{0, 15});
  }
};

// Axis-aligned box (buildings in the street).
struct Box {
  Triple min{0, 0, 0};  // m
  Triple max{1, 1, 1};  // m
  int material = 2;
  template <class V>
  void visit(V& v) {
    v("min", min);
    v("max", max);
    v("material", material, Range{0, 15});
  }
};

// Poisson-disc forest generated at load time (scenes/random_forest).
struct RandomForest {
  bool enabled = false;
  Triple region_min{0, 0, 0};  // m, the x-y rectangle to fill (z ignored)
  Triple region_max{49, 75, 0};
  double density = 0.013;     // trees per m^2
  double radius_min = 0.5;    // m
  double radius_max = 1.0;    // m
  double min_gap = 3.0;       // m, free space between trunks
  double height = 10.0;       // m
  std::uint64_t seed = 1;
  std::vector<Triple> keep_clear;  // x, y, radius of discs left free (start area, targets)
  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("region_min", region_min);
    v("region_max", region_max);
    v("density", density, Range{0, 1});
    v("radius_min", radius_min, Range{0.05, 20});
    v("radius_max", radius_max, Range{0.05, 20});
    v("min_gap", min_gap, Range{0, 100});
    v("height", height, Range{0.1, 1000});
    v("seed", seed);
    v("keep_clear", keep_clear);
  }
};

struct Scene {
  std::string name = "empty";
  bool ground = true;                  // plane z = 0
  std::vector<Cylinder> cylinders;
  std::vector<Box> boxes;
  RandomForest random_forest;          // appended to cylinders by the loader
  std::vector<Triple> starts;          // m, one per drone; the swarm size
  std::vector<Triple> waypoints;       // m, migration points in order, shared by all drones
  double acceptance_radius = 3.0;      // m, r_acc
  bool obstacle_metric = true;         // false: d_min_obs is reported as null (open street)
  std::vector<double> albedo{0.55, 0.35, 0.6, 0.9};  // gray per material: ground, tree, wall, drone
  template <class V>
  void visit(V& v) {
    v("name", name);
    v("ground", ground);
    v("cylinders", cylinders);
    v("boxes", boxes);
    v("random_forest", random_forest);
    v("starts", starts);
    v("waypoints", waypoints);
    v("acceptance_radius", acceptance_radius, Range{0.1, 100});
    v("obstacle_metric", obstacle_metric);
    v("albedo", albedo, Range{0, 1});
  }
};

}  // namespace swarmsim::engine
