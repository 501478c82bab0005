// Start formations and migration points drawn within bounds (engine::RandomStarts,
// engine::WaypointJitter), keyed by the counter RNG like the forest.
#pragma once

#include <optional>
#include <vector>

#include "engine/scene.hpp"

namespace swarmsim::scenes {

// The swarm size: `count` itself, or its draw from params.seed when it is a range.
int swarm_size(const engine::RandomStarts& params);
// swarm_size() starts thrown into the box, each at least min_separation from the others; nullopt
// when they do not fit within 1000 throws a drone. The first k starts of a larger swarm are the
// starts of a swarm of k.
std::optional<std::vector<engine::Triple>> generate_starts(const engine::RandomStarts& params);
// Every waypoint moved uniformly within +-params.offset per axis.
void jitter_waypoints(const engine::WaypointJitter& params, std::vector<engine::Triple>& waypoints);

}  // namespace swarmsim::scenes
