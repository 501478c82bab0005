// Scenes written as YAML text in the tests, read as if from the file "bad.yaml".
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "engine/config_io.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::scenes {

inline engine::Scene from_text(const std::string& text) { return read_scene(YAML::Load(text), "bad.yaml"); }

// The ConfigError's message, "" when the scene loads.
inline std::string error_of(const std::string& text) {
  try {
    from_text(text);
  } catch (const engine::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace swarmsim::scenes
