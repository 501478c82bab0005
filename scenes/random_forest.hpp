// Poisson-disc forests for generalisation tests: trunks placed by dart throwing, keyed by the
// counter RNG, so the same parameters give the same forest on every machine and thread count.
#pragma once

#include <vector>

#include "engine/scene.hpp"

namespace swarmsim::scenes {

std::vector<engine::Cylinder> generate_forest(const engine::RandomForest& params);

}  // namespace swarmsim::scenes
