#include "scenes/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "engine/config_io.hpp"
#include "scenes/random_starts.hpp"
#include "scenes/scene_draw.hpp"

namespace swarmsim::scenes {

using engine::ConfigError;

namespace {
// Farther out a coordinate is a typo, and the renderer's single-precision rays lose centimetres.
constexpr double kWorldExtent = 1e5;  // m

std::string num(double v) {  // as a person writes it: 6, 2.5
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

void validate_scene(const engine::Scene& s, const std::string& file) {
  auto fail = [&](const std::string& what) { throw ConfigError(file + ": " + what); };
  auto coordinates = [&](const std::string& key, std::initializer_list<double> values) {
    for (const double v : values)
      if (!(std::abs(v) <= kWorldExtent)) fail("key '" + key + "': coordinates must be finite and within 100 km of the origin");
  };
  const auto at = [](const char* key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]"; };
  for (std::size_t i = 0; i < s.cylinders.size(); ++i) coordinates(at("cylinders", i), {s.cylinders[i].x, s.cylinders[i].y});
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const auto& b = s.boxes[i];
    coordinates(at("boxes", i), {b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]});
  }
  for (std::size_t i = 0; i < s.starts.size(); ++i) coordinates(at("starts", i), {s.starts[i][0], s.starts[i][1], s.starts[i][2]});
  for (std::size_t i = 0; i < s.waypoints.size(); ++i)
    coordinates(at("waypoints", i), {s.waypoints[i][0], s.waypoints[i][1], s.waypoints[i][2]});
  if (s.starts.empty() && !s.random_starts.enabled) fail("key 'starts': at least one start position is needed");
  if (s.waypoints.empty() && !s.random_street.enabled)
    fail("key 'waypoints': at least one migration point is needed");
  for (std::size_t i = 0; i < s.boxes.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (s.boxes[i].min[k] >= s.boxes[i].max[k])
        fail("key 'boxes[" + std::to_string(i) + "]': min must be below max on every axis");
  const auto& f = s.random_forest;
  if (f.enabled) {
    coordinates("random_forest.region_min", {f.region_min[0], f.region_min[1]});
    coordinates("random_forest.region_max", {f.region_max[0], f.region_max[1]});
    if (f.radius_min > f.radius_max) fail("key 'random_forest.radius_min': exceeds radius_max");
    if (f.region_min[0] >= f.region_max[0] || f.region_min[1] >= f.region_max[1])
      fail("key 'random_forest.region_min': must be below region_max in x and y");
  }
  if (const auto& st = s.random_street; st.enabled) {
    double widest = 0;  // |x| of the start farthest from the street's axis
    for (const auto& p : s.starts) widest = std::max(widest, std::abs(p[0]));
    if (const auto& r = s.random_starts; r.enabled) widest = std::max(std::abs(r.region_min[0]), std::abs(r.region_max[0]));
    if (st.width.lo / 2 < widest + 1)
      fail("key 'random_street.width': the narrowest street (" + num(st.width.lo) + " m) leaves a start (|x| up to " +
           num(widest) + " m) within 1 m of a wall");
  }
  if (const auto& r = s.random_starts; r.enabled) {
    coordinates("random_starts.region_min", {r.region_min[0], r.region_min[1], r.region_min[2]});
    coordinates("random_starts.region_max", {r.region_max[0], r.region_max[1], r.region_max[2]});
    for (int k = 0; k < 3; ++k)
      if (r.region_min[k] > r.region_max[k]) fail("key 'random_starts.region_min': exceeds region_max");
    auto largest = r;  // a smaller swarm's starts are the first of the largest's
    largest.count = {r.count.hi, r.count.hi};
    if (!generate_starts(largest))
      fail("key 'random_starts.count': " + std::to_string(r.count.hi) + " drones do not fit in the region " + num(r.min_separation) +
           " m apart");
  }
  if (s.per_episode && !f.enabled && !s.random_street.enabled && !s.random_starts.enabled && !s.waypoint_jitter.enabled)
    fail("key 'per_episode': nothing to draw per episode (enable random_forest, random_street, random_starts "
         "or waypoint_jitter)");
  if (s.albedo.size() < 4) fail("key 'albedo': needs 4 values (ground, tree, wall, drone)");
}

engine::Scene read_scene(const YAML::Node& node, const std::string& file) {
  auto scene = engine::read_config<engine::Scene>(node, file);
  validate_scene(scene, file);
  if (!scene.per_episode) return expand_scene(std::move(scene));
  // A distribution keeps its generators; its starts (the swarm size) are its family's own draw.
  if (scene.random_starts.enabled) scene.starts = *generate_starts(scene.random_starts);
  return scene;
}

engine::Scene load_scene(const std::string& file) {
  return read_scene(engine::load_yaml_file(file), file);
}

}  // namespace swarmsim::scenes
