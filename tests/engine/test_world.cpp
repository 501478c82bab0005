#include <gtest/gtest.h>

#include <cmath>

#include "engine/batch.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "engine/step.hpp"

namespace swarmsim::engine {
namespace {

// One drone at the origin heading +x to a waypoint 30 m away; odd seeds put a tree 6 m ahead.
Scene lane(std::uint64_t seed) {
  Scene s;
  s.name = "lane";
  s.starts = {{0.0, 0.0, 3.0}};
  s.waypoints = {{30.0, 0.0, 3.0}};
  if (seed % 2) s.cylinders.push_back({.x = 6.0, .y = 0.0, .radius = 1.0, .height = 10.0});
  return s;
}

EngineConfig small_frames() {
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  cfg.sensors.render = RenderMode::kAlways;
  cfg.sensors.gray = {.width = 32, .height = 24, .hfov_deg = 90.0};
  cfg.sensors.depth = {.width = 16, .height = 16, .hfov_deg = 90.0};
  return cfg;
}

TEST(World, AFixedSceneIsSharedByEveryEpisode) {
  const Model m = compile(small_frames(), lane(1), true);
  Batch b(m, 0, 3);
  for (const Data& d : b.episodes()) EXPECT_EQ(d.world.get(), m.world.get());
}

// The drawn scene is the episode's everywhere: obstacle queries, the BVH the camera sees, reset.
TEST(World, DrawnScenesAreBuiltPerEpisode) {
  const Model m = compile(small_frames(), lane(0), true, true, lane);
  Batch b(m, 4, 2);  // seeds 4 (no tree) and 5 (tree)
  ASSERT_NE(b[0].world.get(), m.world.get());
  EXPECT_TRUE(b[0].world->scene.cylinders.empty());
  ASSERT_EQ(b[1].world->scene.cylinders.size(), 1u);
  EXPECT_TRUE(b[0].world->obstacles.empty());
  EXPECT_NEAR(b[1].world->obstacles.distance(b[1].world->scene, Vec3(0, 0, 3)), 5.0, 1e-12);
  for (Data& d : b.episodes()) observe(m, d);
  const auto& s = m.cfg.sensors.depth;
  const auto centre = [&](const Data& d) { return depth_of(m, d, 0)[(s.height / 2) * s.width + s.width / 2]; };
  // The trunk (x = 6, r = 1) from the camera at x = 0.1 through the pixel 1/16 off the axis:
  // (t - 5.9)^2 + (t / 16)^2 = 1 at t = 4.949 m, within the tessellation's 5 mm.
  EXPECT_NEAR(centre(b[1]), 4.949, 0.006);
  EXPECT_GT(centre(b[0]), 19.0);  // nothing within max_range (20 m)
}

TEST(World, TheDigestCoversTheDrawnScene) {
  // Two draws that differ only in a tree far off the route: same flight, other digest.
  const SceneDraw far_tree = [](std::uint64_t seed) {
    Scene s = lane(0);
    s.cylinders.push_back({.x = 100.0 + static_cast<double>(seed), .y = 100.0, .radius = 1.0, .height = 10.0});
    return s;
  };
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  cfg.los.sigma_deg = 0;
  const Model m = compile(cfg, lane(0), false, true, far_tree);
  const Model fixed = compile(cfg, far_tree(0), false);
  auto digest = [](const Model& model, std::uint64_t seed) {
    Batch b(model, seed, 1);
    rollout(model, b, [&](std::span<Data* const> live) {
      for (Data* d : live) d->action[0] = Vec3(1, 0, 0);
    });
    return std::pair{b[0].digest.hex(), b[0].pos[0]};
  };
  const auto [a0, p0] = digest(m, 0);
  const auto [a1, p1] = digest(m, 1);
  const auto [f0, q0] = digest(fixed, 0);
  const auto [f1, q1] = digest(fixed, 1);
  EXPECT_EQ(f0, f1);  // without jitter the seed changes nothing in a fixed scene...
  EXPECT_EQ(p0, p1);  // ...nor the flight here
  EXPECT_NE(a0, a1);  // but the drawn scene is in the digest
  EXPECT_NE(a0, f0);
  EXPECT_EQ(digest(m, 1).first, a1);
}

TEST(World, ADrawWithAnotherSwarmSizeIsRefused) {
  const SceneDraw two = [](std::uint64_t) {
    Scene s = lane(0);
    s.starts.push_back({0.0, 3.0, 3.0});
    return s;
  };
  const Model m = compile(EngineConfig{}, lane(0), false, true, two);
  EXPECT_THROW(make_data(m, 0), ConfigError);
}

}  // namespace
}  // namespace swarmsim::engine
