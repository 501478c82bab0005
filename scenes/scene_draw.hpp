// Turns a scene with generators (random_forest, random_street, random_starts, waypoint_jitter)
// into the concrete scene an
// episode flies: once at load time for a fixed scene, or per episode with Scene::per_episode.
#pragma once

#include <cstdint>

#include "engine/scene.hpp"

namespace swarmsim::scenes {

// Runs the generators with their own seeds: the scene every episode shares.
engine::Scene expand_scene(engine::Scene scene);
// Runs them with seeds drawn from theirs and the episode seed by the counter RNG, so episode k
// of a run flies its own forest or street and the same seed always draws the same one.
engine::Scene draw_scene(const engine::Scene& distribution, std::uint64_t episode_seed);

}  // namespace swarmsim::scenes
