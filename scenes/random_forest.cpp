#include "scenes/random_forest.hpp"

#include <cmath>

#include "engine/rng.hpp"

namespace swarmsim::scenes {

std::vector<engine::Cylinder> generate_forest(const engine::RandomForest& p) {
  using engine::RngKey;
  const double w = p.region_max[0] - p.region_min[0], h = p.region_max[1] - p.region_min[1];
  // The forest's own parameters come from tick 1, the trees from tick 0 (as before ranges existed).
  const RngKey params{p.seed, 0, 1, engine::Stream::kScene};
  const double density = p.density.at(engine::uniform(params, 0)), gap = p.min_gap.at(engine::uniform(params, 1));
  const auto target = static_cast<std::size_t>(std::llround(density * w * h));
  const std::uint64_t attempts = 50 * target + 100;  // dart throwing gives up after this
  std::vector<engine::Cylinder> trees;
  const RngKey key{p.seed, 0, 0, engine::Stream::kScene};
  for (std::uint64_t a = 0; a < attempts && trees.size() < target; ++a) {
    engine::Cylinder c;
    c.x = p.region_min[0] + w * engine::uniform(key, 3 * a);
    c.y = p.region_min[1] + h * engine::uniform(key, 3 * a + 1);
    c.radius = p.radius_min + (p.radius_max - p.radius_min) * engine::uniform(key, 3 * a + 2);
    c.height = p.height;
    bool free = true;
    for (const auto& t : trees)
      free = free && std::hypot(t.x - c.x, t.y - c.y) >= t.radius + c.radius + gap;
    for (const auto& k : p.keep_clear)
      free = free && std::hypot(k[0] - c.x, k[1] - c.y) >= k[2] + c.radius;
    if (free) trees.push_back(c);
  }
  return trees;
}

}  // namespace swarmsim::scenes
