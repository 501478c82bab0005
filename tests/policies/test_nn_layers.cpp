// Every layer's backward pass against central finite differences, in double.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "engine/rng.hpp"
#include "policies/nn/layers.hpp"

namespace swarmsim::policies::nn {
namespace {

using M = Mat<double>;

M random_matrix(Eigen::Index r, Eigen::Index c, std::uint64_t seed) {
  M m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = 2 * engine::uniform({seed, 0, 0, engine::Stream::kUser}, i) - 1;
  return m;
}

std::vector<double> random_params(std::size_t n, std::uint64_t seed) {
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = 2 * engine::uniform({seed, 1, 0, engine::Stream::kUser}, i) - 1;
  return p;
}

using Forward = std::function<void(const double* p, const M& x, M& y)>;
using Backward = std::function<void(const double* p, double* g, const M& x, const M& dy, M* dx)>;

// Loss <R, f(p, x)> with random R: the analytic gradients w.r.t. every parameter and every input
// entry must match central differences.
void check_gradients(std::vector<double> p, M x, const Forward& f, const Backward& b,
                     bool check_input = true) {
  M y;
  f(p.data(), x, y);
  const M R = random_matrix(y.rows(), y.cols(), 99);
  std::vector<double> g(p.size(), 0.0);
  M dx;
  b(p.data(), g.data(), x, R, check_input ? &dx : nullptr);
  auto loss = [&] {
    M yy;
    f(p.data(), x, yy);
    return (yy.array() * R.array()).sum();
  };
  const double h = 1e-6;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double keep = p[i];
    p[i] = keep + h;
    const double up = loss();
    p[i] = keep - h;
    const double down = loss();
    p[i] = keep;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
    ++checked;
  }
  if (check_input) {
    ASSERT_EQ(dx.rows(), x.rows());
    ASSERT_EQ(dx.cols(), x.cols());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double keep = x.data()[i];
      x.data()[i] = keep + h;
      const double up = loss();
      x.data()[i] = keep - h;
      const double down = loss();
      x.data()[i] = keep;
      const double fd = (up - down) / (2 * h);
      EXPECT_NEAR(dx.data()[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "input " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(NnLayers, Linear) {
  ParamAllocator a;
  const Linear l(5, 4, a);
  check_gradients(random_params(a.size, 1), random_matrix(5, 7, 2),
                  [&](const double* p, const M& x, M& y) { l.forward(p, x, y); },
                  [&](const double* p, double* g, const M& x, const M& dy, M* dx) { l.backward(p, g, x, dy, dx); });
}

TEST(NnLayers, Activations) {
  // Inputs kept away from the kinks at 0.
  M x = random_matrix(4, 6, 3);
  x = (x.array() > 0).select(x.array() + 0.1, x.array() - 0.1);
  for (int kind = 0; kind < 3; ++kind)
    check_gradients({}, x,
                    [&](const double*, const M& in, M& y) {
                      y = in;
                      if (kind == 0) leaky_relu(y, 0.1);
                      if (kind == 1) relu(y);
                      if (kind == 2) tanh_forward(y);
                    },
                    [&](const double*, double*, const M& in, const M& dy, M* dx) {
                      M y = in;
                      *dx = dy;
                      if (kind == 0) leaky_relu(y, 0.1), leaky_relu_backward(y, 0.1, *dx);
                      if (kind == 1) relu(y), relu_backward(y, *dx);
                      if (kind == 2) tanh_forward(y), tanh_backward(y, *dx);
                    });
}

TEST(NnLayers, Conv2DStrided) {
  ParamAllocator a;
  const Conv2D c(2, 3, 3, 2, a);
  const ImageShape s{2, 5, 6};
  const int frames = 2;
  ASSERT_EQ(c.output(s).height, 3);
  ASSERT_EQ(c.output(s).width, 3);
  check_gradients(random_params(a.size, 4), random_matrix(2, frames * 30, 5),
                  [&](const double* p, const M& x, M& y) { M cols; c.forward(p, x, s, frames, cols, y); },
                  [&](const double* p, double* g, const M& x, const M& dy, M* dx) {
                    M cols, y;
                    c.forward(p, x, s, frames, cols, y);
                    c.backward(p, g, cols, s, frames, dy, dx);
                  });
}

TEST(NnLayers, DepthwiseConv2D) {
  for (int stride : {1, 2}) {
    ParamAllocator a;
    const DepthwiseConv2D c(3, 3, stride, a);
    const ImageShape s{3, 5, 4};
    const int frames = 2;
    check_gradients(random_params(a.size, 6), random_matrix(3, frames * 20, 7),
                    [&](const double* p, const M& x, M& y) { c.forward(p, x, s, frames, y); },
                    [&](const double* p, double* g, const M& x, const M& dy, M* dx) {
                      c.backward(p, g, x, s, frames, dy, dx);
                    });
  }
}

TEST(NnLayers, Conv1DCausalDilatedAndCentred) {
  for (bool causal : {true, false}) {
    ParamAllocator a;
    const Conv1D c(3, 4, 3, 2, causal, a);
    const int sequences = 2, positions = 7;
    check_gradients(random_params(a.size, 8), random_matrix(3, sequences * positions, 9),
                    [&](const double* p, const M& x, M& y) { c.forward(p, x, sequences, y); },
                    [&](const double* p, double* g, const M& x, const M& dy, M* dx) {
                      c.backward(p, g, x, sequences, dy, dx);
                    });
  }
}

TEST(NnLayers, Conv1DIsCausal) {
  ParamAllocator a;
  const Conv1D c(2, 2, 2, 2, true, a);
  const auto p = random_params(a.size, 10);
  const int sequences = 3, positions = 6;
  M x = random_matrix(2, sequences * positions, 11), y0, y1;
  c.forward(p.data(), x, sequences, y0);
  x.col(3 * sequences + 1).setConstant(5.0);  // position 3 of sequence 1
  c.forward(p.data(), x, sequences, y1);
  for (int pos = 0; pos < positions; ++pos)
    for (int s = 0; s < sequences; ++s) {
      const bool reached = s == 1 && (pos == 3 || pos == 5);
      EXPECT_EQ((y0.col(pos * sequences + s) - y1.col(pos * sequences + s)).norm() > 0, reached)
          << pos << " " << s;
    }
}

TEST(NnLayers, LayerNorm) {
  ParamAllocator a;
  const LayerNorm n(5, a);
  check_gradients(random_params(a.size, 12), random_matrix(5, 4, 13),
                  [&](const double* p, const M& x, M& y) {
                    M xhat;
                    RowVec<double> inv;
                    n.forward(p, x, xhat, inv, y);
                  },
                  [&](const double* p, double* g, const M& x, const M& dy, M* dx) {
                    M xhat, y;
                    RowVec<double> inv;
                    n.forward(p, x, xhat, inv, y);
                    n.backward(p, g, xhat, inv, dy, *dx);
                  });
}

class SegmentPool : public ::testing::TestWithParam<Pool> {};

TEST_P(SegmentPool, GradientWithEmptyGroups) {
  const std::vector<int> offsets{0, 2, 2, 5};
  const Pool mode = GetParam();
  check_gradients({}, random_matrix(3, 5, 14),
                  [&](const double*, const M& x, M& y) { segment_pool(mode, x, offsets, y); },
                  [&](const double*, double*, const M& x, const M& dy, M* dx) {
                    segment_pool_backward(mode, x, dy, offsets, *dx);
                  });
  M y;
  segment_pool(mode, random_matrix(3, 5, 14), offsets, y);
  EXPECT_EQ(y.col(1).norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(NnLayers, SegmentPool, ::testing::Values(Pool::kMean, Pool::kSum, Pool::kMax));

TEST(NnLayers, SegmentPoolValues) {
  M x(1, 3);
  x << 1, -4, 2;
  const std::vector<int> offsets{0, 3};
  M y;
  segment_pool(Pool::kMean, x, offsets, y);
  EXPECT_DOUBLE_EQ(y(0, 0), -1.0 / 3);
  segment_pool(Pool::kSum, x, offsets, y);
  EXPECT_DOUBLE_EQ(y(0, 0), -1.0);
  segment_pool(Pool::kMax, x, offsets, y);
  EXPECT_DOUBLE_EQ(y(0, 0), 2.0);
}

TEST(NnLayers, ReshapesAreInversePermutations) {
  const ImageShape s{3, 2, 4};
  const M x = random_matrix(3, 2 * 8, 15);
  M seq, back, flat, unflat;
  image_to_width_sequence(x, s, 2, seq);
  EXPECT_EQ(seq.rows(), 6);
  EXPECT_EQ(seq.cols(), 8);
  // Row 1 of the image, channel 2, column 3, frame 1 lands at row 1*3+2, column 3*2+1.
  EXPECT_EQ(seq(5, 7), x(2, 1 * 8 + 1 * 4 + 3));
  width_sequence_to_image(seq, s, 2, back);
  EXPECT_EQ(back, x);
  flatten_positions(seq, 4, flat);
  EXPECT_EQ(flat(1 * 6 + 2, 1), seq(2, 1 * 2 + 1));
  unflatten_positions(flat, 4, unflat);
  EXPECT_EQ(unflat, seq);
}

// Product::kPerColumn gives each column the bits of a 16-column panel product, the panels the
// shipped weights' digests were pinned with, whatever kProductPanel is and wherever the column sits.
TEST(Product, PerColumnEqualsSixteenColumnPanelsBitForBit) {
  for (const auto& [rows, inner] : {std::pair{128, 18}, {64, 128}, {128, 384}, {3, 64}, {128, 768}, {32, 4}})
    for (const int cols : {1, 5, 8, 13, 40}) {
      const Mat<float> W = random_matrix(rows, inner, 11).cast<float>();
      const Mat<float> x = random_matrix(inner, cols, 12).cast<float>();
      Mat<float> y(rows, cols);
      multiply<float>(W, x, y, false, Product::kPerColumn);
      for (int c = 0; c < cols; ++c) {
        Mat<float> panel = Mat<float>::Zero(inner, 16);
        panel.col(c % 16) = x.col(c);
        const Mat<float> ref = W * panel;
        for (int r = 0; r < rows; ++r)
          ASSERT_EQ(ref(r, c % 16), y(r, c)) << rows << "x" << inner << " column " << c << " of " << cols;
      }
    }
}

}  // namespace
}  // namespace swarmsim::policies::nn
