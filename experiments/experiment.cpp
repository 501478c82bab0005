#include "experiments/experiment.hpp"

#include <filesystem>

#include "scenes/scene_loader.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;
using engine::ConfigError;

namespace {
// The file a `scene:` path names, relative to the experiment file; it must exist.
fs::path scene_path(const std::string& file, const YAML::Node& scene_node) {
  fs::path path = scene_node.Scalar();
  if (path.is_relative()) path = fs::path(file).parent_path() / path;
  std::error_code ec;  // a name the OS refuses (too long) does not exist either
  if (!fs::exists(path, ec))
    throw ConfigError(file + ":" + std::to_string(scene_node.Mark().line + 1) +
                      ": key 'scene': file '" + path.string() + "' does not exist");
  return path;
}
}  // namespace

Experiment load_experiment(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = engine::load_yaml_file(file);
  if (!root.IsMap()) throw ConfigError(file + ": expected a mapping of experiment keys");
  std::string scene_file = file + " (scene)";  // what messages about an inline scene name
  // `scene=FILE` first, so that `scene.KEY=V` edits the scene the run flies whatever the order.
  std::vector<std::string> ordered;
  for (const auto& o : overrides)
    if (o.rfind("scene=", 0) == 0) ordered.push_back(o);
  for (const auto& o : overrides)
    if (o.rfind("scene=", 0) != 0) ordered.push_back(o);
  for (const auto& o : ordered) {
    // `scene.KEY=V` on a scene file: the file's mapping takes the place of its name first.
    if (o.rfind("scene.", 0) == 0 && root["scene"].IsScalar()) {
      const fs::path path = scene_path(file, root["scene"]);
      root["scene"] = engine::load_yaml_file(path.string());
      scene_file = path.string();
    }
    engine::apply_override(root, o);
  }

  // The scene is a path relative to the experiment file, or a mapping given inline.
  YAML::Node scene_node = root["scene"];
  if (!scene_node.IsDefined() || scene_node.IsNull())
    throw ConfigError(file + ": key 'scene': missing (a scene file or an inline mapping)");
  engine::Scene scene = scene_node.IsScalar() ? scenes::load_scene(scene_path(file, scene_node).string())
                                              : scenes::read_scene(scene_node, scene_file);
  root.remove("scene");

  auto e = engine::read_config<Experiment>(root, file);
  e.scene = std::move(scene);
  e.file = file;
  const auto& p = e.policy;
  const bool known = p == "goal" || p == "flocking" || p == "expert" || p.rfind("student:", 0) == 0 ||
                     p.rfind("rl:", 0) == 0;
  if (!known)
    throw ConfigError(file + ": key 'policy': '" + p +
                      "' is not one of goal, flocking, expert, student:WEIGHTS, rl:ACTOR");
  if (e.engine.failure.t_max < e.engine.failure.t_min)
    throw ConfigError(file + ": key 'failure.t_max': " + std::to_string(e.engine.failure.t_max) +
                      " is below failure.t_min " + std::to_string(e.engine.failure.t_min));
  return e;
}

std::string resolved_yaml(const Experiment& e) {
  YAML::Emitter out;
  engine::YamlWriter writer(out);
  out << YAML::BeginMap;
  out << YAML::Key << "scene" << YAML::Value;
  writer.write_value(e.scene);
  const_cast<Experiment&>(e).visit(writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace swarmsim::experiments
