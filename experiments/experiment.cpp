#include "experiments/experiment.hpp"

#include <filesystem>

#include "scenes/scene_loader.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;
using engine::ConfigError;

Experiment load_experiment(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = engine::load_yaml_file(file);
  if (!root.IsMap()) throw ConfigError(file + ": expected a mapping of experiment keys");
  for (const auto& o : overrides) engine::apply_override(root, o);

  // The scene is a path relative to the experiment file, or a mapping given inline.
  YAML::Node scene_node = root["scene"];
  if (!scene_node.IsDefined() || scene_node.IsNull())
    throw ConfigError(file + ": key 'scene': missing (a scene file or an inline mapping)");
  engine::Scene scene;
  if (scene_node.IsScalar()) {
    fs::path path = scene_node.Scalar();
    if (path.is_relative()) path = fs::path(file).parent_path() / path;
    std::error_code ec;  // a name the OS refuses (too long) does not exist either
    if (!fs::exists(path, ec))
      throw ConfigError(file + ":" + std::to_string(scene_node.Mark().line + 1) +
                        ": key 'scene': file '" + path.string() + "' does not exist");
    scene = scenes::load_scene(path.string());
  } else {
    scene = scenes::read_scene(scene_node, file + " (scene)");
  }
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
