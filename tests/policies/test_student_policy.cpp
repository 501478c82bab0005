// The student Policy: batched over episodes, per-slot histories, equal to the training path.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "policies/nn/trainer.hpp"
#include "policies/student.hpp"
#include "student_fixtures.hpp"

namespace swarmsim::policies {
namespace {

// The frames of an episode of a model that does not render: the test writes them itself.
struct Frames {
  std::vector<float> depth, detections;
  std::vector<int> count;
};

// Tick t of every agent's track into d's frames: raw depth at twice the student's resolution,
// every pixel of a 2x2 block equal to the pooled value, so min-pooling recovers it.
void feed_tick(const StudentConfig& cfg, const std::vector<Sequence>& track, int t, int K, engine::Data& d,
               Frames& f) {
  const int h = cfg.depth_height, w = cfg.depth_width, raw = 4 * h * w;
  f.depth.assign(std::size_t(d.n) * raw, 0.0f);
  f.detections.assign(std::size_t(d.n) * K * 4, 0.0f);
  f.count.assign(d.n, 0);
  d.depth = f.depth, d.detections = f.detections, d.detection_count = f.count;
  for (int i = 0; i < d.n; ++i) {
    const Sequence& s = track[i];
    for (int y = 0; y < 2 * h; ++y)
      for (int x = 0; x < 2 * w; ++x)
        d.depth[std::size_t(i) * raw + y * 2 * w + x] = s.depth[(t * h + y / 2) * w + x / 2];
    std::copy_n(s.detections.data() + t * K * 4, K * 4, d.detections.data() + i * K * 4);
    d.detection_count[i] = s.detection_count[t];
    std::copy_n(s.imu.data() + t * engine::kImuSize, engine::kImuSize, d.imu.data() + i * engine::kImuSize);
  }
}

// Two episodes of different sizes fed tick by tick to one StudentPolicy give, per agent, the
// same actions as Trainer::predict on that agent's whole track, for either way of reading boxes.
class StudentPolicyFeatures : public ::testing::TestWithParam<DetFeatures> {};

TEST_P(StudentPolicyFeatures, MatchesWholeSequencePrediction) {
  StudentConfig cfg = testing::tiny_config();
  cfg.train.epochs = 2;
  cfg.det_features = GetParam();
  engine::Model m;
  m.cfg.sensors.gray = {.width = 720, .height = 360, .hfov_deg = 360.0, .projection = engine::Projection::kEquirectangular};
  m.cfg.sensors.depth.height = 16;  // pooled 2x2 to the student's 8x8
  m.cfg.sensors.depth.width = 16;
  m.cfg.sensors.max_detections = 3;
  Trainer trainer(cfg, 2.0, frames_of(m.cfg.sensors));
  const int K = 3, ticks = 13;
  std::vector<engine::Data> eps;
  std::vector<Frames> frames(2);
  std::vector<std::vector<Sequence>> tracks(2);
  for (int e = 0; e < 2; ++e) {
    m.n_agents = e == 0 ? 2 : 3;
    eps.emplace_back(m);
    eps.back().slot = e;
    for (int i = 0; i < m.n_agents; ++i) tracks[e].push_back(testing::random_sequence(cfg, ticks, 10 * e + i, K));
  }
  std::vector<Sequence> all;
  for (auto& t : tracks)
    for (auto& s : t) all.push_back(s);
  trainer.fit(all, 1);  // fits the normalisation too
  StudentPolicy policy(trainer.weights());
  std::vector<engine::Data*> ptrs{&eps[0], &eps[1]};
  policy.begin(m, ptrs);
  for (int t = 0; t < ticks; ++t) {
    for (int e = 0; e < 2; ++e) {
      feed_tick(cfg, tracks[e], t, K, eps[e], frames[e]);
    }
    policy.act(m, ptrs);
    for (int e = 0; e < 2; ++e)
      for (int i = 0; i < eps[e].n; ++i) {
        const std::vector<float> want = trainer.predict(tracks[e][i]);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(eps[e].action[i][k], want[t * 3 + k], 1e-5) << "episode " << e << " agent " << i << " tick " << t;
      }
  }
  // begin() forgets the past: the first tick again gives the first action.
  policy.begin(m, ptrs);
  policy.act(m, std::span<engine::Data* const>(ptrs.data(), 1));
  const Sequence& s = tracks[0][0];
  const int last = ticks - 1;
  Sequence first;
  first.max_boxes = K;
  first.push_back(s.tick(last), engine::Vec3::Zero());
  const std::vector<float> again = trainer.predict(first);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(eps[0].action[0][k], again[k], 1e-5);
}

INSTANTIATE_TEST_SUITE_P(DetFeatures, StudentPolicyFeatures, ::testing::Values(DetFeatures::kBox, DetFeatures::kBearing));

// An agent's command is the same, bit for bit, whether its episode is stepped alone or batched
// with others, so an episode of a 20-episode eval replays exactly on its own (swarmsim render).
TEST(StudentPolicy, AnAgentsCommandDoesNotDependOnTheBatch) {
  const StudentConfig cfg;  // the experiments' architecture, large enough for Eigen's blocked GEMM
  const Weights weights = Trainer(cfg, 3.0).weights();
  engine::Model m;
  m.cfg.sensors.depth.height = 2 * cfg.depth_height;
  m.cfg.sensors.depth.width = 2 * cfg.depth_width;
  m.cfg.sensors.max_detections = 8;
  m.n_agents = 5;
  const int episodes = 7, ticks = 3, K = 8;
  std::vector<std::vector<Sequence>> tracks(episodes);
  for (int e = 0; e < episodes; ++e)
    for (int i = 0; i < m.n_agents; ++i) tracks[e].push_back(testing::random_sequence(cfg, ticks, 100 * e + i, K));
  // Actions of the listed episodes stepped together: per episode, ticks x agents.
  auto run = [&](const std::vector<int>& batch) {
    std::vector<engine::Data> eps;
    std::vector<Frames> frames(batch.size());
    for (std::size_t b = 0; b < batch.size(); ++b) {
      eps.emplace_back(m);
      eps.back().slot = int(b);
    }
    std::vector<engine::Data*> ptrs;
    for (auto& d : eps) ptrs.push_back(&d);
    StudentPolicy policy(weights);
    policy.begin(m, ptrs);
    std::vector<std::vector<engine::Vec3>> actions(batch.size());
    for (int t = 0; t < ticks; ++t) {
      for (std::size_t b = 0; b < batch.size(); ++b) feed_tick(cfg, tracks[batch[b]], t, K, eps[b], frames[b]);
      policy.act(m, ptrs);
      for (std::size_t b = 0; b < batch.size(); ++b)
        for (int i = 0; i < m.n_agents; ++i) actions[b].push_back(eps[b].action[i]);
    }
    return actions;
  };
  std::vector<int> all(episodes);
  for (int e = 0; e < episodes; ++e) all[e] = e;
  const auto together = run(all);
  for (int e = 0; e < episodes; ++e) EXPECT_EQ(run({e})[0], together[e]) << "episode " << e;
}

TEST(StudentPolicy, RejectsFramesSmallerThanItsInput) {
  Trainer trainer(testing::tiny_config(), 2.0);
  StudentPolicy policy(trainer.weights());
  engine::Model m;
  m.cfg.sensors.depth.height = 4;
  std::vector<engine::Data*> none;
  EXPECT_THROW(policy.begin(m, none), engine::ConfigError);
}

// Weights that record their training cameras refuse an experiment rendering other frames: a
// forward depth camera read by a student trained on a depth panorama pools without error.
TEST(StudentPolicy, RefusesCamerasOtherThanItsTrainingOnes) {
  engine::Model m;
  m.cfg.sensors.depth.height = 64;
  m.cfg.sensors.depth.width = 64;
  Weights w = Trainer(testing::tiny_config(), 2.0).weights();
  w.frames = frames_of(m.cfg.sensors);
  std::vector<engine::Data*> none;
  EXPECT_NO_THROW(StudentPolicy(w, "w.bin").begin(m, none));
  m.cfg.sensors.depth.projection = engine::Projection::kEquirectangular;
  try {
    StudentPolicy(w, "w.bin").begin(m, none);
    FAIL() << "accepted a student trained on other frames";
  } catch (const engine::ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "sensors.depth.projection: the experiment has equirectangular, the student (w.bin) "
                 "was trained with pinhole");
  }
  w.frames.reset();  // version 1 files carry no record: nothing to compare
  EXPECT_NO_THROW(StudentPolicy(w, "w.bin").begin(m, none));
}

}  // namespace
}  // namespace swarmsim::policies
