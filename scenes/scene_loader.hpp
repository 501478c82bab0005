// Reads scenes/*.yaml into an engine::Scene, validating every key and cross-field rule.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "engine/scene.hpp"

namespace swarmsim::scenes {

// Loads, validates and expands (random forest, random street) a scene file; a per_episode scene
// stays a distribution for scenes::draw_scene. ConfigError on bad input.
engine::Scene load_scene(const std::string& file);
// The same for a scene given inline (`file` only names it in messages).
engine::Scene read_scene(const YAML::Node& node, const std::string& file);
// Cross-field checks; throws ConfigError naming `file`.
void validate_scene(const engine::Scene& scene, const std::string& file);

}  // namespace swarmsim::scenes
