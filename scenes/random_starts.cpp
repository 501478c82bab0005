#include "scenes/random_starts.hpp"

#include <cmath>

#include "engine/rng.hpp"

namespace swarmsim::scenes {

int swarm_size(const engine::RandomStarts& p) {
  const engine::RngKey key{p.seed, 4, 0, engine::Stream::kScene};  // agent slot 4: the swarm size
  return p.count.at(engine::uniform(key, 0));
}

std::optional<std::vector<engine::Triple>> generate_starts(const engine::RandomStarts& p) {
  const engine::RngKey key{p.seed, 2, 0, engine::Stream::kScene};  // agent slot 2: the starts' draws
  const auto count = static_cast<std::size_t>(swarm_size(p));
  std::vector<engine::Triple> starts;
  for (std::uint64_t a = 0; a < 1000 * count && starts.size() < count; ++a) {
    engine::Triple s;
    for (int k = 0; k < 3; ++k) s[k] = p.region_min[k] + (p.region_max[k] - p.region_min[k]) * engine::uniform(key, 3 * a + k);
    bool free = true;
    for (const auto& t : starts)
      free = free && std::hypot(t[0] - s[0], t[1] - s[1], t[2] - s[2]) >= p.min_separation;
    if (free) starts.push_back(s);
  }
  if (starts.size() < count) return std::nullopt;
  return starts;
}

void jitter_waypoints(const engine::WaypointJitter& p, std::vector<engine::Triple>& waypoints) {
  const engine::RngKey key{p.seed, 3, 0, engine::Stream::kScene};  // agent slot 3: the waypoints' draws
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    for (int k = 0; k < 3; ++k) waypoints[i][k] += p.offset[k] * (2 * engine::uniform(key, 3 * i + k) - 1);
}

}  // namespace swarmsim::scenes
