// What one episode flies through: a scene and the structures built from it (obstacle grid,
// Embree BVH). A fixed scene has one World shared by every episode of its Model; a scene drawn
// per episode (Model::draw) gets its own at reset.
#pragma once

#include <memory>

#include "engine/config.hpp"
#include "engine/obstacles.hpp"
#include "engine/scene.hpp"

namespace swarmsim::engine {

struct RenderWorld;  // Embree device + static scene (engine/render.cpp)

struct World {
  Scene scene;              // concrete: random forest and street already expanded
  ObstacleIndex obstacles;  // grid over scene.cylinders and scene.boxes
  std::shared_ptr<const RenderWorld> render;  // null when frames are never rendered
};

// Builds the obstacle grid and, with `render_frames`, the Embree world of `scene`.
std::shared_ptr<const World> build_world(const EngineConfig& cfg, Scene scene, bool render_frames);

}  // namespace swarmsim::engine
