#include "scenes/random_street.hpp"

#include <algorithm>
#include <utility>

#include "engine/rng.hpp"

namespace swarmsim::scenes {

namespace {
// Block depths behind the kerbs (m), as in scenes/street.yaml: 22 m west, and east a 28 m block,
// a 6 m alley and a 38 m block; the streets run from y = -20 to 110.
constexpr double kWestDepth = 22, kEastInner = 28, kAlley = 6, kEastOuter = 38;
constexpr double kSouth = -20, kNorth = 110;
}  // namespace

void add_street(const engine::RandomStreet& p, engine::Scene& scene) {
  const engine::RngKey key{p.seed, 1, 0, engine::Stream::kScene};  // agent slot 1: not the forest's draws
  const double w = p.width.at(engine::uniform(key, 0)) / 2, cw = p.cross_width.at(engine::uniform(key, 1));
  const double y0 = p.cross_at.at(engine::uniform(key, 2)), y1 = y0 + cw;
  const bool left = p.turn == engine::Turn::kLeft || (p.turn == engine::Turn::kEither && engine::uniform(key, 3) < 0.5);
  const double sign = left ? -1 : 1;
  int block = 0;
  auto add = [&](double x0, double x1, double ya, double yb) {
    const double h = p.height.at(engine::uniform(key, 4 + block++));
    const double xa = sign * x0, xb = sign * x1;
    scene.boxes.push_back({{std::min(xa, xb), ya, 0}, {std::max(xa, xb), yb, h}, 2});
  };
  // South of the cross street, then north of it: west, east inner, east outer.
  for (const auto& [ya, yb] : {std::pair{kSouth, y0}, std::pair{y1, kNorth}}) {
    add(-w - kWestDepth, -w, ya, yb);
    add(w, w + kEastInner, ya, yb);
    add(w + kEastInner + kAlley, w + kEastInner + kAlley + kEastOuter, ya, yb);
  }
  const double mid = y0 + cw / 2, z = p.altitude;
  scene.waypoints = {{0, y0 - 14, z}, {sign * w / 2, mid, z}, {sign * (w + 32), mid, z}};
  if (left)
    for (auto& s : scene.starts) s[0] = 0.0 - s[0];  // 0 - x: no -0 in the resolved scene
}

}  // namespace swarmsim::scenes
