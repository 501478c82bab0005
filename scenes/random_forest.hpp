// Poisson-disc forests for generalisation tests: trunks placed by dart throwing, keyed by the
// counter RNG, so the same parameters give the same forest on every machine and thread count.
#pragma once

#include <vector>

#include "engine/scene.hpp"

namespace swarmsim::scenes {

// The trees of the forest `params` describes: its density and gap drawn from their intervals,
// then trunks thrown until the density is met (or 50 throws a tree have failed).
std::vector<engine::Cylinder> generate_forest(const engine::RandomForest& params);

}  // namespace swarmsim::scenes
