// The immutable model (MuJoCo habit): scene, swarm and sensor configuration compiled once,
// shared read-only by every episode and every thread.
#pragma once

#include <memory>

#include "engine/config.hpp"
#include "engine/obstacles.hpp"
#include "engine/scene.hpp"

namespace swarmsim::engine {

struct RenderWorld;  // Embree device + static scene (engine/render.cpp)

struct Model {
  EngineConfig cfg;
  Scene scene;                  // random forest already expanded into cylinders
  ObstacleIndex obstacles;
  int n_agents = 0;             // = scene.starts.size()
  double dt_inner = 0.01;       // s, cfg.sim.dt_control / cfg.sim.inner_steps
  double cos_half_fov = 0.5;    // cos(omega / 2)
  int fov_memory_ticks = 0;     // cfg.fov.memory in control ticks
  bool render_frames = false;   // observe() renders gray + depth + detections
  bool gray_drones_only = false;  // the gray camera casts only where drones can appear, sky elsewhere
  std::shared_ptr<const RenderWorld> render;  // null when frames are never rendered
};

// Validates cross-field constraints (ConfigError) and builds the derived parts.
// `policy_reads_frames` decides rendering when cfg.sensors.render is "auto"; `gray_read` (the
// gray pixels themselves are read, not only the detections) decides whole gray frames when
// cfg.sensors.gray_frame is "auto".
Model compile(const EngineConfig& cfg, const Scene& scene, bool policy_reads_frames, bool gray_read = true);

}  // namespace swarmsim::engine
