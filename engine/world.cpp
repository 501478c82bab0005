#include "engine/world.hpp"

#include <utility>

#include "engine/render.hpp"

namespace swarmsim::engine {

std::shared_ptr<const World> build_world(const EngineConfig& cfg, Scene scene, bool render_frames) {
  auto w = std::make_shared<World>();
  w->scene = std::move(scene);
  w->obstacles = ObstacleIndex(w->scene);
  if (render_frames) w->render = build_render_world(cfg, w->scene);
  return w;
}

}  // namespace swarmsim::engine
