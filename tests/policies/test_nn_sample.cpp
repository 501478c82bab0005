// How the student reads a detector box (BoxFeatures): as the detector gives it, or as the
// direction of the ray through its centre, the renderer's own ray (engine::CameraRays).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/config_io.hpp"
#include "engine/render.hpp"
#include "policies/nn/sample.hpp"

namespace swarmsim::policies {
namespace {

StudentConfig bearing_config() {
  StudentConfig c;
  c.det_features = "bearing";
  return c;
}

// The camera-frame (forward, right, up) unit ray of pixel (px, py), built as the renderer does.
engine::Vec3 renderer_ray(const engine::CameraConfig& c, int px, int py) {
  engine::CameraRays r;
  r.width = c.width;
  r.height = c.height;
  r.equirectangular = c.projection == "equirectangular";
  r.cylindrical = c.projection != "pinhole";
  r.u_max = float(c.u_max());
  r.v_max = r.u_max * float(c.height) / float(c.width);
  r.du = 2 * r.u_max / float(c.width);
  r.dv = 2 * r.v_max / float(c.height);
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
  for (const engine::CameraConfig& cam : {engine::CameraConfig{224, 160, 90.0, "pinhole"},
                                         engine::CameraConfig{480, 160, 240.0, "cylindrical"},
                                         engine::CameraConfig{720, 360, 360.0, "equirectangular"}}) {
    const BoxFeatures f(bearing_config(), &cam);
    ASSERT_EQ(f.size(), 5);
    for (const auto& [px, py] : {std::pair{0, 0}, {cam.width / 2, cam.height / 2}, {cam.width - 1, 17},
                                {cam.width / 3, cam.height - 1}}) {
      const float box[4] = {(px + 0.5f) / cam.width, (py + 0.5f) / cam.height, 0.1f, 0.05f};
      float out[5];
      f.encode(box, out);
      const engine::Vec3 want = renderer_ray(cam, px, py);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k], want[k], 1e-5) << cam.projection << " px " << px << " py " << py;
    }
  }
}

TEST(BoxFeatures, BearingExtentIsInImageUnitsOfAngle) {
  const engine::CameraConfig pano{720, 360, 360.0, "equirectangular"};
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
  const engine::CameraConfig pano{720, 360, 360.0, "equirectangular"};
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

}  // namespace
}  // namespace swarmsim::policies
