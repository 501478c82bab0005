// How the student reads a detector box (BoxFeatures): as the detector gives it, or as the
// direction of the ray through its centre, the renderer's own ray (engine::CameraRays); and
// the mirrored agent-step training augments with (mirror_observation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/config_io.hpp"
#include "engine/detector.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "policies/nn/sample.hpp"

namespace swarmsim::policies {
namespace {

StudentConfig bearing_config() {
  StudentConfig c;
  c.det_features = DetFeatures::kBearing;
  return c;
}

// The camera-frame (forward, right, up) unit ray of pixel (px, py), built as the renderer does.
engine::Vec3 renderer_ray(const engine::CameraConfig& c, int px, int py) {
  engine::CameraRays r;
  r.width = c.width;
  r.height = c.height;
  r.equirectangular = c.projection == engine::Projection::kEquirectangular;
  r.cylindrical = c.projection != engine::Projection::kPinhole;
  r.half_width = float(c.half_width());
  r.half_height = r.half_width * float(c.height) / float(c.width);
  r.du = 2 * r.half_width / float(c.width);
  r.dv = 2 * r.half_height / float(c.height);
  const engine::Vec3 ray(r.col_fwd(px) * r.row_scale(py), r.col_right(px) * r.row_scale(py), r.row_up(py));
  return ray.normalized();
}

TEST(BoxFeatures, BoxPassesTheDetectorNumbersThrough) {
  const BoxFeatures f;
  const float box[4] = {0.25f, 0.5f, 0.125f, 0.0625f};
  float out[5] = {};
  f.encode(box, out);
  EXPECT_EQ(f.size(), 4);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out[k], box[k]);
}

TEST(BoxFeatures, BearingIsTheRendererRayThroughTheBoxCentre) {
  for (const engine::CameraConfig& cam : {engine::CameraConfig{.width = 224, .height = 160, .hfov_deg = 90.0, .projection = engine::Projection::kPinhole},
                                         engine::CameraConfig{.width = 480, .height = 160, .hfov_deg = 240.0, .projection = engine::Projection::kCylindrical},
                                         engine::CameraConfig{.width = 720, .height = 360, .hfov_deg = 360.0, .projection = engine::Projection::kEquirectangular}}) {
    const BoxFeatures f(bearing_config(), &cam);
    ASSERT_EQ(f.size(), 5);
    for (const auto& [px, py] : {std::pair{0, 0}, {cam.width / 2, cam.height / 2}, {cam.width - 1, 17},
                                {cam.width / 3, cam.height - 1}}) {
      const float box[4] = {(px + 0.5f) / cam.width, (py + 0.5f) / cam.height, 0.1f, 0.05f};
      float out[5];
      f.encode(box, out);
      const engine::Vec3 want = renderer_ray(cam, px, py);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k], want[k], 1e-5) << engine::name_of(cam.projection) << " px " << px << " py " << py;
    }
  }
}

TEST(BoxFeatures, BearingExtentIsInImageUnitsOfAngle) {
  const engine::CameraConfig pano{.width = 720, .height = 360, .hfov_deg = 360.0, .projection = engine::Projection::kEquirectangular};
  const BoxFeatures f(bearing_config(), &pano);
  const float box[4] = {0.5f, 0.5f, 0.1f, 0.2f};
  float out[5];
  f.encode(box, out);
  EXPECT_NEAR(out[3], 0.1 * 2 * M_PI, 1e-5);  // rad of azimuth
  EXPECT_NEAR(out[4], 0.2 * M_PI, 1e-5);      // rad of elevation
  EXPECT_NEAR(out[0], 1.0, 1e-6);             // straight ahead
}

// A drone right behind sits at x = 0 or x = 1 of the panorama: as a box its x jumps by 1 when it
// drifts across the seam, as a bearing nothing does.
TEST(BoxFeatures, BearingIsContinuousAcrossThePanoramaSeam) {
  const engine::CameraConfig pano{.width = 720, .height = 360, .hfov_deg = 360.0, .projection = engine::Projection::kEquirectangular};
  const BoxFeatures f(bearing_config(), &pano);
  const float left[4] = {0.001f, 0.5f, 0.05f, 0.05f}, right[4] = {0.999f, 0.5f, 0.05f, 0.05f};
  float a[5], b[5];
  f.encode(left, a);
  f.encode(right, b);
  EXPECT_NEAR(a[0], -1.0, 1e-4);  // behind
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(a[k], b[k], 0.02) << k;  // 0.72 deg apart, not 359
}

TEST(BoxFeatures, BearingNeedsTheCamera) {
  EXPECT_THROW(BoxFeatures(bearing_config(), nullptr), engine::ConfigError);
  EXPECT_NO_THROW(BoxFeatures(StudentConfig{}, nullptr));
}

TEST(MirrorObservation, TwiceIsTheIdentity) {
  const int count = 2, h = 2, w = 3;
  const float boxes[count * engine::kBoxSize] = {0.1f, 0.4f, 0.05f, 0.06f, 0.97f, 0.5f, 0.2f, 0.1f};
  const float depth[h * w] = {1, 2, 3, 4, 5, 6};
  float imu[engine::kImuSize];
  for (int k = 0; k < engine::kImuSize; ++k) imu[k] = float(k + 1);
  float b1[count * engine::kBoxSize], d1[h * w], i1[engine::kImuSize];
  float b2[count * engine::kBoxSize], d2[h * w], i2[engine::kImuSize];
  mirror_observation(boxes, count, depth, h, w, imu, engine::kImuSize, b1, d1, i1);
  EXPECT_FLOAT_EQ(b1[0], 0.9f);
  EXPECT_FLOAT_EQ(b1[1], 0.4f);
  EXPECT_EQ(std::vector<float>(d1, d1 + h * w), (std::vector<float>{3, 2, 1, 6, 5, 4}));
  EXPECT_EQ(i1[1], -2.0f);   // v_y
  EXPECT_EQ(i1[6], 7.0f);    // R_xx
  EXPECT_EQ(i1[7], -8.0f);   // R_xy
  EXPECT_EQ(i1[10], 11.0f);  // R_yy
  mirror_observation(b1, count, d1, h, w, i1, engine::kImuSize, b2, d2, i2);
  for (int k = 0; k < count * engine::kBoxSize; ++k) EXPECT_FLOAT_EQ(b2[k], boxes[k]);
  for (int k = 0; k < h * w; ++k) EXPECT_EQ(d2[k], depth[k]);
  for (int k = 0; k < engine::kImuSize; ++k) EXPECT_EQ(i2[k], imu[k]);
}

// The altitude after the IMU vector (student.altitude_input) is the same in the mirrored world.
TEST(MirrorObservation, KeepsTheAltitude) {
  const int I = engine::kImuSize + 1;
  const float depth[2] = {1, 2};
  float imu[I], out[I], d[2];
  for (int k = 0; k < I; ++k) imu[k] = float(k + 1);
  mirror_observation(nullptr, 0, depth, 1, 2, imu, I, nullptr, d, out);
  EXPECT_EQ(out[1], -2.0f);  // v_y
  EXPECT_EQ(out[engine::kImuSize], imu[engine::kImuSize]);
}

// Two trees, two neighbours (one behind, across the panorama's seam) and a tilted drone, then
// the same world with every y negated: the mirrored drone's frames, boxes and IMU vector are
// mirror_observation of the original's, as the experiments' cameras render them.
TEST(MirrorObservation, IsWhatTheDroneSeesInTheMirroredWorld) {
  engine::EngineConfig cfg;
  cfg.sensors.render = engine::RenderMode::kAlways;
  cfg.sensors.gray = {.width = 360, .height = 180, .hfov_deg = 360.0, .projection = engine::Projection::kEquirectangular};
  cfg.sensors.depth = {.width = 112, .height = 112, .hfov_deg = 90.0, .projection = engine::Projection::kPinhole};
  cfg.sensors.mount_pitch_deg = 10.0;
  cfg.sim.start_jitter = 0.0;
  StudentConfig student;
  student.depth_height = student.depth_width = 16;
  struct View {
    std::vector<float> boxes, depth, imu;
    int count = 0;
  };
  const auto view = [&](double sign) {
    engine::Scene scene;
    scene.name = "mirror";
    scene.cylinders = {{6.0, sign * 1.5, 0.6, 10.0, 1}, {9.0, sign * -4.0, 0.9, 10.0, 1}};
    scene.starts = {{0, 0, 5}, {0, 3, 5}, {0, 6, 5}};
    scene.waypoints = {{40.0, sign * 12.0, 5.0}};
    const engine::Model m = engine::compile(cfg, scene, true);
    engine::Data d = engine::make_data(m, 1);
    d.pos = {{0.0, sign * 0.7, 5.0}, {4.0, sign * 2.2, 5.6}, {-2.5, sign * -0.1, 4.7}};
    d.vel[0] = {1.5, sign * 0.8, -0.2};
    d.acc[0] = {0.3, sign * -0.5, 9.9};
    d.heading[0] = sign * 0.4;
    d.att[0] = engine::Quat(Eigen::AngleAxisd(sign * 0.4, engine::Vec3::UnitZ()) *
                            Eigen::AngleAxisd(0.15, engine::Vec3::UnitY()) *
                            Eigen::AngleAxisd(sign * 0.1, engine::Vec3::UnitX()));
    engine::move_drones(m, d);
    engine::render_agent(m, d, 0);
    engine::detect_agent(m, d, 0);
    engine::imu_sample(m, d, 0);
    View v;
    v.count = d.detection_count[0];
    v.boxes.assign(d.detections.begin(), d.detections.begin() + v.count * engine::kBoxSize);
    v.depth.resize(std::size_t(student.depth_height) * student.depth_width);
    pool_depth(d.depth.data(), cfg.sensors.depth.height, cfg.sensors.depth.width, student, v.depth.data());
    v.imu.assign(d.imu.begin(), d.imu.begin() + engine::kImuSize);
    return v;
  };
  const View original = view(1.0), mirrored = view(-1.0);
  ASSERT_EQ(original.count, 2);
  ASSERT_EQ(mirrored.count, 2);
  View expect = original;
  mirror_observation(original.boxes.data(), original.count, original.depth.data(), student.depth_height,
                     student.depth_width, original.imu.data(), engine::kImuSize, expect.boxes.data(), expect.depth.data(),
                     expect.imu.data());
  const float px = 1.0f / float(cfg.sensors.gray.width);
  for (int b = 0; b < 2; ++b) {  // boxes come sorted by size, and the sizes differ
    EXPECT_NEAR(mirrored.boxes[b * 4 + 0], expect.boxes[b * 4 + 0], 1.5f * px) << "box " << b;
    for (int k = 1; k < 4; ++k) EXPECT_NEAR(mirrored.boxes[b * 4 + k], expect.boxes[b * 4 + k], 0.02f);
  }
  int trees = 0;  // the blocks that see a trunk, not the sky or ground
  for (std::size_t k = 0; k < expect.depth.size(); ++k) {
    EXPECT_NEAR(mirrored.depth[k], expect.depth[k], 0.02f) << "pooled depth block " << k;
    trees += expect.depth[k] < 12.0f;
  }
  EXPECT_GT(trees, 4);
  for (int k = 0; k < engine::kImuSize; ++k) EXPECT_NEAR(mirrored.imu[k], expect.imu[k], 1e-5f) << "imu " << k;
}

}  // namespace
}  // namespace swarmsim::policies
