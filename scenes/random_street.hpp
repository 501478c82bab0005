// Street layouts drawn from ranges (engine::RandomStreet): the paper's street (scenes/street.yaml)
// is the layout of width 16, cross street 16 wide at y = 44, turning right.
#pragma once

#include "engine/scene.hpp"

namespace swarmsim::scenes {

// Appends the six blocks to scene.boxes and replaces scene.waypoints with the three migration
// points of the drawn layout; a left turn also mirrors scene.starts in x.
void add_street(const engine::RandomStreet& params, engine::Scene& scene);

}  // namespace swarmsim::scenes
