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

// A distribution whose random_starts.count is a range draws the swarm size per episode too. One
// Model has one swarm size, so a run compiles one per size drawn, each from with_swarm_size().
bool draws_swarm_size(const engine::Scene& distribution);
// The swarm size of the episode with this seed (the distribution's own when not drawn).
int drawn_swarm_size(const engine::Scene& distribution, std::uint64_t episode_seed);
// The distribution restricted to swarms of n (its starts the family's first n); an episode it
// draws is the one the full distribution draws for a seed of that size.
engine::Scene with_swarm_size(engine::Scene distribution, int n);

}  // namespace swarmsim::scenes
