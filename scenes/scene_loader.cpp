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
std::string num(double v) {  // as a person writes it: 6, 2.5
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

void validate_scene(const engine::Scene& s, const std::string& file) {
  auto fail = [&](const std::string& what) { throw ConfigError(file + ": " + what); };
  if (s.starts.empty() && !s.random_starts.enabled) fail("key 'starts': at least one start position is needed");
  if (s.waypoints.empty() && !s.random_street.enabled)
    fail("key 'waypoints': at least one migration point is needed");
  for (std::size_t i = 0; i < s.boxes.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (s.boxes[i].min[k] >= s.boxes[i].max[k])
        fail("key 'boxes[" + std::to_string(i) + "]': min must be below max on every axis");
  const auto& f = s.random_forest;
  if (f.enabled) {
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
    for (int k = 0; k < 3; ++k)
      if (r.region_min[k] > r.region_max[k]) fail("key 'random_starts.region_min': exceeds region_max");
    if (!generate_starts(r))
      fail("key 'random_starts.count': " + std::to_string(r.count) + " drones do not fit in the region " + num(r.min_separation) +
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
