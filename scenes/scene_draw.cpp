#include "scenes/scene_draw.hpp"

#include <string>
#include <utility>

#include "engine/rng.hpp"

#include "engine/config_io.hpp"
#include "scenes/random_forest.hpp"
#include "scenes/random_starts.hpp"
#include "scenes/random_street.hpp"

namespace swarmsim::scenes {

engine::Scene expand_scene(engine::Scene s) {
  if (s.random_forest.enabled) {
    const auto trees = generate_forest(s.random_forest);
    s.cylinders.insert(s.cylinders.end(), trees.begin(), trees.end());
    s.random_forest.enabled = false;  // the resolved scene lists the trees themselves
  }
  if (s.random_starts.enabled) {  // before the street, which mirrors them for a left turn
    const auto starts = generate_starts(s.random_starts);
    if (!starts)
      throw engine::ConfigError("scene '" + s.name + "': key 'random_starts': " + std::to_string(swarm_size(s.random_starts)) +
                                " drones do not fit in the region at min_separation (seed " +
                                std::to_string(s.random_starts.seed) + ")");
    s.starts = *starts;
    s.random_starts.enabled = false;
    s.random_starts.count = {static_cast<int>(starts->size()), static_cast<int>(starts->size())};  // the size drawn
  }
  if (s.random_street.enabled) {
    add_street(s.random_street, s);
    s.random_street.enabled = false;
  }
  if (s.waypoint_jitter.enabled) {  // after the street, which places them
    jitter_waypoints(s.waypoint_jitter, s.waypoints);
    s.waypoint_jitter.enabled = false;
  }
  s.per_episode = false;
  return s;
}

namespace {

// Each generator's seed is a family: (family, episode seed) keys the one drawn; the agent
// slot tells the generators apart.
std::uint64_t drawn_seed(std::uint64_t episode_seed, std::uint64_t generator, std::uint64_t family) {
  return engine::hash_key({episode_seed, generator, family, engine::Stream::kSceneDraw}, 0);
}

}  // namespace

engine::Scene draw_scene(const engine::Scene& distribution, std::uint64_t episode_seed) {
  engine::Scene s = distribution;
  s.random_forest.seed = drawn_seed(episode_seed, 0, distribution.random_forest.seed);
  s.random_street.seed = drawn_seed(episode_seed, 1, distribution.random_street.seed);
  s.random_starts.seed = drawn_seed(episode_seed, 2, distribution.random_starts.seed);
  s.waypoint_jitter.seed = drawn_seed(episode_seed, 3, distribution.waypoint_jitter.seed);
  return expand_scene(std::move(s));
}

bool draws_swarm_size(const engine::Scene& s) {
  return s.per_episode && s.random_starts.enabled && !s.random_starts.count.fixed();
}

int drawn_swarm_size(const engine::Scene& distribution, std::uint64_t episode_seed) {
  if (!draws_swarm_size(distribution)) return static_cast<int>(distribution.starts.size());
  auto starts = distribution.random_starts;
  starts.seed = drawn_seed(episode_seed, 2, starts.seed);
  return swarm_size(starts);
}

engine::Scene with_swarm_size(engine::Scene distribution, int n) {
  auto& r = distribution.random_starts;
  r.count = {n, n};
  distribution.starts = *generate_starts(r);  // fits: the loader checked the largest swarm
  return distribution;
}

}  // namespace swarmsim::scenes
