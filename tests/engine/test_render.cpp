#include <gtest/gtest.h>

#include <algorithm>

#include <utility>
#include <omp.h>

#include <cmath>
#include <vector>

#include "engine/detector.hpp"
#include "engine/digest.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "engine/step.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::engine {
namespace {

// A scene with `n` drones in a row at 5 m altitude and small frames (tests stay fast).
EngineConfig small_config() {
  EngineConfig cfg;
  cfg.sensors.render = RenderMode::kAlways;
  cfg.sensors.gray = {.width = 320, .height = 240, .hfov_deg = 90.0};
  cfg.sensors.depth = {.width = 96, .height = 96, .hfov_deg = 90.0};
  cfg.sim.start_jitter = 0.0;
  return cfg;
}

Scene row_scene(int n) {
  Scene s;
  s.name = "test";
  for (int j = 0; j < n; ++j) s.starts.push_back({0.0, 3.0 * j, 5.0});
  s.waypoints.push_back({100.0, 0.0, 5.0});
  return s;
}

// Puts agent j at p looking along yaw (level) and refreshes the drone geometry.
void place(const Model& m, Data& d, int j, const Vec3& p, double yaw = 0.0) {
  d.pos[j] = p;
  d.heading[j] = yaw;
  d.att[j] = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  move_drones(m, d);
}

Vec3 ray_dir(const CameraRays& c, int px, int py) {
  const double s = c.row_scale(py), a = s * c.col_fwd(px), b = s * c.col_right(px), v = c.row_up(py);
  return a * Vec3(c.fwd[0], c.fwd[1], c.fwd[2]) + b * Vec3(c.right[0], c.right[1], c.right[2]) +
         v * Vec3(c.up[0], c.up[1], c.up[2]);
}

// p in the camera's frame: (along right, along up, along fwd), metres from the camera centre.
Vec3 in_camera(const CameraRays& c, const Vec3& p) {
  const Vec3 rel = p - Vec3(c.org[0], c.org[1], c.org[2]);
  return {rel.dot(Vec3(c.right[0], c.right[1], c.right[2])), rel.dot(Vec3(c.up[0], c.up[1], c.up[2])),
          rel.dot(Vec3(c.fwd[0], c.fwd[1], c.fwd[2]))};
}

class RenderProjection : public ::testing::TestWithParam<CameraConfig> {};

// The pinhole depth camera, a 240 deg cylindrical one whose side columns look backwards, and a
// full-sphere equirectangular one whose bottom rows look straight down.
INSTANTIATE_TEST_SUITE_P(Render, RenderProjection,
                         ::testing::Values(CameraConfig{.width = 96, .height = 96, .hfov_deg = 90.0},
                                           CameraConfig{.width = 192, .height = 96, .hfov_deg = 240.0,
                                                        .projection = Projection::kCylindrical},
                                           CameraConfig{.width = 384, .height = 192, .hfov_deg = 360.0,
                                                        .projection = Projection::kEquirectangular}),
                         [](const auto& info) { return std::string(name_of(info.param.projection)); });

TEST_P(RenderProjection, DepthMatchesRayPlane) {
  EngineConfig cfg = small_config();
  cfg.sensors.depth = GetParam();
  cfg.sensors.mount_pitch_deg = 30.0;  // looks down at the ground
  Scene scene = row_scene(1);
  const Model m = compile(cfg, scene, true);
  Data d = make_data(m, 1);
  place(m, d, 0, {0.0, 0.0, 5.0}, 0.3);
  render_agent(m, d, 0);
  const CameraRays c = depth_camera(m, d, 0);
  const float* depth = depth_of(m, std::as_const(d), 0).data();
  int hits = 0, misses = 0;
  for (int py = 0; py < c.height; ++py) {
    for (int px = 0; px < c.width; ++px) {
      const Vec3 dir = ray_dir(c, px, py);
      const double t = dir.z() < 0 ? -double(c.org[2]) / dir.z() : 1e30;  // in units of dir
      const double expect = std::min(t, cfg.sensors.max_range);
      ASSERT_NEAR(depth[py * c.width + px], expect, 1e-3 * std::max(1.0, expect)) << px << "," << py;
      (t < cfg.sensors.max_range ? hits : misses)++;
    }
  }
  EXPECT_GT(hits, 1000);   // both cases occur in the frame
  EXPECT_GT(misses, 100);
}

// Ray against the infinite vertical cylinder (x - cx)^2 + (y - cy)^2 = r^2; t along `dir`.
double ray_cylinder(const Vec3& o, const Vec3& dir, double cx, double cy, double r, double* impact) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double a = dir.x() * dir.x() + dir.y() * dir.y();
  const double b = 2 * (ox * dir.x() + oy * dir.y());
  const double c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return -1;
  *impact = std::sqrt(std::max(0.0, c + r * r - b * b / (4 * a)));  // distance of the line to the axis
  return (-b - std::sqrt(disc)) / (2 * a);
}

TEST_P(RenderProjection, DepthMatchesRayCylinderWithinOneCentimetreAt20m) {
  EngineConfig cfg = small_config();
  cfg.sensors.depth = GetParam();
  cfg.sensors.max_range = 30.0;
  Scene scene = row_scene(1);
  scene.ground = false;
  scene.cylinders.push_back({19.0, 0.5, 1.0, 10.0, 1});  // front surface about 18 m away
  scene.cylinders.push_back({6.0, -4.0, 0.7, 10.0, 1});
  const Model m = compile(cfg, scene, true);
  Data d = make_data(m, 1);
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  const CameraRays c = depth_camera(m, d, 0);
  const float* depth = depth_of(m, std::as_const(d), 0).data();
  int checked = 0;
  double worst = 0;
  for (int py = 0; py < c.height; ++py) {
    for (int px = 0; px < c.width; ++px) {
      const Vec3 o(c.org[0], c.org[1], c.org[2]), dir = ray_dir(c, px, py);
      for (const auto& cyl : scene.cylinders) {
        double impact = 0;
        const double t = ray_cylinder(o, dir, cyl.x, cyl.y, cyl.radius, &impact);
        const double z = o.z() + t * dir.z();
        // Away from the silhouette (grazing rays) and the caps.
        if (t <= 0 || impact > 0.8 * cyl.radius || z < 0.5 || z > 9.5) continue;
        const double err = std::abs(depth[py * c.width + px] - t) * dir.norm();  // metres along the ray
        worst = std::max(worst, err);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
  RecordProperty("worst_error_um", static_cast<int>(worst * 1e6));
  EXPECT_LT(worst, 0.01);
}

TEST(Render, DroneInFrontAppearsAtItsProjectionAndIsDetected) {
  const EngineConfig cfg = small_config();
  const Model m = compile(cfg, row_scene(2), true);
  Data d = make_data(m, 1);
  d.pos[1] = {8.0, 1.0, 5.5};
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  detect_agent(m, d, 0);
  const CameraRays c = gray_camera(m, d, 0);
  const Vec3 q = in_camera(c, d.pos[1]);
  const double u = q.x() / q.z(), v = q.y() / q.z();
  const double px = (u + c.half_width) / c.du, py = (c.half_height - v) / c.dv;  // continuous pixel coords
  const int W = c.width, H = c.height;
  const std::uint8_t drone = static_cast<std::uint8_t>(std::lround(m.scene.albedo[kDroneMaterial] * 255));
  EXPECT_EQ(d.gray[static_cast<int>(py) * W + static_cast<int>(px)], drone);
  ASSERT_EQ(d.detection_count[0], 1);
  const float* box = d.detections.data();
  EXPECT_NEAR(box[0] * W, px, 1.0);
  EXPECT_NEAR(box[1] * H, py, 1.0);
  const double diameter_px = 2 * m.cfg.quad.r_body / q.z() / c.du;
  EXPECT_NEAR(box[2] * W, diameter_px, 2.0);
  EXPECT_NEAR(box[3] * H, diameter_px, 2.0);

  std::vector<int> ids;
  render_drone_ids(m, d, 0, ids);
  std::vector<NormBox> truth;
  for (const auto& b : id_boxes(ids, W, H)) {
    NormBox n;
    normalise_box(b, W, H, n.data());
    truth.push_back(n);
  }
  ASSERT_EQ(truth.size(), 1u);
  const DetectionScore s = score_detections(box, 1, truth);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_GT(box_iou({box[0], box[1], box[2], box[3]}, truth[0]), 0.99);
}

// A drone beside the camera (bearing 90 deg, outside any pinhole) in a 240 deg cylindrical view:
// its centre lies at the column of its azimuth and the row of its elevation tangent, its box
// spans 2 asin(r / rho) in azimuth and 2 r / rho in v.
TEST(Render, CylindricalCameraSeesADroneBesideItAtItsAzimuth) {
  EngineConfig cfg = small_config();
  cfg.sensors.gray = {.width = 480, .height = 240, .hfov_deg = 240.0, .projection = Projection::kCylindrical};
  const Model m = compile(cfg, row_scene(2), true);
  Data d = make_data(m, 1);
  d.pos[1] = {0.1, 3.0, 5.6};  // left of the camera, which looks along +x
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  detect_agent(m, d, 0);
  const CameraRays c = gray_camera(m, d, 0);
  const Vec3 q = in_camera(c, d.pos[1]);
  const double rho = std::hypot(q.x(), q.z()), az = std::atan2(q.x(), q.z());
  ASSERT_NEAR(az, -M_PI / 2, 0.05);
  const double px = (az + c.half_width) / c.du, py = (c.half_height - q.y() / rho) / c.dv;
  const int W = c.width, H = c.height;
  ASSERT_EQ(d.detection_count[0], 1);
  const float* box = d.detections.data();
  EXPECT_NEAR(box[0] * W, px, 1.0);
  EXPECT_NEAR(box[1] * H, py, 1.0);
  const double r = m.cfg.quad.r_body;
  EXPECT_NEAR(box[2] * W, 2 * std::asin(r / rho) / c.du, 2.0);
  EXPECT_NEAR(box[3] * H, 2 * r / rho / c.dv, 2.0);
  EXPECT_FALSE(in_fov(m, d, 0, 1));  // N_i(t) keeps its own sector (fov.omega_deg)
}

// 360 deg: a drone right behind straddles the seam at +-180 deg and shows at both edges; the
// detector joins the two halves into one box centred on the seam, as wide as the drone.
TEST(Render, PanoramaWrapsADroneBehindAroundTheSeam) {
  EngineConfig cfg = small_config();
  cfg.sensors.gray = {.width = 360, .height = 120, .hfov_deg = 360.0, .projection = Projection::kCylindrical};
  const Model m = compile(cfg, row_scene(2), true);
  Data d = make_data(m, 1);
  d.pos[1] = {-3.0, 0.0, 5.0};
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  detect_agent(m, d, 0);
  std::vector<int> ids;
  render_drone_ids(m, d, 0, ids);
  const int W = cfg.sensors.gray.width, H = cfg.sensors.gray.height, mid = W * (H / 2);
  EXPECT_EQ(ids[mid], 1);          // leftmost column of the middle row
  EXPECT_EQ(ids[mid + W - 1], 1);  // rightmost
  ASSERT_EQ(d.detection_count[0], 1);
  const float* box = d.detections.data();
  ASSERT_GE(box[0], 0.0f);
  ASSERT_LT(box[0], 1.0f);  // the centre wraps too
  const double seam_px = std::min(double(box[0]), 1.0 - box[0]) * W;
  EXPECT_LT(seam_px, 1.0);
  const CameraRays c = gray_camera(m, d, 0);
  EXPECT_NEAR(box[2] * W, 2 * std::asin(m.cfg.quad.r_body / 3.0) / c.du, 2.0);

  const auto truth = id_boxes(ids, W, H, cfg.sensors.gray.wraps());
  ASSERT_EQ(truth.size(), 1u);
  NormBox t;
  normalise_box(truth[0], W, H, t.data());
  EXPECT_GT(box_iou({box[0], box[1], box[2], box[3]}, t), 0.99);
  EXPECT_LT(t[0], 1.0f);
  EXPECT_LT(t[2], 0.1f);  // not the whole width
}

// A drone 0.82 m below the camera and 0.3 m ahead (elevation -70 deg): the cylindrical panorama's
// rows end at +-46 deg and miss it; the equirectangular one shows it at its elevation, its box
// 2 asin(r / d) tall and, like the sphere's silhouette, 2 asin(r / rho) wide in azimuth.
TEST(Render, EquirectangularPanoramaSeesADroneStraightBelow) {
  EngineConfig cfg = small_config();
  for (const CameraConfig& gray : {CameraConfig{.width = 360, .height = 120, .hfov_deg = 360.0, .projection = Projection::kCylindrical},
                                   CameraConfig{.width = 360, .height = 180, .hfov_deg = 360.0, .projection = Projection::kEquirectangular}}) {
    cfg.sensors.gray = gray;
    const Model m = compile(cfg, row_scene(2), true);
    Data d = make_data(m, 1);
    d.pos[1] = {0.4, 0.0, 4.18};  // the camera sits 0.1 m ahead of the body centre
    place(m, d, 0, {0.0, 0.0, 5.0});
    render_agent(m, d, 0);
    detect_agent(m, d, 0);
    if (gray.projection == Projection::kCylindrical) {
      EXPECT_EQ(d.detection_count[0], 0);
      continue;
    }
    ASSERT_EQ(d.detection_count[0], 1);
    const float* box = d.detections.data();
    const CameraRays c = gray_camera(m, d, 0);
    const Vec3 q = in_camera(c, d.pos[1]);
    const double dist = q.norm(), rho = std::hypot(q.x(), q.z()), el = std::asin(q.y() / dist);
    const double r = cfg.quad.r_body;
    EXPECT_NEAR(el, -70 * M_PI / 180, 0.01);
    EXPECT_NEAR(box[0] * c.width, c.width / 2.0, 1.0);
    EXPECT_NEAR(box[1] * c.height, (c.half_height - el) / c.dv, 1.0);
    EXPECT_NEAR(box[2] * c.width, 2 * std::asin(r / rho) / c.du, 2.0);
    EXPECT_NEAR(box[3] * c.height, 2 * std::asin(r / dist) / c.dv, 2.0);
  }
}

TEST(Render, EquirectangularTallerThan180DegIsAConfigError) {
  EngineConfig cfg = small_config();
  cfg.sensors.gray = {.width = 360, .height = 181, .hfov_deg = 360.0, .projection = Projection::kEquirectangular};
  EXPECT_THROW(compile(cfg, row_scene(1), true), ConfigError);
}

TEST(Render, PinholeWiderThan170DegIsAConfigError) {
  EngineConfig cfg = small_config();
  cfg.sensors.gray.hfov_deg = 200;
  EXPECT_THROW(compile(cfg, row_scene(1), true), ConfigError);
  cfg.sensors.gray.projection = Projection::kCylindrical;
  EXPECT_NO_THROW(compile(cfg, row_scene(1), true));
}

TEST(Render, DroneBehindCylinderIsNeitherDetectedNorNeighbour) {
  const EngineConfig cfg = small_config();
  Scene scene = row_scene(4);
  scene.cylinders.push_back({5.0, 0.0, 1.0, 10.0, 1});
  const Model m = compile(cfg, scene, true);
  Data d = make_data(m, 1);
  d.pos[1] = {9.0, 0.0, 5.0};   // hidden behind the trunk
  d.pos[2] = {0.0, 6.0, 5.0};   // 90 deg off the line of sight, outside omega / 2 = 60 deg
  d.pos[3] = {6.0, 4.0, 5.0};   // in the open, inside the sector: the control case
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  detect_agent(m, d, 0);
  std::vector<int> ids;
  render_drone_ids(m, d, 0, ids);
  const auto seen = id_boxes(ids, cfg.sensors.gray.width, cfg.sensors.gray.height);
  ASSERT_EQ(seen.size(), 1u);  // only drone 3 has visible pixels
  EXPECT_EQ(d.detection_count[0], 1);
  EXPECT_FALSE(in_fov(m, d, 0, 1));
  EXPECT_FALSE(in_fov(m, d, 0, 2));
  EXPECT_TRUE(in_fov(m, d, 0, 3));
  neighbour_set(m, d);
  ASSERT_EQ(d.nb_offset[1] - d.nb_offset[0], 1);
  EXPECT_EQ(d.nb_index[d.nb_offset[0]], 3);
}

TEST(Render, DetectorSplitsComponentsAndSortsBySize) {
  const int W = 12, H = 6;
  std::vector<std::uint8_t> img(W * H, 10);
  auto fill = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) img[y * W + x] = 200;
  };
  fill(0, 0, 1, 1);    // 4 px
  fill(4, 1, 7, 4);    // 16 px
  fill(9, 5, 9, 5);    // 1 px, below min_pixels
  img[2 * W + 8] = 200;  // touches the big one: joins it (U-shapes merge through union-find)
  img[0 * W + 11] = 200, img[1 * W + 11] = 200, img[1 * W + 10] = 200, img[0 * W + 9] = 200,
  img[1 * W + 9] = 200;
  const auto comps = find_components(img.data(), W, H, 200, 2);
  ASSERT_EQ(comps.size(), 3u);
  EXPECT_EQ(comps[0].pixels, 17);
  EXPECT_EQ(comps[0].x1, 8);
  EXPECT_EQ(comps[1].pixels, 5);
  EXPECT_EQ(comps[2].pixels, 4);
  float n[4];
  normalise_box(comps[2], W, H, n);
  EXPECT_FLOAT_EQ(n[0], 1.0f / W);
  EXPECT_FLOAT_EQ(n[2], 2.0f / W);

  // As a panorama, the 4 px corner block and the 5 px block at the right edge are one drone.
  const auto wrapped = find_components(img.data(), W, H, 200, 2, true);
  ASSERT_EQ(wrapped.size(), 2u);
  EXPECT_EQ(wrapped[1].pixels, 9);
  EXPECT_EQ(wrapped[1].x0, 9);
  EXPECT_EQ(wrapped[1].x1, W + 1);
  normalise_box(wrapped[1], W, H, n);
  EXPECT_FLOAT_EQ(n[0], 23.0f / 24);  // centre of columns 9..13, mod 12
  EXPECT_FLOAT_EQ(n[2], 5.0f / W);
  EXPECT_NEAR(box_iou({n[0], n[1], n[2], n[3]}, {n[0] - 1.0f, n[1], n[2], n[3]}), 1.0, 1e-6);
}

TEST(Render, NoiseIsSeededAndDropoutRemovesBoxes) {
  EngineConfig cfg = small_config();
  cfg.sensors.depth_noise = 0.05;
  const Model clean_m = compile(small_config(), row_scene(2), true);
  const Model noisy_m = compile(cfg, row_scene(2), true);
  auto frame = [&](const Model& m, std::uint64_t seed) {
    Data d = make_data(m, seed);
    d.pos[1] = {8.0, 0.0, 5.0};
    place(m, d, 0, {0.0, 0.0, 5.0});
    render_agent(m, d, 0);
    detect_agent(m, d, 0);
    return d;
  };
  const Data a = frame(noisy_m, 7), b = frame(noisy_m, 7), c = frame(noisy_m, 8), clean = frame(clean_m, 7);
  EXPECT_TRUE(std::ranges::equal(a.depth, b.depth));
  EXPECT_FALSE(std::ranges::equal(a.depth, c.depth));
  EXPECT_FALSE(std::ranges::equal(a.depth, clean.depth));
  EXPECT_EQ(clean.detection_count[0], 1);
  cfg.sensors.depth_noise = 0.0;
  cfg.sensors.detection_dropout = 1.0;
  EXPECT_EQ(frame(compile(cfg, row_scene(2), true), 7).detection_count[0], 0);
}

// Agent 0 hovering at (0, 0, 5) and looking along +x with body rates `rate`, agent 1 8 m ahead
// moving at `vel`: agent 0's frame, rendered with the model's exposure, and its boxes.
Data blurred_frame(const Model& m, const Vec3& vel, const Vec3& rate) {
  Data d = make_data(m, 1);
  d.pos[1] = {8.0, 0.0, 5.0};
  d.vel[1] = vel;
  d.rate[0] = rate;
  place(m, d, 0, {0.0, 0.0, 5.0});
  render_agent(m, d, 0);
  detect_agent(m, d, 0);
  return d;
}

// The gray row just above the image centre: how many pixels are not sky, the first of them and
// one past the last.
struct RowSpan {
  long touched = 0, first = 0, end = 0;
};
RowSpan touched_span(const EngineConfig& cfg, const Data& d, const CameraRays& c) {
  const std::uint8_t sky = static_cast<std::uint8_t>(std::lround(cfg.sensors.sky * 255));
  const std::uint8_t* row = d.gray.data() + static_cast<std::size_t>(c.height / 2 - 1) * c.width;
  RowSpan s{0, c.width, 0};
  for (int x = 0; x < c.width; ++x)
    if (row[x] != sky) ++s.touched, s.first = std::min<long>(s.first, x), s.end = x + 1;
  return s;
}

// sensors.exposure: a drone D m ahead crossing the view at v m/s smears over v T f / D pixels
// (f in px per unit of the tangent plane): the row through it is touched over diameter + smear
// pixels and wholly drone-gray, what the detector boxes, over diameter - smear.
TEST(Render, MotionBlurSmearsACrossingDroneOverTheDistanceItMovesDuringTheExposure) {
  EngineConfig cfg = small_config();
  cfg.sensors.exposure = 0.05;
  cfg.sensors.blur_samples = 64;
  const Model m = compile(cfg, row_scene(2), true);
  for (const double speed : {0.0, 5.0, 8.0}) {
    const Data d = blurred_frame(m, {0.0, speed, 0.0}, Vec3::Zero());  // drone 1 to the camera's left
    const CameraRays c = gray_camera(m, d, 0);
    const double depth = in_camera(c, d.pos[1]).z(), f = 1.0 / c.du;
    const double diameter = 2 * m.cfg.quad.r_body * f / depth, smear = speed * cfg.sensors.exposure * f / depth;
    const std::uint8_t drone = static_cast<std::uint8_t>(std::lround(m.scene.albedo[kDroneMaterial] * 255));
    const std::uint8_t* row = d.gray.data() + static_cast<std::size_t>(c.height / 2 - 1) * c.width;
    const RowSpan span = touched_span(cfg, d, c);
    EXPECT_NEAR(span.touched, diameter + smear, 1.5) << "speed " << speed;
    EXPECT_NEAR(std::count(row, row + c.width, drone), diameter - smear, 1.5) << "speed " << speed;
    ASSERT_EQ(d.detection_count[0], 1) << "speed " << speed;
    EXPECT_NEAR(d.detections[2] * c.width, diameter - smear, 1.5) << "speed " << speed;
    // The smear trails the drone: its earlier positions are to the right (-y).
    const double centre_px = c.width / 2.0 - d.pos[1].y() * f / depth;
    EXPECT_NEAR(span.first, centre_px - diameter / 2, 1.5) << "speed " << speed;
  }
}

// The camera's own turn smears too: a hovering camera yawing at w rad/s sees a still drone D m
// ahead smeared over f tan(w T) pixels (the drone starts centred; earlier instants looked to
// the right of it, so it smears to the left of the centre).
TEST(Render, MotionBlurSmearsTheViewOfACameraThatTurns) {
  EngineConfig cfg = small_config();
  cfg.sensors.exposure = 0.05;
  cfg.sensors.blur_samples = 64;
  const Model m = compile(cfg, row_scene(2), true);
  for (const double yaw_rate : {0.0, 1.0, 2.0}) {
    const Data d = blurred_frame(m, Vec3::Zero(), {0.0, 0.0, yaw_rate});  // body rates: turning left
    const CameraRays c = gray_camera(m, d, 0);
    const double depth = in_camera(c, d.pos[1]).z(), f = 1.0 / c.du;
    const double diameter = 2 * m.cfg.quad.r_body * f / depth, smear = f * std::tan(yaw_rate * cfg.sensors.exposure);
    const RowSpan span = touched_span(cfg, d, c);
    EXPECT_NEAR(span.touched, diameter + smear, 1.5) << "yaw rate " << yaw_rate;
    EXPECT_NEAR(span.end, c.width / 2.0 + diameter / 2, 1.5) << "yaw rate " << yaw_rate;  // the right edge stays
  }
}

TEST(Render, IsaIsPinnedAndNamed) {
  const Model m = compile(small_config(), row_scene(1), true);
  const std::string isa = render_isa(*m.world->render);
  EXPECT_TRUE(isa == "avx512" || isa == "avx2" || isa == "sse4.2") << isa;
  EngineConfig cfg = small_config();
  cfg.sensors.isa = Isa::kSse42;
  const Model m4 = compile(cfg, row_scene(1), true);
  EXPECT_EQ(render_isa(*m4.world->render), "sse4.2");
  EXPECT_EQ(render_packet_width(*m4.world->render), 4);
}

// Frames of a few ticks of the forest, hashed; the swarm flies towards its first waypoint.
std::string forest_frame_digest(int threads, Isa isa = Isa::kAuto) {
  EngineConfig cfg = small_config();
  cfg.sensors.isa = isa;
  const Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
  const Model m = compile(cfg, scene, true);
  Batch batch(m, 3, 2);
  Digest digest;
  const ActFn act = [&](std::span<Data* const> l) {
    for (Data* d : l)
      for (int i = 0; i < d->n; ++i) d->action[i] = 2.0 * reference_direction(m, *d, i);
  };
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  for (int t = 0; t < 4; ++t) {
    for (const Data* d : tick(m, batch, act)) {
      digest.update(d->gray);
      digest.update(d->depth);
      digest.update(d->detections);
      digest.update(d->detection_count);
    }
  }
  omp_set_num_threads(saved);
  return digest.hex();
}

TEST(Render, FrameDigestsRepeatAcrossRunsAndThreads) {
  const std::string one = forest_frame_digest(1);
  EXPECT_EQ(one, forest_frame_digest(1));
  EXPECT_EQ(one, forest_frame_digest(2));
}

}  // namespace
}  // namespace swarmsim::engine

namespace swarmsim::engine {
namespace {

// Detector against ground truth on the forest at the default camera sizes: the formation flies
// towards its first target for 3 s; every agent's frame of every tick is scored.
TEST(Render, DetectorPrecisionAndRecallOnForest) {
  EngineConfig cfg;
  cfg.sensors.render = RenderMode::kAlways;
  const Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
  const Model m = compile(cfg, scene, true);
  Data d = make_data(m, 5);
  Data* live[] = {&d};
  const ActFn act = [&](std::span<Data* const> l) {
    for (Data* e : l)
      for (int i = 0; i < e->n; ++i) e->action[i] = 2.0 * reference_direction(m, *e, i);
  };
  const int W = cfg.sensors.gray.width, H = cfg.sensors.gray.height, K = cfg.sensors.max_detections;
  DetectionScore total;
  std::vector<int> ids;
  for (int t = 0; t < 20; ++t) {
    observe(m, d);  // score before advance() moves the cameras away from the frames' poses
    for (int i = 0; i < d.n && t % 4 == 0; ++i) {
      render_drone_ids(m, d, i, ids);
      std::vector<NormBox> truth;
      for (const auto& b : id_boxes(ids, W, H)) {
        NormBox n;
        normalise_box(b, W, H, n.data());
        truth.push_back(n);
      }
      total += score_detections(d.detections.data() + i * K * 4, d.detection_count[i], truth);
    }
    act(live);
    advance(m, d);
  }
  RecordProperty("truths", total.truths);
  RecordProperty("precision_permille", static_cast<int>(1000 * total.precision()));
  RecordProperty("recall_permille", static_cast<int>(1000 * total.recall()));
  EXPECT_GT(total.truths, 10);
  EXPECT_GE(total.precision(), 0.95);
  EXPECT_GE(total.recall(), 0.8);
}

}  // namespace
}  // namespace swarmsim::engine
