#include "policies/nn/layers.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsim::policies::nn {

template <class T>
using CMapVec = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;
template <class T>
using MapVec = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>;

// ---- Linear ----
Linear::Linear(int in_, int out_, ParamAllocator& a)
    : in(in_), out(out_), w(a.take(std::size_t(in_) * out_)), b(a.take(out_)) {}

template <class T>
void Linear::forward(const T* p, const Mat<T>& x, Mat<T>& y, Product mode) const {
  CMapMat<T> W(p + w, out, in);
  y.resize(out, x.cols());
  multiply<T>(W, x, y, false, mode);
  y.colwise() += CMapVec<T>(p + b, out);
}

template <class T>
void Linear::backward(const T* p, T* g, const Mat<T>& x, const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const {
  MapMat<T>(g + w, out, in).noalias() += dy * x.transpose();
  MapVec<T>(g + b, out) += dy.rowwise().sum();
  if (dx) {
    dx->resize(in, dy.cols());
    dx->noalias() = CMapMat<T>(p + w, out, in).transpose() * dy;
  }
}

// ---- activations ----
template <class T>
void leaky_relu(Mat<T>& x, T slope) {
  x = x.array().max(x.array() * slope);  // slope < 1
}
// The backward passes are plain loops: Eigen's select() with dy on both sides compiled to a branch
// per element (a tenth of a training epoch), these to vector masks. dy * 1 is dy bit for bit.
template <class T>
void leaky_relu_backward(const Mat<T>& y, T slope, Mat<T>& dy) {
  eigen_assert(y.size() == dy.size());
  const T* __restrict py = y.data();
  T* __restrict pd = dy.data();
  for (Eigen::Index i = 0, n = dy.size(); i < n; ++i) {
    const T factor = py[i] > T(0) ? T(1) : slope;  // a select, then one multiply: vectorises
    pd[i] *= factor;
  }
}
template <class T>
void relu(Mat<T>& x) {
  x = x.array().max(T(0));
}
template <class T>
void relu_backward(const Mat<T>& y, Mat<T>& dy) {
  eigen_assert(y.size() == dy.size());
  const T* __restrict py = y.data();
  T* __restrict pd = dy.data();
  for (Eigen::Index i = 0, n = dy.size(); i < n; ++i) pd[i] = py[i] > T(0) ? pd[i] : T(0);
}
template <class T>
void tanh_forward(Mat<T>& x) {
  x = x.array().tanh();
}
template <class T>
void tanh_backward(const Mat<T>& y, Mat<T>& dy) {
  dy.array() *= T(1) - y.array().square();
}

// ---- Conv2D ----
Conv2D::Conv2D(int in_, int out_, int kernel_, int stride_, ParamAllocator& a)
    : in(in_), out(out_), kernel(kernel_), stride(stride_),
      w(a.take(std::size_t(out_) * kernel_ * kernel_ * in_)), b(a.take(out_)) {}

static ImageShape conv_output(const ImageShape& s, int channels, int kernel, int stride) {
  const int pad = (kernel - 1) / 2;
  return {channels, (s.height + 2 * pad - kernel) / stride + 1,
          (s.width + 2 * pad - kernel) / stride + 1};
}

ImageShape Conv2D::output(const ImageShape& s) const { return conv_output(s, out, kernel, stride); }

template <class T>
void Conv2D::forward(const T* p, const Mat<T>& x, const ImageShape& s, int frames, Mat<T>& cols,
                     Mat<T>& y, Product mode) const {
  cols.setZero(kernel * kernel * in, std::size_t(frames) * output(s).height * output(s).width);
  for_each_tap(s, output(s), kernel, stride, frames, [&](std::size_t pixel, std::size_t col, int tap) {
    cols.block(tap * in, col, in, 1) = x.col(pixel);
  });
  y.resize(out, cols.cols());
  multiply<T>(CMapMat<T>(p + w, out, kernel * kernel * in), cols, y, false, mode);
  y.colwise() += CMapVec<T>(p + b, out);
}

template <class T>
void Conv2D::backward(const T* p, T* g, const Mat<T>& cols, const ImageShape& s, int frames,
                      const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const {
  const int kk = kernel * kernel * in;
  MapMat<T>(g + w, out, kk).noalias() += dy * cols.transpose();
  MapVec<T>(g + b, out) += dy.rowwise().sum();
  if (!dx) return;
  const Mat<T> dcols = CMapMat<T>(p + w, out, kk).transpose() * dy;
  dx->setZero(in, std::size_t(frames) * s.height * s.width);
  for_each_tap(s, output(s), kernel, stride, frames, [&](std::size_t pixel, std::size_t col, int tap) {
    dx->col(pixel) += dcols.block(tap * in, col, in, 1);
  });
}

// ---- DepthwiseConv2D ----
DepthwiseConv2D::DepthwiseConv2D(int channels_, int kernel_, int stride_, ParamAllocator& a)
    : channels(channels_), kernel(kernel_), stride(stride_),
      w(a.take(std::size_t(channels_) * kernel_ * kernel_)), b(a.take(channels_)) {}

ImageShape DepthwiseConv2D::output(const ImageShape& s) const {
  return conv_output(s, channels, kernel, stride);
}

template <class T>
void DepthwiseConv2D::forward(const T* p, const Mat<T>& x, const ImageShape& s, int frames,
                              Mat<T>& y) const {
  const ImageShape o = output(s);
  CMapMat<T> W(p + w, channels, kernel * kernel);
  y.resize(channels, std::size_t(frames) * o.height * o.width);
  y.colwise() = CMapVec<T>(p + b, channels);
  for_each_tap(s, o, kernel, stride, frames, [&](std::size_t pixel, std::size_t col, int tap) {
    y.col(col).array() += W.col(tap).array() * x.col(pixel).array();
  });
}

template <class T>
void DepthwiseConv2D::backward(const T* p, T* g, const Mat<T>& x, const ImageShape& s, int frames,
                               const Mat<T>& dy, std::type_identity_t<Mat<T>>* dx) const {
  const ImageShape o = output(s);
  CMapMat<T> W(p + w, channels, kernel * kernel);
  MapMat<T> gW(g + w, channels, kernel * kernel);
  MapVec<T>(g + b, channels) += dy.rowwise().sum();
  if (dx) dx->setZero(channels, std::size_t(frames) * s.height * s.width);
  for_each_tap(s, o, kernel, stride, frames, [&](std::size_t ic, std::size_t oc, int tap) {
    gW.col(tap).array() += dy.col(oc).array() * x.col(ic).array();
    if (dx) dx->col(ic).array() += W.col(tap).array() * dy.col(oc).array();
  });
}

// ---- Conv1D ----
Conv1D::Conv1D(int in_, int out_, int kernel_, int dilation_, bool causal, ParamAllocator& a)
    : in(in_), out(out_), kernel(kernel_), dilation(dilation_),
      pad_left(causal ? (kernel_ - 1) * dilation_ : (kernel_ - 1) * dilation_ / 2),
      w(a.take(std::size_t(out_) * kernel_ * in_)), b(a.take(out_)) {}

// The output positions [o0, o1) whose tap with input offset `shift` stays inside the sequence.
static void tap_range(int positions, int shift, int& o0, int& o1) {
  o0 = std::max(0, -shift);
  o1 = std::min(positions, positions - shift);
}

template <class T>
void Conv1D::forward(const T* p, const Mat<T>& x, int sequences, Mat<T>& y, Product mode) const {
  const int positions = static_cast<int>(x.cols() / sequences);
  CMapMat<T> W(p + w, out, kernel * in);
  y.resize(out, x.cols());
  y.colwise() = CMapVec<T>(p + b, out);
  for (int j = 0; j < kernel; ++j) {
    const int shift = j * dilation - pad_left;
    int o0, o1;
    tap_range(positions, shift, o0, o1);
    if (o1 <= o0) continue;
    const Eigen::Index n = Eigen::Index(o1 - o0) * sequences;
    multiply<T>(W.middleCols(j * in, in), x.middleCols(Eigen::Index(o0 + shift) * sequences, n),
                y.middleCols(Eigen::Index(o0) * sequences, n), true, mode);
  }
}

template <class T>
void Conv1D::backward(const T* p, T* g, const Mat<T>& x, int sequences, const Mat<T>& dy,
                      std::type_identity_t<Mat<T>>* dx) const {
  const int positions = static_cast<int>(x.cols() / sequences);
  CMapMat<T> W(p + w, out, kernel * in);
  MapMat<T> gW(g + w, out, kernel * in);
  MapVec<T>(g + b, out) += dy.rowwise().sum();
  if (dx) dx->setZero(in, x.cols());
  for (int j = 0; j < kernel; ++j) {
    const int shift = j * dilation - pad_left;
    int o0, o1;
    tap_range(positions, shift, o0, o1);
    if (o1 <= o0) continue;
    const Eigen::Index n = Eigen::Index(o1 - o0) * sequences;
    const auto dy_part = dy.middleCols(Eigen::Index(o0) * sequences, n);
    const auto x_part = x.middleCols(Eigen::Index(o0 + shift) * sequences, n);
    gW.middleCols(j * in, in).noalias() += dy_part * x_part.transpose();
    if (dx)
      dx->middleCols(Eigen::Index(o0 + shift) * sequences, n).noalias() +=
          W.middleCols(j * in, in).transpose() * dy_part;
  }
}

template <class T>
void Conv1D::step(const T* p, const Mat<T>& stacked, Mat<T>& y) const {
  y.resize(out, stacked.cols());
  multiply<T>(CMapMat<T>(p + w, out, kernel * in), stacked, y, false, Product::kPerColumn);
  y.colwise() += CMapVec<T>(p + b, out);
}

// ---- LayerNorm ----
LayerNorm::LayerNorm(int features_, ParamAllocator& a)
    : features(features_), w(a.take(features_)), b(a.take(features_)) {}

template <class T>
void LayerNorm::forward(const T* p, const Mat<T>& x, Mat<T>& xhat, RowVec<T>& inv_std,
                        Mat<T>& y) const {
  const RowVec<T> mean = x.colwise().mean();
  xhat = x.rowwise() - mean;
  inv_std = ((xhat.array().square().colwise().sum() / T(features)) + T(kEps)).rsqrt();
  xhat.array().rowwise() *= inv_std.array();
  y = (xhat.array().colwise() * CMapVec<T>(p + w, features).array()).matrix();
  y.colwise() += CMapVec<T>(p + b, features);
}

template <class T>
void LayerNorm::backward(const T* p, T* g, const Mat<T>& xhat, const RowVec<T>& inv_std,
                         const Mat<T>& dy, Mat<T>& dx) const {
  MapVec<T>(g + w, features) += (dy.array() * xhat.array()).rowwise().sum().matrix();
  MapVec<T>(g + b, features) += dy.rowwise().sum();
  const Mat<T> dxhat = (dy.array().colwise() * CMapVec<T>(p + w, features).array()).matrix();
  const RowVec<T> mean_d = dxhat.colwise().mean();
  const RowVec<T> mean_dx = (dxhat.array() * xhat.array()).colwise().mean();
  dx = dxhat.rowwise() - mean_d;
  dx.array() -= xhat.array().rowwise() * mean_dx.array();
  dx.array().rowwise() *= inv_std.array();
}

// ---- pooling and reshapes ----
template <class T>
void segment_pool(Pool mode, const Mat<T>& x, const std::vector<int>& offsets, Mat<T>& y) {
  const int groups = static_cast<int>(offsets.size()) - 1;
  y.setZero(x.rows(), groups);
  for (int gi = 0; gi < groups; ++gi) {
    const int n = offsets[gi + 1] - offsets[gi];
    if (n == 0) continue;
    const auto cols = x.middleCols(offsets[gi], n);
    switch (mode) {
      case Pool::kMean: y.col(gi) = cols.rowwise().sum() / T(n); break;
      case Pool::kSum: y.col(gi) = cols.rowwise().sum(); break;
      case Pool::kMax: y.col(gi) = cols.rowwise().maxCoeff(); break;
    }
  }
}

template <class T>
void segment_pool_backward(Pool mode, const Mat<T>& x, const Mat<T>& dy,
                           const std::vector<int>& offsets, Mat<T>& dx) {
  const int groups = static_cast<int>(offsets.size()) - 1;
  dx.setZero(dy.rows(), offsets.back());
  for (int gi = 0; gi < groups; ++gi) {
    const int first = offsets[gi], n = offsets[gi + 1] - first;
    if (n == 0) continue;
    if (mode == Pool::kMax) {
      for (Eigen::Index r = 0; r < dy.rows(); ++r) {
        Eigen::Index k = 0;
        x.row(r).segment(first, n).maxCoeff(&k);
        dx(r, first + k) = dy(r, gi);
      }
      continue;
    }
    if (mode == Pool::kMean)
      for (int k = first; k < first + n; ++k) dx.col(k) = dy.col(gi) / T(n);
    else
      for (int k = first; k < first + n; ++k) dx.col(k) = dy.col(gi);
  }
}

template <class T>
void image_to_width_sequence(const Mat<T>& x, const ImageShape& s, int frames, Mat<T>& y) {
  const int c = s.channels, hw = s.height * s.width;
  y.resize(Eigen::Index(s.height) * c, Eigen::Index(s.width) * frames);
  for (int f = 0; f < frames; ++f)
    for (int r = 0; r < s.height; ++r)
      for (int q = 0; q < s.width; ++q)
        y.block(r * c, Eigen::Index(q) * frames + f, c, 1) = x.col(std::size_t(f) * hw + r * s.width + q);
}

template <class T>
void width_sequence_to_image(const Mat<T>& y, const ImageShape& s, int frames, Mat<T>& x) {
  const int c = s.channels, hw = s.height * s.width;
  x.resize(c, std::size_t(frames) * hw);
  for (int f = 0; f < frames; ++f)
    for (int r = 0; r < s.height; ++r)
      for (int q = 0; q < s.width; ++q)
        x.col(std::size_t(f) * hw + r * s.width + q) = y.block(r * c, Eigen::Index(q) * frames + f, c, 1);
}

template <class T>
void flatten_positions(const Mat<T>& x, int positions, Mat<T>& y) {
  const Eigen::Index c = x.rows(), seqs = x.cols() / positions;
  y.resize(c * positions, seqs);
  for (int p = 0; p < positions; ++p) y.middleRows(p * c, c) = x.middleCols(p * seqs, seqs);
}

template <class T>
void unflatten_positions(const Mat<T>& y, int positions, Mat<T>& x) {
  const Eigen::Index c = y.rows() / positions, seqs = y.cols();
  x.resize(c, seqs * positions);
  for (int p = 0; p < positions; ++p) x.middleCols(p * seqs, seqs) = y.middleRows(p * c, c);
}

// ---- instantiations ----
#define SWARMSIM_NN_LAYERS(T)                                                                    \
  template void Linear::forward<T>(const T*, const Mat<T>&, Mat<T>&, Product) const;             \
  template void Linear::backward<T>(const T*, T*, const Mat<T>&, const Mat<T>&, Mat<T>*) const;  \
  template void leaky_relu<T>(Mat<T>&, T);                                                       \
  template void leaky_relu_backward<T>(const Mat<T>&, T, Mat<T>&);                               \
  template void relu<T>(Mat<T>&);                                                                \
  template void relu_backward<T>(const Mat<T>&, Mat<T>&);                                        \
  template void tanh_forward<T>(Mat<T>&);                                                        \
  template void tanh_backward<T>(const Mat<T>&, Mat<T>&);                                        \
  template void Conv2D::forward<T>(const T*, const Mat<T>&, const ImageShape&, int, Mat<T>&,     \
                                   Mat<T>&, Product) const;                                      \
  template void Conv2D::backward<T>(const T*, T*, const Mat<T>&, const ImageShape&, int,         \
                                    const Mat<T>&, Mat<T>*) const;                               \
  template void DepthwiseConv2D::forward<T>(const T*, const Mat<T>&, const ImageShape&, int,     \
                                            Mat<T>&) const;                                      \
  template void DepthwiseConv2D::backward<T>(const T*, T*, const Mat<T>&, const ImageShape&, int, \
                                             const Mat<T>&, Mat<T>*) const;                      \
  template void Conv1D::forward<T>(const T*, const Mat<T>&, int, Mat<T>&, Product) const;        \
  template void Conv1D::backward<T>(const T*, T*, const Mat<T>&, int, const Mat<T>&, Mat<T>*)    \
      const;                                                                                     \
  template void Conv1D::step<T>(const T*, const Mat<T>&, Mat<T>&) const;                         \
  template void LayerNorm::forward<T>(const T*, const Mat<T>&, Mat<T>&, RowVec<T>&, Mat<T>&)     \
      const;                                                                                     \
  template void LayerNorm::backward<T>(const T*, T*, const Mat<T>&, const RowVec<T>&,            \
                                       const Mat<T>&, Mat<T>&) const;                            \
  template void segment_pool<T>(Pool, const Mat<T>&, const std::vector<int>&, Mat<T>&);          \
  template void segment_pool_backward<T>(Pool, const Mat<T>&, const Mat<T>&,                     \
                                         const std::vector<int>&, Mat<T>&);                      \
  template void image_to_width_sequence<T>(const Mat<T>&, const ImageShape&, int, Mat<T>&);      \
  template void width_sequence_to_image<T>(const Mat<T>&, const ImageShape&, int, Mat<T>&);      \
  template void flatten_positions<T>(const Mat<T>&, int, Mat<T>&);                               \
  template void unflatten_positions<T>(const Mat<T>&, int, Mat<T>&);

SWARMSIM_NN_LAYERS(float)
SWARMSIM_NN_LAYERS(double)
#undef SWARMSIM_NN_LAYERS

}  // namespace swarmsim::policies::nn
