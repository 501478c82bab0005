// Rendering only what the detector reads (Model::gray_drones_only): over many random frames of
// both scenes and every projection, the drone pixels, the components, the detections (with the
// noise models on) and the depth frames are bit-identical to the whole frame's.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "engine/detector.hpp"
#include "engine/render.hpp"
#include "engine/rng.hpp"
#include "engine/step.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::engine {
namespace {

// The cameras the detector may read: the default experiments' panorama, the paper's pinhole, a
// wide cylindrical view whose sides look backwards, and a wrapping cylindrical panorama.
std::vector<std::pair<CameraConfig, std::string>> cameras() {
  return {
      {{.width = 720, .height = 360, .hfov_deg = 360.0, .projection = Projection::kEquirectangular}, "equirect360"},
      {{.width = 360, .height = 270, .hfov_deg = 90.0}, "pinhole90"},
      {{.width = 480, .height = 160, .hfov_deg = 240.0, .projection = Projection::kCylindrical}, "cylinder240"},
      {{.width = 480, .height = 120, .hfov_deg = 360.0, .projection = Projection::kCylindrical}, "cylinder360"},
  };
}

struct Case {
  std::string scene;   // scenes/<scene>.yaml
  CameraConfig gray;   // the camera the detector reads
  std::string label;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.label; }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* scene : {"street", "forest"})
    for (const auto& [cam, name] : cameras()) out.push_back({scene, cam, std::string(scene) + "_" + name});
  return out;
}

class Footprint : public ::testing::TestWithParam<Case> {};
INSTANTIATE_TEST_SUITE_P(Render, Footprint, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.label; });

class FootprintBound : public ::testing::TestWithParam<std::pair<CameraConfig, std::string>> {};
INSTANTIATE_TEST_SUITE_P(Render, FootprintBound, ::testing::ValuesIn(cameras()),
                         [](const auto& info) { return info.param.second; });

// Frame f: the swarm somewhere along the scene, in a cluster of a random spread (so drones are
// near, far, above, below, behind and occluding one another), random yaw and some tilt.
void random_frame(const Model& m, Data& d, int f) {
  const RngKey key{static_cast<std::uint64_t>(f), 0, 0, Stream::kUser};
  std::uint64_t draw = 0;
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * uniform(key, draw++); };
  Vec3 centre = Vec3::Zero();
  for (const auto& s : m.scene.starts) centre += to_vec(s);
  centre /= static_cast<double>(m.scene.starts.size());
  centre += Vec3(u(-15, 15), u(-5, 40), 0);
  centre.z() = u(1.0, 8.0);
  const double spread = std::array{1.0, 2.5, 6.0, 15.0}[f % 4];
  for (int j = 0; j < d.n; ++j) {
    d.pos[j] = centre + Vec3(u(-spread, spread), u(-spread, spread), u(-spread, spread) / 2);
    d.pos[j].z() = std::max(d.pos[j].z(), 0.3);
    d.att[j] = Quat(Eigen::AngleAxisd(u(-M_PI, M_PI), Vec3::UnitZ()) *
                    Eigen::AngleAxisd(u(-0.3, 0.3), Vec3::UnitY()) * Eigen::AngleAxisd(u(-0.3, 0.3), Vec3::UnitX()));
  }
  d.step = f;  // the noise models draw per step
  move_drones(m, d);
}

TEST_P(Footprint, DetectionsAreBitIdenticalToTheWholeFrame) {
  EngineConfig cfg;
  cfg.sensors.render = RenderMode::kAlways;
  cfg.sensors.gray = GetParam().gray;
  cfg.sensors.depth = {.width = 64, .height = 64, .hfov_deg = 90.0};
  cfg.sensors.detection_dropout = 0.1;
  cfg.sensors.box_jitter = 0.01;
  cfg.sensors.depth_noise = 0.01;
  cfg.sensors.max_detections = 8;
  const Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/" + GetParam().scene + ".yaml");
  const Model whole = compile(cfg, scene, true, /*gray_read=*/true);
  const Model drones = compile(cfg, scene, true, /*gray_read=*/false);
  ASSERT_FALSE(whole.gray_drones_only);
  ASSERT_TRUE(drones.gray_drones_only);
  Data a = make_data(whole, 9), b = make_data(drones, 9);
  const int W = cfg.sensors.gray.width, H = cfg.sensors.gray.height;
  const std::uint8_t drone = render_drone_gray(*whole.world->render);
  const bool wraps = cfg.sensors.gray.wraps();
  int frames_with_drones = 0, boxes = 0, seam_boxes = 0;
  std::uint64_t whole_rays = 0, drone_rays = 0;
  constexpr int kFrames = 40;
  for (int f = 0; f < kFrames; ++f) {
    random_frame(whole, a, f);
    random_frame(drones, b, f);
    for (int i = 0; i < a.n; ++i) {
      const std::uint64_t ra = rays_cast(a), rb = rays_cast(b);
      render_agent(whole, a, i);
      render_agent(drones, b, i);
      whole_rays += rays_cast(a) - ra, drone_rays += rays_cast(b) - rb;
      detect_agent(whole, a, i);
      detect_agent(drones, b, i);
      const auto ga = gray_of(whole, std::as_const(a), i), gb = gray_of(drones, std::as_const(b), i);
      int differ = 0, drone_px = 0;
      for (std::size_t p = 0; p < ga.size(); ++p) {
        differ += (ga[p] == drone) != (gb[p] == drone);
        drone_px += ga[p] == drone;
      }
      ASSERT_EQ(differ, 0) << "frame " << f << " agent " << i << ": drone pixels differ";
      const auto ca = find_components(ga.data(), W, H, drone, cfg.sensors.min_box_pixels, wraps);
      const auto cb = find_components(gb.data(), W, H, drone, cfg.sensors.min_box_pixels, wraps);
      ASSERT_EQ(ca.size(), cb.size());
      for (std::size_t k = 0; k < ca.size(); ++k) {
        EXPECT_EQ(std::memcmp(&ca[k], &cb[k], sizeof(PixelBox)), 0) << "frame " << f << " agent " << i;
        seam_boxes += ca[k].x1 >= W;
      }
      ASSERT_EQ(a.detection_count[i], b.detection_count[i]);
      const auto da = detection_slots(whole, a, i), db = detection_slots(drones, b, i);
      EXPECT_EQ(std::memcmp(da.data(), db.data(), da.size_bytes()), 0) << "frame " << f << " agent " << i;
      const auto za = depth_of(whole, std::as_const(a), i), zb = depth_of(drones, std::as_const(b), i);
      EXPECT_EQ(std::memcmp(za.data(), zb.data(), za.size_bytes()), 0) << "frame " << f << " agent " << i;
      frames_with_drones += drone_px > 0;
      boxes += static_cast<int>(ca.size());
    }
  }
  RecordProperty("frames_with_drones", frames_with_drones);
  RecordProperty("boxes", boxes);
  RecordProperty("seam_boxes", seam_boxes);
  RecordProperty("ray_permille", static_cast<int>(1000 * drone_rays / whole_rays));
  // The frames must exercise what they claim to: many drones seen, panoramas across the seam.
  EXPECT_GT(frames_with_drones, kFrames * a.n / 4);
  EXPECT_GT(boxes, kFrames);
  if (wraps) {
    EXPECT_GT(seam_boxes, 0);
  }
  EXPECT_LT(drone_rays, whole_rays / 4);
}

// The rectangles the footprint casts are conservative against the true geometry: in a world of
// drones only (a ground plane cannot hide a drone above it), every pixel whose ray, in double,
// meets a drone's sphere shrunk by 0.1 % beyond tnear shows that drone.
TEST_P(FootprintBound, EveryPixelWhoseRayMeetsASphereShowsADrone) {
  EngineConfig cfg;
  cfg.sensors.render = RenderMode::kAlways;
  cfg.sensors.gray = GetParam().first;
  cfg.sensors.depth = {.width = 8, .height = 8, .hfov_deg = 90.0};
  Scene scene;
  scene.name = "drones";
  for (int j = 0; j < 5; ++j) scene.starts.push_back({0.0, 2.0 * j, 5.0});
  scene.waypoints.push_back({100.0, 0.0, 5.0});
  const Model m = compile(cfg, scene, true, /*gray_read=*/false);
  ASSERT_TRUE(m.gray_drones_only);
  Data d = make_data(m, 1);
  const std::uint8_t drone = render_drone_gray(*m.world->render);
  const double r = 0.999 * cfg.quad.r_body;
  const int W = cfg.sensors.gray.width, H = cfg.sensors.gray.height;
  long checked = 0;
  for (int f = 0; f < 12; ++f) {
    random_frame(m, d, f);
    for (int j = 0; j < d.n; ++j) d.pos[j].z() = std::max(d.pos[j].z(), 0.3 + cfg.quad.r_body);
    move_drones(m, d);
    for (int i = 0; i < d.n; ++i) {
      render_gray(m, d, i);
      const CameraRays c = gray_camera(m, d, i);
      const Vec3 org(c.org[0], c.org[1], c.org[2]), fwd(c.fwd[0], c.fwd[1], c.fwd[2]),
          right(c.right[0], c.right[1], c.right[2]), up(c.up[0], c.up[1], c.up[2]);
      const auto gray = gray_of(m, std::as_const(d), i);
      for (int py = 0; py < H; ++py)
        for (int px = 0; px < W; ++px) {
          const double sc = c.row_scale(py);
          const Vec3 dir = sc * c.col_fwd(px) * fwd + sc * c.col_right(px) * right + c.row_up(py) * up;
          bool meets = false;
          for (int j = 0; j < d.n && !meets; ++j) {
            if (j == i) continue;
            const Vec3 oc = org - d.pos[j];
            const double a = dir.squaredNorm(), b = oc.dot(dir), q = b * b - a * (oc.squaredNorm() - r * r);
            meets = q >= 0 && (-b + std::sqrt(q)) / a > 1.001 * c.tnear;
          }
          if (!meets) continue;
          ++checked;
          ASSERT_EQ(gray[static_cast<std::size_t>(py) * W + px], drone)
              << "frame " << f << " agent " << i << " pixel " << px << "," << py;
        }
    }
  }
  RecordProperty("sphere_pixels", static_cast<int>(checked));
  EXPECT_GT(checked, 1000);
}

// The engine's own choice: frames read only through the detector get footprints, a gray reader
// or sensors.gray_frame: full gets whole frames, and a model without frames neither.
TEST(Footprint, ModeFollowsReadersAndTheKey) {
  EngineConfig cfg;
  const Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/street.yaml");
  EXPECT_TRUE(compile(cfg, scene, true, false).gray_drones_only);
  EXPECT_FALSE(compile(cfg, scene, true, true).gray_drones_only);
  EXPECT_FALSE(compile(cfg, scene, false, false).gray_drones_only);
  cfg.sensors.gray_frame = GrayFrame::kFull;
  EXPECT_FALSE(compile(cfg, scene, true, false).gray_drones_only);
}

}  // namespace
}  // namespace swarmsim::engine
