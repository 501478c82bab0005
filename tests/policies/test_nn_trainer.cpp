// Training: fits a known linear policy, and gives bit-identical weights for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "policies/nn/trainer.hpp"
#include "student_fixtures.hpp"

namespace swarmsim::policies {
namespace {

using testing::random_sequence;
using testing::tiny_config;

std::vector<Sequence> dataset(const StudentConfig& cfg, int sequences, int ticks, std::uint64_t seed,
                              bool distractors = true) {
  std::vector<Sequence> data;
  for (int i = 0; i < sequences; ++i) data.push_back(random_sequence(cfg, ticks, seed + i, 3, distractors));
  return data;
}

// With the altitude input the label also holds the drone at 3 m, which only the altitude tells.
class NnTrainerAltitude : public ::testing::TestWithParam<bool> {};

TEST_P(NnTrainerAltitude, FitsALinearPolicy) {
  StudentConfig cfg = tiny_config();
  cfg.altitude_input = GetParam();
  cfg.imu_layers = {32, 32};
  cfg.imu_fc = 16;
  cfg.tcn_channels = 16;
  cfg.head_layers = {32};
  cfg.dropout = 0;
  cfg.tcn_kernel = 1;  // a one-tick window: no past ticks to find spurious patterns in
  cfg.train.loss = Loss::kL1;
  cfg.train.lr = 4e-2;
  cfg.train.epochs = 60;
  cfg.train.patience = 60;
  cfg.train.batch_chunks = 2;
  cfg.train.chunk_ticks = 20;
  const auto train = dataset(cfg, 48, 40, 100, false);
  const auto test = dataset(cfg, 6, 40, 900, false);
  Trainer trainer(cfg, 3.0);
  const TrainReport rep = trainer.fit(train, 2);
  ASSERT_GT(rep.epochs, 0);
  std::printf("epochs %d, loss %g -> %g, val %g\n", rep.epochs, rep.train_loss.front(), rep.train_loss.back(), rep.val_loss.back());
  EXPECT_LT(rep.train_loss.back(), rep.train_loss.front());
  double err = 0, mag = 0;
  for (const Sequence& s : test) {
    const std::vector<float> out = trainer.predict(s);
    for (std::size_t i = 0; i < out.size(); ++i) {
      err += std::abs(out[i] - s.actions[i]);
      mag += std::abs(s.actions[i]);
    }
  }
  EXPECT_LT(err / mag, 0.01) << "relative L1 error of the fitted policy on unseen sequences";
}

INSTANTIATE_TEST_SUITE_P(NnTrainer, NnTrainerAltitude, ::testing::Bool(),
                         [](const auto& p) { return p.param ? "WithAltitude" : "WithoutAltitude"; });

TEST(NnTrainer, RefusesDataRecordedForTheOtherAltitudeSetting) {
  StudentConfig cfg = tiny_config();
  const auto without = dataset(cfg, 2, 10, 1);
  cfg.altitude_input = true;
  const auto with = dataset(cfg, 2, 10, 1);
  cfg.train.epochs = 1;
  for (const bool altitude : {true, false}) {
    cfg.altitude_input = altitude;
    Trainer t(cfg, 2.0);
    try {
      t.fit(altitude ? without : with, 1);
      ADD_FAILURE() << "no error";
    } catch (const engine::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("student.altitude_input"), std::string::npos) << e.what();
    }
  }
}

TEST(NnTrainer, SameWeightsForOneAndTwoThreads) {
  StudentConfig cfg = tiny_config();
  cfg.train.epochs = 2;
  cfg.train.batch_chunks = 6;
  cfg.train.task_chunks = 2;
  cfg.train.chunk_ticks = 8;
  const auto data = dataset(cfg, 10, 20, 7);
  Trainer one(cfg, 2.0), two(cfg, 2.0);
  const TrainReport r1 = one.fit(data, 1);
  const TrainReport r2 = two.fit(data, 2);
  EXPECT_EQ(r1.train_loss, r2.train_loss);
  EXPECT_EQ(one.weights().params, two.weights().params);
  EXPECT_NE(one.weights().params, Trainer(cfg, 2.0).weights().params);  // it did train
}

// Every training chunk mirrored (mirror 1) is training on the mirrored sequences themselves, with
// the same normalisation; mirror 0.5 mirrors some chunks and so trains differently from both.
TEST(NnTrainer, MirroredChunksAreTheMirroredSequences) {
  StudentConfig cfg = tiny_config();
  cfg.train.epochs = 2;
  cfg.train.batch_chunks = 4;
  cfg.train.chunk_ticks = 8;
  cfg.train.val_fraction = 0;  // validation chunks are never mirrored
  const auto data = dataset(cfg, 6, 20, 11);
  auto mirrored = data;
  const int pixels = cfg.depth_height * cfg.depth_width;
  for (std::size_t i = 0; i < data.size(); ++i)
    for (int t = 0; t < data[i].ticks; ++t) {
      const Sequence& o = data[i];
      Sequence& q = mirrored[i];
      const std::size_t b = std::size_t(t) * q.max_boxes * engine::kBoxSize;
      mirror_observation(&o.detections[b], o.detection_count[t], &o.depth[std::size_t(t) * pixels],
                         cfg.depth_height, cfg.depth_width, &o.imu[std::size_t(t) * engine::kImuSize], engine::kImuSize,
                         &q.detections[b], &q.depth[std::size_t(t) * pixels], &q.imu[std::size_t(t) * engine::kImuSize]);
      mirror_action(&o.actions[std::size_t(t) * 3], &q.actions[std::size_t(t) * 3]);
    }
  Weights start = Trainer(cfg, 2.0).weights();
  start.stats = fit_stats(data);
  const auto train = [&](double mirror, const std::vector<Sequence>& on) {
    Weights w = start;
    w.config.train.mirror = mirror;
    Trainer t(std::move(w));
    t.fit(on, 2);
    return t.weights().params;
  };
  const std::vector<float> plain = train(0, data), all = train(1, data), half = train(0.5, data);
  EXPECT_EQ(all, train(0, mirrored));
  EXPECT_NE(all, plain);
  EXPECT_NE(half, plain);
  EXPECT_NE(half, all);
}

// A camera mounted to one side does not see the mirrored world flipped.
TEST(NnTrainer, MirrorRefusesCamerasMountedToTheSide) {
  StudentConfig cfg = tiny_config();
  cfg.train.mirror = 0.5;
  Frames frames = frames_of(engine::SensorConfig{});
  frames.mount[1] = 0.05;
  Trainer t(cfg, 2.0, frames);
  EXPECT_THROW(t.fit(dataset(cfg, 2, 10, 1), 1), engine::ConfigError);
}

TEST(NnTrainer, ReportsEveryEpochAsItEnds) {
  StudentConfig cfg = tiny_config();
  cfg.train.epochs = 3;
  cfg.train.patience = 3;
  const auto data = dataset(cfg, 6, 20, 3);
  Trainer trainer(cfg, 2.0);
  std::vector<TrainReport> seen;
  const TrainReport rep = trainer.fit(data, 2, [&](const TrainReport& r) { seen.push_back(r); });
  ASSERT_EQ(seen.size(), 3u);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(seen[e].epochs, e + 1);
    EXPECT_EQ(seen[e].val_loss.size(), std::size_t(e + 1));
  }
  EXPECT_EQ(seen.back().train_loss, rep.train_loss);
  EXPECT_EQ(seen.back().best_epoch, rep.best_epoch);
}

TEST(NnTrainer, ChunkedTrainingSeesWholeWindows) {
  // A chunk's loss ticks carry window-1 ticks of context, so the loss over chunks equals the
  // loss of whole sequences evaluated at once.
  StudentConfig cfg = tiny_config();
  cfg.train.chunk_ticks = 7;
  cfg.train.loss = Loss::kL1;
  const auto data = dataset(cfg, 3, 30, 50);
  const Trainer t(cfg, 2.0);
  double whole = 0;
  int n = 0;
  for (const Sequence& s : data) {
    const std::vector<float> out = t.predict(s);
    for (std::size_t i = 0; i < out.size(); ++i) whole += std::abs(out[i] - s.actions[i]);
    n += s.ticks;
  }
  EXPECT_NEAR(t.evaluate(data, 1), whole / n, 1e-5);
}

TEST(NnTrainer, LossIsWeightedPerTick) {
  // Zero weight on a sequence's later ticks leaves the loss of its earlier ones: causal outputs
  // make that the loss of the sequence cut there. Uniform weights change nothing.
  StudentConfig cfg = tiny_config();
  cfg.train.chunk_ticks = 7;
  const auto data = dataset(cfg, 3, 30, 60);
  const Trainer t(cfg, 2.0);
  auto weighted = data, cut = data, uniform = data;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const int keep = 10 + 5 * int(i);
    weighted[i].weight.assign(data[i].ticks, 0.0f);
    std::fill(weighted[i].weight.begin(), weighted[i].weight.begin() + keep, 1.0f);
    Sequence& c = cut[i];
    c.ticks = keep;
    c.detection_count.resize(keep);
    c.imu.resize(std::size_t(keep) * engine::kImuSize);
    c.actions.resize(std::size_t(keep) * 3);
    c.depth.resize(std::size_t(keep) * cfg.depth_height * cfg.depth_width);
    c.detections.resize(std::size_t(keep) * c.max_boxes * engine::kBoxSize);
    uniform[i].weight.assign(data[i].ticks, 3.0f);
  }
  EXPECT_NEAR(t.evaluate(weighted, 1), t.evaluate(cut, 1), 1e-6);
  EXPECT_NE(t.evaluate(weighted, 1), t.evaluate(data, 1));
  EXPECT_NEAR(t.evaluate(uniform, 1), t.evaluate(data, 1), 1e-6);
}

}  // namespace
}  // namespace swarmsim::policies
