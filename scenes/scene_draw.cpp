#include "scenes/scene_draw.hpp"

#include <utility>

#include "engine/rng.hpp"
#include <string>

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
      throw engine::ConfigError("scene '" + s.name + "': key 'random_starts': " + std::to_string(s.random_starts.count) +
                                " drones do not fit in the region at min_separation (seed " +
                                std::to_string(s.random_starts.seed) + ")");
    s.starts = *starts;
    s.random_starts.enabled = false;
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

engine::Scene draw_scene(const engine::Scene& distribution, std::uint64_t episode_seed) {
  engine::Scene s = distribution;
  // Each generator's seed is a family: (family, episode seed) keys the one drawn; the agent
  // slot tells the generators apart.
  auto seed_of = [&](std::uint64_t generator, std::uint64_t family) {
    return engine::hash_key({episode_seed, generator, family, engine::Stream::kSceneDraw}, 0);
  };
  s.random_forest.seed = seed_of(0, distribution.random_forest.seed);
  s.random_street.seed = seed_of(1, distribution.random_street.seed);
  s.random_starts.seed = seed_of(2, distribution.random_starts.seed);
  s.waypoint_jitter.seed = seed_of(3, distribution.waypoint_jitter.seed);
  return expand_scene(std::move(s));
}

}  // namespace swarmsim::scenes
