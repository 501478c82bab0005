// The student's layers with hand-written backward passes (ARCHITECTURE.md, Student).
// A layer holds only its shape and where its parameters live in the network's flat parameter
// vector; forward/backward take that vector (and a gradient vector of the same layout), so one
// network serves many threads, each with its own activations and gradient buffer.
// Activations are column-major (features x columns); a "column" is one box, pixel or tick.
// Templated on the scalar: float for speed, double for the finite-difference tests.
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

namespace swarmsim::policies::nn {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using MapMat = Eigen::Map<Mat<T>>;
template <class T>
using CMapMat = Eigen::Map<const Mat<T>>;
template <class T>
using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;

// How a layer multiplies a batch. kBatched: one GEMM over the whole batch, whose summation
// order Eigen picks from the batch's shape (training: the config fixes the batch shapes).
// kPerColumn: each output column depends on its own input column alone, bit for bit, whatever
// the batch size and the column's place in it (inference: an agent's command must not depend on
// how many agents share the batch). Eigen sums a product's last few columns, and a one-column
// product, in another order than the rest, so kPerColumn multiplies panels of kProductPanel
// columns, the last one zero-padded. 8 columns sum like 16 (the golden digests were pinned with
// 16) and waste less of a small batch: bench_student, load1 ~5, 106-134 us per agent-step at
// batch 5 (16: 140-174), 326-398 at batch 1 (547-651), 89-118 at batch 100 (84-114).
enum class Product { kBatched, kPerColumn };
inline constexpr Eigen::Index kProductPanel = 8;

// y = W x, or y += W x when `accumulate`.
template <class T, class WXpr, class XXpr, class YXpr>
void multiply(const WXpr& W, const XXpr& x, YXpr&& y, bool accumulate, Product mode) {
  if (mode == Product::kBatched) {
    if (accumulate) y.noalias() += W * x;
    else y.noalias() = W * x;
    return;
  }
  Mat<T> padded, panel(W.rows(), kProductPanel);
  for (Eigen::Index c = 0; c < x.cols(); c += kProductPanel) {
    const Eigen::Index n = std::min(kProductPanel, x.cols() - c);
    if (n == kProductPanel) {
      panel.noalias() = W * x.middleCols(c, n);
    } else {
      padded.setZero(x.rows(), kProductPanel);
      padded.leftCols(n) = x.middleCols(c, n);
      panel.noalias() = W * padded;
    }
    if (accumulate) y.middleCols(c, n) += panel.leftCols(n);
    else y.middleCols(c, n) = panel.leftCols(n);
  }
}

// Hands out consecutive ranges of the flat parameter vector while a network is built.
struct ParamAllocator {
  std::size_t size = 0;  // parameters allocated so far
  std::size_t take(std::size_t n) {
    const std::size_t at = size;
    size += n;
    return at;
  }
};

// y = W x + b, applied to every column. W is (out x in) column-major at `w`, b (out) at `b`.
struct Linear {
  int in = 0, out = 0;
  std::size_t w = 0, b = 0;  // parameter offsets
  Linear() = default;
  Linear(int in_, int out_, ParamAllocator& a);
  template <class T>
  void forward(const T* p, const Mat<T>& x, Mat<T>& y, Product mode = Product::kBatched) const;
  // Accumulates dW, db into g; writes dx when non-null.
  template <class T>
  void backward(const T* p, T* g, const Mat<T>& x, const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const;
  std::size_t fan_in() const { return static_cast<std::size_t>(in); }
};

// Elementwise activations. Backward multiplies dy in place by f'(.) computed from the output y.
template <class T>
void leaky_relu(Mat<T>& x, T slope);
template <class T>
void leaky_relu_backward(const Mat<T>& y, T slope, Mat<T>& dy);
template <class T>
void relu(Mat<T>& x);
template <class T>
void relu_backward(const Mat<T>& y, Mat<T>& dy);
template <class T>
void tanh_forward(Mat<T>& x);
template <class T>
void tanh_backward(const Mat<T>& y, Mat<T>& dy);

// Image batch layout: (channels x frames*height*width), column = frame*h*w + row*w + col.
struct ImageShape {
  int channels = 0, height = 0, width = 0;
};

// Calls f(input pixel column, output column, tap = ky*k + kx) for every tap of a k x k kernel
// (zero padding (k-1)/2) that lands inside the image: the index map of every 2-D convolution.
template <class F>
void for_each_tap(const ImageShape& s, const ImageShape& o, int kernel, int stride, int frames,
                  F&& f) {
  const int pad = (kernel - 1) / 2, hw = s.height * s.width, ohw = o.height * o.width;
  for (int fr = 0; fr < frames; ++fr)
    for (int oy = 0; oy < o.height; ++oy)
      for (int ox = 0; ox < o.width; ++ox) {
        const std::size_t col = std::size_t(fr) * ohw + oy * o.width + ox;
        for (int ky = 0; ky < kernel; ++ky) {
          const int iy = oy * stride + ky - pad;
          if (iy < 0 || iy >= s.height) continue;
          for (int kx = 0; kx < kernel; ++kx) {
            const int ix = ox * stride + kx - pad;
            if (ix < 0 || ix >= s.width) continue;
            f(std::size_t(fr) * hw + iy * s.width + ix, col, ky * kernel + kx);
          }
        }
      }
}

// Full 2-D convolution, square kernel, zero padding (k-1)/2, via im2col + one matrix product.
// W is (out x k*k*in): column (ky*k + kx)*in + c.
struct Conv2D {
  int in = 0, out = 0, kernel = 3, stride = 1;
  std::size_t w = 0, b = 0;
  Conv2D() = default;
  Conv2D(int in_, int out_, int kernel_, int stride_, ParamAllocator& a);
  ImageShape output(const ImageShape& s) const;
  template <class T>
  void forward(const T* p, const Mat<T>& x, const ImageShape& s, int frames, Mat<T>& cols,
               Mat<T>& y, Product mode = Product::kBatched) const;  // cols: im2col, kept for backward
  template <class T>
  void backward(const T* p, T* g, const Mat<T>& cols, const ImageShape& s, int frames,
                const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const;
  std::size_t fan_in() const { return static_cast<std::size_t>(kernel * kernel * in); }
};

// Depthwise 3x3-style convolution (one k x k filter per channel), zero padding (k-1)/2.
// W is (channels x k*k), column ky*k + kx.
struct DepthwiseConv2D {
  int channels = 0, kernel = 3, stride = 1;
  std::size_t w = 0, b = 0;
  DepthwiseConv2D() = default;
  DepthwiseConv2D(int channels_, int kernel_, int stride_, ParamAllocator& a);
  ImageShape output(const ImageShape& s) const;
  template <class T>
  void forward(const T* p, const Mat<T>& x, const ImageShape& s, int frames, Mat<T>& y) const;
  template <class T>
  void backward(const T* p, T* g, const Mat<T>& x, const ImageShape& s, int frames,
                const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const;
  std::size_t fan_in() const { return static_cast<std::size_t>(kernel * kernel); }
};

// 1-D convolution over sequences laid out position-major: column = position*sequences + seq.
// Tap j reads position p + j*dilation - pad_left; pad_left = (k-1)*dilation is causal,
// (k-1)*dilation/2 is centred. W is (out x k*in), tap j in columns [j*in, (j+1)*in).
struct Conv1D {
  int in = 0, out = 0, kernel = 1, dilation = 1, pad_left = 0;
  std::size_t w = 0, b = 0;
  Conv1D() = default;
  Conv1D(int in_, int out_, int kernel_, int dilation_, bool causal, ParamAllocator& a);
  template <class T>
  void forward(const T* p, const Mat<T>& x, int sequences, Mat<T>& y,
               Product mode = Product::kBatched) const;
  template <class T>
  void backward(const T* p, T* g, const Mat<T>& x, int sequences, const Mat<T>& dy,
                std::type_identity_t<Mat<T>>* dx) const;
  // One causal output per column from stacked taps: rows [j*in, (j+1)*in) hold tap j's input.
  // Inference only, so Product::kPerColumn.
  template <class T>
  void step(const T* p, const Mat<T>& stacked, Mat<T>& y) const;
  std::size_t fan_in() const { return static_cast<std::size_t>(kernel * in); }
};

// Normalises each column over its features, then scales and shifts per feature (gain at `w`,
// shift at `b`). Keeps no batch statistics, so a sample's output never depends on its batch.
struct LayerNorm {
  int features = 0;
  std::size_t w = 0, b = 0;
  static constexpr double kEps = 1e-5;
  LayerNorm() = default;
  LayerNorm(int features_, ParamAllocator& a);
  // xhat and inv_std are kept for backward.
  template <class T>
  void forward(const T* p, const Mat<T>& x, Mat<T>& xhat, RowVec<T>& inv_std,
               Mat<T>& y) const;
  template <class T>
  void backward(const T* p, T* g, const Mat<T>& xhat,
                const RowVec<T>& inv_std, const Mat<T>& dy,
                Mat<T>& dx) const;
};

// How the per-box features of a frame are pooled into one vector: mean, sum or max per feature.
enum class Pool { kMean, kSum, kMax };

// Pools each group of columns (group g = columns [offsets[g], offsets[g+1])) per row; an empty
// group gives zeros. Max takes the first of equal maxima, and its backward (which reads x again
// to find them) routes each gradient to that column only.
template <class T>
void segment_pool(Pool mode, const Mat<T>& x, const std::vector<int>& offsets, Mat<T>& y);
template <class T>
void segment_pool_backward(Pool mode, const Mat<T>& x, const Mat<T>& dy,
                           const std::vector<int>& offsets, Mat<T>& dx);

// Permutes a (c x frames*h*w) map into width sequences (h*c x w*frames) for a Conv1D along the
// image width: row = row_in_image*c + channel, column = col_in_image*frames + frame.
template <class T>
void image_to_width_sequence(const Mat<T>& x, const ImageShape& s, int frames, Mat<T>& y);
template <class T>
void width_sequence_to_image(const Mat<T>& y, const ImageShape& s, int frames, Mat<T>& x);

// Position-major (c x positions*sequences) -> (positions*c x sequences), and back.
template <class T>
void flatten_positions(const Mat<T>& x, int positions, Mat<T>& y);
template <class T>
void unflatten_positions(const Mat<T>& y, int positions, Mat<T>& x);

}  // namespace swarmsim::policies::nn
