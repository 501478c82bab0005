#include "engine/world.hpp"

#include <utility>

#include "engine/render.hpp"

namespace swarmsim::engine {

std::shared_ptr<const World> build_world(const EngineConfig& cfg, Scene scene, bool render_frames) {
  auto w = std::make_shared<World>();
  w->scene = std::move(scene);
  w->obstacles = ObstacleIndex(w->scene);
  if (w->scene.formation_route) {
    Vec3 centre = Vec3::Zero();
    for (const auto& s : w->scene.starts) centre += to_vec(s);
    centre /= static_cast<double>(w->scene.starts.size());
    for (const auto& s : w->scene.starts) {
      Vec3 offset = to_vec(s) - centre;
      offset.z() = 0.0;  // the route keeps the waypoints' heights
      w->route_offset.push_back(offset);
    }
  }
  if (render_frames) w->render = build_render_world(cfg, w->scene);
  return w;
}

}  // namespace swarmsim::engine
