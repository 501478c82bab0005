#include "scenes/scene_loader.hpp"

#include "engine/config_io.hpp"
#include "scenes/random_forest.hpp"

namespace swarmsim::scenes {

using engine::ConfigError;

void validate_scene(const engine::Scene& s, const std::string& file) {
  auto fail = [&](const std::string& what) { throw ConfigError(file + ": " + what); };
  if (s.starts.empty()) fail("key 'starts': at least one start position is needed");
  if (s.waypoints.empty()) fail("key 'waypoints': at least one migration point is needed");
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
  if (s.albedo.size() < 4) fail("key 'albedo': needs 4 values (ground, tree, wall, drone)");
}

engine::Scene read_scene(const YAML::Node& node, const std::string& file) {
  auto scene = engine::read_config<engine::Scene>(node, file);
  validate_scene(scene, file);
  if (scene.random_forest.enabled) {
    auto trees = generate_forest(scene.random_forest);
    scene.cylinders.insert(scene.cylinders.end(), trees.begin(), trees.end());
    scene.random_forest.enabled = false;  // the resolved scene lists the trees themselves
  }
  return scene;
}

engine::Scene load_scene(const std::string& file) {
  return read_scene(engine::load_yaml_file(file), file);
}

}  // namespace swarmsim::scenes
