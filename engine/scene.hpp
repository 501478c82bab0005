// What the world is made of: static obstacles, start poses and the migration route, or (with
// per_episode) a distribution of them. Loaded from scenes/*.yaml by scenes/scene_loader, drawn
// by scenes/scene_draw; the engine only consumes it.
#pragma once

#include <array>
#include <cstdint>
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

// Poisson-disc forest generated at load time, or per episode with Scene::per_episode
// (scenes/random_forest). Interval fields are drawn once per forest.
struct RandomForest {
  bool enabled = false;
  Triple region_min{0, 0, 0};  // m, the x-y rectangle to fill (z ignored)
  Triple region_max{49, 75, 0};
  Interval density{0.013, 0.013};  // trees per m^2
  double radius_min = 0.5;    // m, each trunk's radius drawn in [radius_min, radius_max]
  double radius_max = 1.0;    // m
  Interval min_gap{3.0, 3.0};  // m, free space between trunks
  double height = 10.0;       // m
  std::uint64_t seed = 1;     // the forest; per episode, the family its forests are drawn from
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

// Which way the cross street of a random street leaves the main street (+x is right).
enum class Turn { kRight, kLeft, kEither };
constexpr std::array<const char*, 3> enum_names(Turn) { return {"right", "left", "either"}; }

// The paper's street (scenes/street.yaml) as a layout drawn from ranges (scenes/random_street):
// a main street along +y centred on x = 0, a cross street from y = cross_at to cross_at +
// cross_width, six blocks of drawn heights, and the three migration points placed in the
// streets (they replace Scene::waypoints). A left turn mirrors everything in x, starts included.
struct RandomStreet {
  bool enabled = false;
  Turn turn = Turn::kRight;
  Interval width{16, 16};        // m, main street, wall to wall
  Interval cross_width{16, 16};  // m, cross street
  Interval cross_at{44, 44};     // m, y of the cross street's near kerb
  Interval height{15, 24};       // m, each block's height, drawn per block
  double altitude = 5.0;         // m, of the migration points
  std::uint64_t seed = 1;        // the layout; per episode, the family its layouts are drawn from
  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("turn", turn);
    v("width", width, Range{4, 60});
    v("cross_width", cross_width, Range{4, 60});
    v("cross_at", cross_at, Range{20, 100});
    v("height", height, Range{1, 200});
    v("altitude", altitude, Range{0.5, 100});
    v("seed", seed);
  }
};

// Start positions drawn in a box (scenes/random_starts): `count` drones at least min_separation
// apart, in place of Scene::starts. A count range draws the swarm size too; a run then
// compiles one Model per size it drew (experiments/runner).
struct RandomStarts {
  bool enabled = false;
  CountInterval count{5, 5};      // drones
  Triple region_min{-5, -5, 3};   // m, the box the starts are drawn in (equal z: one altitude)
  Triple region_max{5, 5, 3};     // m
  double min_separation = 2.0;    // m, between any two starts
  std::uint64_t seed = 1;         // the formation; per episode, the family they are drawn from
  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("count", count, Range{1, 1000});
    v("region_min", region_min);
    v("region_max", region_max);
    v("min_separation", min_separation, Range{0, 100});
    v("seed", seed);
  }
};

// Every migration point moved by a uniform offset within +-offset per axis (scenes/random_starts).
struct WaypointJitter {
  bool enabled = false;
  Triple offset{0, 0, 0};  // m, largest move along x, y, z
  std::uint64_t seed = 1;  // the moves; per episode, the family they are drawn from
  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("offset", offset, Range{0, 1000});
    v("seed", seed);
  }
};

struct Scene {
  std::string name = "empty";
  bool ground = true;                  // plane z = 0
  std::vector<Cylinder> cylinders;
  std::vector<Box> boxes;
  RandomForest random_forest;          // appended to cylinders by the loader, or per episode
  RandomStreet random_street;          // appended to boxes (and sets waypoints), likewise
  RandomStarts random_starts;          // replaces starts, likewise
  WaypointJitter waypoint_jitter;      // moves the waypoints, likewise (after random_street)
  bool per_episode = false;            // the generators run for every episode, keyed by its seed
  std::vector<Triple> starts;          // m, one per drone; the swarm size (random_starts: its draw)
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
    v("random_street", random_street);
    v("random_starts", random_starts);
    v("waypoint_jitter", waypoint_jitter);
    v("per_episode", per_episode);
    v("starts", starts);
    v("waypoints", waypoints);
    v("acceptance_radius", acceptance_radius, Range{0.1, 100});
    v("obstacle_metric", obstacle_metric);
    v("albedo", albedo, Range{0, 1});
  }
};

}  // namespace swarmsim::engine
