// The whole student network: gradient against finite differences, tick-by-tick inference equal
// to whole-sequence evaluation, and a receptive field of exactly the 1 s window.
#include <gtest/gtest.h>

#include <vector>

#include "policies/nn/network.hpp"
#include "policies/nn/sample.hpp"
#include "student_fixtures.hpp"

namespace swarmsim::policies {
namespace {

using testing::random_sequence;
using testing::tiny_config;

// Time-major batch of whole sequences (all the same length).
template <class T>
nn::Batch<T> batch_of(const StudentConfig& cfg, const std::vector<Sequence>& seqs, bool train) {
  nn::Batch<T> b;
  const int S = int(seqs.size()), ticks = seqs[0].ticks, pixels = cfg.depth_height * cfg.depth_width;
  int boxes = 0;
  for (const auto& s : seqs)
    for (int c : s.detection_count) boxes += c;
  reset_inputs(b.in, S * ticks, boxes, engine::kBoxSize, pixels, nn::imu_inputs(cfg));
  b.sequences = S;
  b.ticks = ticks;
  b.train = train;
  b.dropout_seed = 5;
  for (int s = 0; s < S; ++s) {
    b.seq_id.push_back(s);
    b.tick0.push_back(0);
  }
  const InputStats st(engine::kBoxSize, nn::imu_inputs(cfg));
  for (int t = 0; t < ticks; ++t)
    for (int s = 0; s < S; ++s) {
      const Sequence& q = seqs[s];
      fill_column(b.in, st, BoxFeatures{}, t * S + s, q.tick(t));
    }
  return b;
}

TEST(NnNetwork, DefaultArchitecture) {
  const nn::Network net(StudentConfig{}, 3.0);
  EXPECT_EQ(net.window(), 10);  // 1 s at 10 Hz
  EXPECT_EQ(net.feature_size(), 384);
  EXPECT_GT(net.size(), 100000u);
  EXPECT_GT(net.macs_per_step(8), net.macs_per_step(0));
}

// Central differences on every ~150th parameter against backward().
void expect_gradient_matches_finite_differences(const StudentConfig& cfg) {
  const nn::Network net(cfg, 2.0);
  std::vector<double> p(net.size());
  net.init(3, p.data());
  // Non-trivial LayerNorm gains and biases everywhere.
  for (std::size_t i = 0; i < p.size(); ++i) p[i] += 0.05 * (testing::draw(7, i, 0, -1, 1));
  std::vector<Sequence> seqs{random_sequence(cfg, 12, 1), random_sequence(cfg, 12, 2)};
  for (auto& s : seqs)
    for (auto& d : s.depth) d = d / 10 - 1;  // normalised range
  const nn::Batch<double> b = batch_of<double>(cfg, seqs, true);
  nn::Tape<double> tape;
  net.forward(p.data(), b, tape);
  nn::Mat<double> R(3, tape.out.cols());
  for (Eigen::Index i = 0; i < R.size(); ++i) R.data()[i] = testing::draw(11, i, 0, -1, 1);
  std::vector<double> g(p.size(), 0.0);
  net.backward(p.data(), g.data(), b, tape, R);
  auto loss = [&] {
    nn::Tape<double> t;
    net.forward(p.data(), b, t);
    return (t.out.array() * R.array()).sum();
  };
  const double h = 1e-6;
  int nonzero = 0;
  const std::size_t stride = p.size() / 150 + 1;
  for (std::size_t i = 0; i < p.size(); i += stride) {
    const double keep = p[i];
    p[i] = keep + h;
    const double up = loss();
    p[i] = keep - h;
    const double down = loss();
    p[i] = keep;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "parameter " << i;
    nonzero += std::abs(fd) > 1e-8;
  }
  EXPECT_GT(nonzero, 100);
}

class NnNetworkPool : public ::testing::TestWithParam<DetPool> {};

TEST_P(NnNetworkPool, GradientMatchesFiniteDifferences) {
  StudentConfig cfg = tiny_config();
  cfg.det_pool = GetParam();
  expect_gradient_matches_finite_differences(cfg);
}

TEST(NnNetwork, AltitudeInputIsOneMoreImuBranchInput) {
  StudentConfig cfg = tiny_config();
  cfg.altitude_input = true;
  expect_gradient_matches_finite_differences(cfg);
  // One more input column of the IMU branch's first layer, nothing else.
  EXPECT_EQ(nn::Network(cfg, 2.0).size(), nn::Network(tiny_config(), 2.0).size() + std::size_t(cfg.imu_layers[0]));
  // The altitude alone moves the command.
  const nn::Network net(cfg, 2.0);
  std::vector<double> p(net.size());
  net.init(3, p.data());
  std::vector<Sequence> seqs{random_sequence(cfg, 4, 1)};
  auto out = [&] {
    nn::Tape<double> t;
    net.forward(p.data(), batch_of<double>(cfg, seqs, false), t);
    return nn::Mat<double>(t.out);
  };
  const nn::Mat<double> before = out();
  seqs[0].imu[std::size_t(3) * seqs[0].imu_size + engine::kImuSize] += 1.0f;  // tick 3's altitude
  const nn::Mat<double> after = out();
  EXPECT_TRUE(before.leftCols(3) == after.leftCols(3));  // causal
  EXPECT_GT((before.col(3) - after.col(3)).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(NnNetwork, NnNetworkPool, ::testing::Values(DetPool::kMean, DetPool::kSum, DetPool::kMax));

TEST(NnNetwork, StepByStepEqualsWholeSequence) {
  const StudentConfig cfg;
  const nn::Network net(cfg, 3.0);
  std::vector<float> p(net.size());
  net.init(4, p.data());
  const int agents = 3, ticks = 14, pixels = cfg.depth_height * cfg.depth_width;
  std::vector<Sequence> seqs;
  for (int a = 0; a < agents; ++a) seqs.push_back(random_sequence(cfg, ticks, 20 + a, 8));
  for (auto& s : seqs)
    for (auto& d : s.depth) d = d / 10 - 1;
  nn::Tape<float> whole, step;
  net.forward(p.data(), batch_of<float>(cfg, seqs, false), whole);

  std::vector<std::vector<float>> history(agents, std::vector<float>(net.history_size(), 0.0f));
  std::vector<float*> rings;
  for (auto& h : history) rings.push_back(h.data());
  const InputStats st;
  for (int t = 0; t < ticks; ++t) {
    nn::Inputs<float> in;
    int boxes = 0;
    for (const auto& s : seqs) boxes += s.detection_count[t];
    reset_inputs(in, agents, boxes, engine::kBoxSize, pixels, engine::kImuSize);
    for (int a = 0; a < agents; ++a)
      fill_column(in, st, BoxFeatures{}, a, seqs[a].tick(t));
    const std::vector<int> tick(agents, t);
    net.step(p.data(), in, std::span<float* const>(rings), std::span<const int>(tick), step);
    for (int a = 0; a < agents; ++a)
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(step.out(k, a), whole.out(k, t * agents + a), 2e-5) << "tick " << t << " agent " << a;
  }
}

TEST(NnNetwork, ReceptiveFieldIsTheWindow) {
  const StudentConfig cfg = tiny_config();
  const nn::Network net(cfg, 2.0);
  std::vector<double> p(net.size());
  net.init(5, p.data());
  std::vector<Sequence> seqs{random_sequence(cfg, 16, 3)};
  nn::Tape<double> a, b;
  net.forward(p.data(), batch_of<double>(cfg, seqs, false), a);
  for (int k = 0; k < engine::kImuSize; ++k) seqs[0].imu[k] += 0.5f;  // tick 0 only
  net.forward(p.data(), batch_of<double>(cfg, seqs, false), b);
  for (int t = 0; t < 16; ++t) {
    const bool inside = t < net.window();
    EXPECT_EQ((a.out.col(t) - b.out.col(t)).norm() > 0, inside) << "tick " << t;
  }
}

}  // namespace
}  // namespace swarmsim::policies
