// The immutable model (MuJoCo habit): scene, swarm and sensor configuration compiled once,
// shared read-only by every episode and every thread.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "engine/config.hpp"
#include "engine/scene.hpp"
#include "engine/world.hpp"

namespace swarmsim::engine {

// The scene of the episode with this seed, drawn from a scene distribution (scenes/scene_draw);
// the engine cannot see scenes/, so the caller of compile() hands it in.
using SceneDraw = std::function<Scene(std::uint64_t episode_seed)>;

struct Model {
  EngineConfig cfg;
  Scene scene;                  // as compiled: the fixed scene, or the distribution `draw` expands
  SceneDraw draw;               // empty: every episode flies `world`; else reset() draws its own
  std::shared_ptr<const World> world;  // of `scene`: every episode's when fixed (render ISA either way)
  int n_agents = 0;             // = scene.starts.size(), also of every drawn scene
  double dt_inner = 0.01;       // s, cfg.sim.dt_control / cfg.sim.inner_steps
  double cos_half_fov = 0.5;    // cos(omega / 2)
  int fov_memory_ticks = 0;     // cfg.fov.memory in control ticks
  bool render_frames = false;   // observe() renders gray + depth + detections
  bool gray_drones_only = false;  // the gray camera casts only where drones can appear, sky elsewhere
};

// Validates cross-field constraints (ConfigError) and builds the derived parts.
// `policy_reads_frames` decides rendering when cfg.sensors.render is "auto"; `gray_read` (the
// gray pixels themselves are read, not only the detections) decides whole gray frames when
// cfg.sensors.gray_frame is "auto". With `draw`, every episode flies the scene drawn for its seed.
Model compile(const EngineConfig& cfg, const Scene& scene, bool policy_reads_frames, bool gray_read = true,
              SceneDraw draw = {});

}  // namespace swarmsim::engine
