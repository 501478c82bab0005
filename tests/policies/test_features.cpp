// The RL feature vector: IMU, then the largest boxes first with their valid flags, then the
// pooled depth, as the student's encoder reads them.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "policies/encoder.hpp"
#include "policies/features.hpp"

namespace swarmsim::policies {
namespace {

TEST(Features, LayOutImuBoxesLargestFirstAndPooledDepth) {
  engine::Model m;
  m.n_agents = 1;
  m.cfg.sensors.depth.width = 4;
  m.cfg.sensors.depth.height = 2;
  m.cfg.sensors.max_detections = 3;
  engine::Data d(m);
  std::vector<float> depth{5, 4, 9, 9, 3, 8, 9, 1};  // 4x2, min-pooled to 2x1: 3 and 1
  std::vector<float> boxes{0.1f, 0.2f, 0.01f, 0.01f, 0.5f, 0.6f, 0.1f, 0.2f, 0, 0, 0, 0};
  std::vector<int> count{2};
  d.depth = depth, d.detections = boxes, d.detection_count = count;
  for (int k = 0; k < engine::kImuSize; ++k) d.imu[k] = float(k);

  FeatureLayout l;
  l.depth_height = 1;
  l.depth_width = 2;
  l.det_features = DetFeatures::kBox;
  l.boxes = 3;
  FeatureEncoder enc(l, m.cfg.sensors.gray);
  ASSERT_EQ(enc.size(), 18 + 3 * 5 + 2);
  ASSERT_EQ(feature_size(l), enc.size());
  std::vector<float> f(std::size_t(enc.size()), -1.0f);
  enc(m, d, 0, f.data());
  for (int k = 0; k < 18; ++k) EXPECT_EQ(f[k], float(k));
  const std::vector<float> slots{0.5f, 0.6f, 0.1f, 0.2f, 1, 0.1f, 0.2f, 0.01f, 0.01f, 1, 0, 0, 0, 0, 0};
  for (int k = 0; k < 15; ++k) EXPECT_EQ(f[18 + k], slots[k]) << k;
  EXPECT_EQ(f[33], 3.0f);
  EXPECT_EQ(f[34], 1.0f);

  // With the altitude, it follows the IMU vector and the rest moves up by one.
  d.pos[0].z() = 2.75;
  l.altitude = true;
  FeatureEncoder with(l, m.cfg.sensors.gray);
  ASSERT_EQ(with.size(), enc.size() + 1);
  std::vector<float> g(std::size_t(with.size()), -1.0f);
  with(m, d, 0, g.data());
  EXPECT_EQ(g[18], 2.75f);
  EXPECT_TRUE(std::equal(f.begin(), f.begin() + 18, g.begin()));
  EXPECT_TRUE(std::equal(f.begin() + 18, f.end(), g.begin() + 19));
}

// A 0 is a pixel with no return (faults.depth_dropout): the pool skips it, so a block keeps the
// least (or mean) of its valid pixels, and only a block with no return at all reads 0.
TEST(Features, DepthPoolSkipsPixelsWithNoReturn) {
  const std::vector<float> raw{0, 4, 0, 0,   // 4x2, pooled to 2x1: the left block's pixels are
                               6, 0, 0, 0};  // 0 4 6 0 (valid 4 and 6), the right block's all 0
  StudentConfig cfg;
  cfg.depth_height = 1;
  cfg.depth_width = 2;
  float out[2] = {-1, -1};
  pool_depth(raw.data(), 2, 4, cfg, out);
  EXPECT_EQ(out[0], 4.0f);
  EXPECT_EQ(out[1], 0.0f);
  cfg.depth_pool = DepthPool::kMean;
  pool_depth(raw.data(), 2, 4, cfg, out);
  EXPECT_EQ(out[0], 5.0f);
  EXPECT_EQ(out[1], 0.0f);
}

TEST(Features, BearingBoxesTakeFiveFeatures) {
  FeatureLayout l;  // the defaults: bearing, 4 slots, 8x8 depth
  EXPECT_EQ(box_feature_size(l), 5);
  EXPECT_EQ(feature_size(l), 18 + 4 * 6 + 64);
}

}  // namespace
}  // namespace swarmsim::policies
