#include "engine/model.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace swarmsim::engine {

Model compile(const EngineConfig& cfg, const Scene& scene, bool policy_reads_frames, bool gray_read,
              SceneDraw draw) {
  if (scene.starts.empty()) throw ConfigError("scene '" + scene.name + "': no start positions");
  if (scene.waypoints.empty() && !draw) throw ConfigError("scene '" + scene.name + "': no waypoints");
  if (cfg.quad.thrust_max <= cfg.quad.mass * kGravity)
    throw ConfigError("quad.thrust_max must exceed mass * g (the drone could not hover)");
  for (const auto& [name, cam] : {std::pair{"gray", &cfg.sensors.gray}, std::pair{"depth", &cfg.sensors.depth}})
    if (cam->projection == Projection::kPinhole && cam->hfov_deg > 170)
      throw ConfigError(std::string("sensors.") + name + ".hfov_deg: a pinhole camera sees at most 170 deg; " +
                        "wider views need projection: cylindrical");
    else if (cam->projection == Projection::kEquirectangular && cam->hfov_deg * cam->height > 180.0 * cam->width)
      throw ConfigError(std::string("sensors.") + name + ".hfov_deg * height / width: an " +
                        "equirectangular camera sees at most 180 deg vertically");
  if (cfg.failure.count >= static_cast<int>(scene.starts.size()))
    throw ConfigError("failure.count: " + std::to_string(cfg.failure.count) + " of " +
                      std::to_string(scene.starts.size()) + " drones would leave no survivor");
  Model m;
  m.cfg = cfg;
  m.scene = scene;
  m.draw = std::move(draw);
  m.n_agents = static_cast<int>(scene.starts.size());
  m.dt_inner = cfg.sim.dt_control / cfg.sim.inner_steps;
  m.cos_half_fov = std::cos(0.5 * cfg.fov.omega_deg * M_PI / 180.0);
  m.fov_memory_ticks = static_cast<int>(std::lround(cfg.fov.memory / cfg.sim.dt_control));
  const auto& mode = cfg.sensors.render;
  m.render_frames = mode == RenderMode::kAlways || (mode == RenderMode::kAuto && policy_reads_frames);
  m.gray_drones_only = m.render_frames && !gray_read && cfg.sensors.gray_frame == GrayFrame::kAuto;
  m.world = build_world(cfg, m.scene, m.render_frames);
  return m;
}

}  // namespace swarmsim::engine
