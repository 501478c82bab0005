#include "policies/nn/network.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/config_io.hpp"
#include "engine/data.hpp"
#include "engine/rng.hpp"

namespace swarmsim::policies::nn {

namespace {

template <class T>
using CMapVec = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;

[[noreturn]] void shape_error(const std::string& what) {
  throw engine::ConfigError("student: " + what);
}

// Runs an MLP of Linear + LeakyReLU layers, keeping every output.
template <class T>
void mlp_forward(const T* p, const std::vector<Linear>& layers, const Mat<T>& x, T slope,
                 std::vector<Mat<T>>& outs, Product mode) {
  outs.resize(layers.size());
  for (std::size_t i = 0; i < layers.size(); ++i) {
    layers[i].forward(p, i == 0 ? x : outs[i - 1], outs[i], mode);
    leaky_relu(outs[i], slope);
  }
}

// Backward of mlp_forward; dy is consumed, dx (if non-null) receives dLoss/dx.
template <class T>
void mlp_backward(const T* p, T* g, const std::vector<Linear>& layers, const Mat<T>& x, T slope,
                  const std::vector<Mat<T>>& outs, Mat<T> dy, std::type_identity_t<Mat<T>>* dx) {
  for (std::size_t i = layers.size(); i-- > 0;) {
    leaky_relu_backward(outs[i], slope, dy);
    Mat<T> dprev;
    const bool need = i > 0 || dx;
    layers[i].backward(p, g, i == 0 ? x : outs[i - 1], dy, need ? &dprev : nullptr);
    if (i == 0) {
      if (dx) *dx = std::move(dprev);
    } else {
      dy = std::move(dprev);
    }
  }
}

std::vector<Linear> make_mlp(int in, const std::vector<int>& sizes, ParamAllocator& a) {
  std::vector<Linear> layers;
  for (int s : sizes) {
    layers.emplace_back(in, s, a);
    in = s;
  }
  return layers;
}

}  // namespace

void Network::add_init(std::size_t offset, std::size_t count, std::size_t fan_in, double gain) {
  init_.push_back({offset, count, fan_in, gain});
}

Network::Network(const StudentConfig& cfg, double output_scale) : cfg_(cfg), output_scale_(output_scale) {
  if (cfg.tcn_dilations.empty()) shape_error("tcn_dilations must not be empty");
  ParamAllocator a;
  const double he = std::sqrt(2.0);  // He gain for (leaky) ReLU layers
  auto linear_init = [&](const Linear& l, double gain) { add_init(l.w, l.fan_in() * l.out, l.fan_in(), gain); };

  det_ = make_mlp(box_features(cfg), cfg.det_layers, a);
  det_pool_ = cfg.det_pool == DetPool::kSum ? Pool::kSum : cfg.det_pool == DetPool::kMax ? Pool::kMax : Pool::kMean;
  det_fc_ = Linear(det_.empty() ? box_features(cfg) : det_.back().out, cfg.det_fc, a);

  depth_in_ = {1, cfg.depth_height, cfg.depth_width};
  stem_ = Conv2D(1, cfg.depth_stem, 3, 2, a);
  add_init(stem_.w, stem_.fan_in() * stem_.out, stem_.fan_in(), he);
  ImageShape s = stem_.output(depth_in_);
  for (int c : cfg.depth_blocks) {
    dw_shape_.push_back(s);
    dw_.emplace_back(s.channels, 3, 2, a);
    add_init(dw_.back().w, dw_.back().fan_in() * s.channels, dw_.back().fan_in(), he);
    s = dw_.back().output(s);
    pw_.emplace_back(s.channels, c, a);
    linear_init(pw_.back(), he);
    s.channels = c;
  }
  dw_shape_.push_back(s);
  if (s.height < 1 || s.width < 1) shape_error("depth frame too small for the depth CNN");
  int ch = s.channels * s.height;  // a width position carries a whole image column
  for (int c : cfg.depth_conv1d) {
    conv1d_.emplace_back(ch, c, cfg.depth_conv1d_kernel, 1, false, a);
    add_init(conv1d_.back().w, conv1d_.back().fan_in() * c, conv1d_.back().fan_in(), he);
    ch = c;
  }
  depth_fc_ = Linear(ch * s.width, cfg.depth_fc, a);

  imu_ = make_mlp(imu_inputs(cfg), cfg.imu_layers, a);
  imu_fc_ = Linear(imu_.empty() ? imu_inputs(cfg) : imu_.back().out, cfg.imu_fc, a);
  for (auto* l : {&det_, &imu_})
    for (const Linear& x : *l) linear_init(x, he);
  for (const Linear* l : {&det_fc_, &depth_fc_, &imu_fc_}) linear_init(*l, he);

  int in = feature_size();
  int max_lag = 0;
  for (int d : cfg.tcn_dilations) {
    tcn_conv_.emplace_back(in, cfg.tcn_channels, cfg.tcn_kernel, d, true, a);
    add_init(tcn_conv_.back().w, tcn_conv_.back().fan_in() * cfg.tcn_channels,
             tcn_conv_.back().fan_in(), he);
    tcn_norm_.emplace_back(cfg.tcn_channels, a);
    gains_.push_back(tcn_norm_.back().w);
    tcn_has_res_.push_back(in != cfg.tcn_channels);
    tcn_res_.push_back(tcn_has_res_.back() ? Linear(in, cfg.tcn_channels, a) : Linear());
    if (tcn_has_res_.back()) linear_init(tcn_res_.back(), 1.0);
    ring_offset_.push_back(0);
    max_lag = std::max(max_lag, (cfg.tcn_kernel - 1) * d);
    in = cfg.tcn_channels;
  }
  ring_ = max_lag + 1;
  std::size_t off = 0;
  for (std::size_t i = 0; i < tcn_conv_.size(); ++i) {
    ring_offset_[i] = off;
    off += std::size_t(ring_) * tcn_conv_[i].in;
  }
  history_size_ = off;

  head_ = make_mlp(in, cfg.head_layers, a);
  for (const Linear& l : head_) linear_init(l, he);
  out_ = Linear(head_.empty() ? in : head_.back().out, kActionSize, a);
  linear_init(out_, 0.1);  // start in tanh's linear range
  size_ = a.size;
}

int Network::window() const {
  int w = 1;
  for (const Conv1D& c : tcn_conv_) w += (c.kernel - 1) * c.dilation;
  return w;
}

double Network::macs_per_step(int boxes) const {
  double m = 0;
  for (const Linear& l : det_) m += double(l.in) * l.out * boxes;
  m += double(det_fc_.in) * det_fc_.out;
  ImageShape o = stem_.output(depth_in_);
  m += double(o.height) * o.width * stem_.fan_in() * stem_.out;
  for (std::size_t i = 0; i < dw_.size(); ++i) {
    o = dw_[i].output(dw_shape_[i]);
    m += double(o.height) * o.width * o.channels * dw_[i].fan_in();
    m += double(o.height) * o.width * pw_[i].in * pw_[i].out;
  }
  for (const Conv1D& c : conv1d_) m += double(dw_shape_.back().width) * c.fan_in() * c.out;
  m += double(depth_fc_.in) * depth_fc_.out;
  for (const Linear& l : imu_) m += double(l.in) * l.out;
  m += double(imu_fc_.in) * imu_fc_.out;
  for (std::size_t i = 0; i < tcn_conv_.size(); ++i) {
    m += double(tcn_conv_[i].fan_in()) * tcn_conv_[i].out;
    if (tcn_has_res_[i]) m += double(tcn_res_[i].in) * tcn_res_[i].out;
  }
  for (const Linear& l : head_) m += double(l.in) * l.out;
  m += double(out_.in) * out_.out;
  return m;
}

template <class T>
void Network::init(std::uint64_t seed, T* p) const {
  std::fill(p, p + size_, T(0));
  for (std::size_t k = 0; k < init_.size(); ++k) {
    const engine::RngKey key{seed, k, 0, engine::Stream::kUser};
    const double sd = init_[k].gain / std::sqrt(double(init_[k].fan_in));
    for (std::size_t i = 0; i < init_[k].count; ++i)
      p[init_[k].offset + i] = T(sd * engine::normal(key, i));
  }
  for (std::size_t off : gains_) std::fill(p + off, p + off + cfg_.tcn_channels, T(1));
}

template <class T>
void Network::encode(const T* p, const Inputs<T>& in, Tape<T>& t, Product mode) const {
  const T slope = T(cfg_.leaky_slope);
  const int n = in.columns;
  // Detections: shared layers on every valid box, pooled over each frame's boxes.
  mlp_forward(p, det_, in.boxes, slope, t.det, mode);
  segment_pool(det_pool_, det_.empty() ? in.boxes : t.det.back(), in.box_offsets, t.det_pool);
  det_fc_.forward(p, t.det_pool, t.det_out, mode);
  leaky_relu(t.det_out, slope);
  // Depth.
  stem_.forward(p, in.depth, depth_in_, n, t.stem_cols, t.stem, mode);
  leaky_relu(t.stem, slope);
  t.dw.resize(dw_.size());
  t.pw.resize(dw_.size());
  for (std::size_t i = 0; i < dw_.size(); ++i) {
    dw_[i].forward(p, i == 0 ? t.stem : t.pw[i - 1], dw_shape_[i], n, t.dw[i]);
    leaky_relu(t.dw[i], slope);
    pw_[i].forward(p, t.dw[i], t.pw[i], mode);
    leaky_relu(t.pw[i], slope);
  }
  const ImageShape& last = dw_shape_.back();
  t.conv1d.resize(conv1d_.size() + 1);
  image_to_width_sequence(dw_.empty() ? t.stem : t.pw.back(), last, n, t.conv1d[0]);
  for (std::size_t i = 0; i < conv1d_.size(); ++i) {
    conv1d_[i].forward(p, t.conv1d[i], n, t.conv1d[i + 1], mode);
    leaky_relu(t.conv1d[i + 1], slope);
  }
  flatten_positions(t.conv1d.back(), last.width, t.depth_flat);
  depth_fc_.forward(p, t.depth_flat, t.depth_out, mode);
  leaky_relu(t.depth_out, slope);
  // IMU.
  mlp_forward(p, imu_, in.imu, slope, t.imu, mode);
  imu_fc_.forward(p, imu_.empty() ? in.imu : t.imu.back(), t.imu_out, mode);
  leaky_relu(t.imu_out, slope);
  t.features.resize(feature_size(), n);
  t.features << t.det_out, t.depth_out, t.imu_out;
}

template <class T>
void Network::encode_backward(const T* p, T* g, const Inputs<T>& in, Tape<T>& t,
                              const Mat<T>& df) const {
  const T slope = T(cfg_.leaky_slope);
  const int n = in.columns;
  // IMU.
  Mat<T> d = df.middleRows(det_fc_.out + depth_fc_.out, imu_fc_.out);
  leaky_relu_backward(t.imu_out, slope, d);
  Mat<T> dx;
  imu_fc_.backward(p, g, imu_.empty() ? in.imu : t.imu.back(), d, imu_.empty() ? nullptr : &dx);
  if (!imu_.empty()) mlp_backward(p, g, imu_, in.imu, slope, t.imu, std::move(dx), nullptr);
  // Depth.
  d = df.middleRows(det_fc_.out, depth_fc_.out);
  leaky_relu_backward(t.depth_out, slope, d);
  depth_fc_.backward(p, g, t.depth_flat, d, &dx);
  const ImageShape& last = dw_shape_.back();
  unflatten_positions(dx, last.width, d);
  for (std::size_t i = conv1d_.size(); i-- > 0;) {
    leaky_relu_backward(t.conv1d[i + 1], slope, d);
    conv1d_[i].backward(p, g, t.conv1d[i], n, d, &dx);
    d = std::move(dx);
  }
  width_sequence_to_image(d, last, n, dx);
  d = std::move(dx);
  for (std::size_t i = dw_.size(); i-- > 0;) {
    leaky_relu_backward(t.pw[i], slope, d);
    pw_[i].backward(p, g, t.dw[i], d, &dx);
    d = std::move(dx);
    leaky_relu_backward(t.dw[i], slope, d);
    dw_[i].backward(p, g, i == 0 ? t.stem : t.pw[i - 1], dw_shape_[i], n, d, &dx);
    d = std::move(dx);
  }
  leaky_relu_backward(t.stem, slope, d);
  stem_.backward(p, g, t.stem_cols, depth_in_, n, d, nullptr);
  // Detections.
  d = df.topRows(det_fc_.out);
  leaky_relu_backward(t.det_out, slope, d);
  det_fc_.backward(p, g, t.det_pool, d, &dx);
  if (!det_.empty()) {
    Mat<T> dboxes;
    segment_pool_backward(det_pool_, t.det.back(), dx, in.box_offsets, dboxes);
    if (dboxes.cols() > 0) mlp_backward(p, g, det_, in.boxes, slope, t.det, std::move(dboxes), nullptr);
  }
}

template <class T>
void Network::block_post(const T* p, int i, const Mat<T>& x, Tape<T>& t, Product mode) const {
  auto& b = t.tcn[i];
  Mat<T> y;
  tcn_norm_[i].forward(p, b.z, b.xhat, b.inv_std, y);
  relu(y);
  b.r = y;
  if (b.mask.size() > 0) y.array() *= b.mask.array();
  if (tcn_has_res_[i]) {
    Mat<T> res;
    tcn_res_[i].forward(p, x, res, mode);
    b.y = y + res;
  } else {
    b.y = y + x;
  }
}

template <class T>
void Network::head_forward(const T* p, const Mat<T>& h, Tape<T>& t, Product mode) const {
  mlp_forward(p, head_, h, T(cfg_.leaky_slope), t.head, mode);
  out_.forward(p, head_.empty() ? h : t.head.back(), t.out, mode);
  tanh_forward(t.out);
  t.out *= T(output_scale_);
}

template <class T>
void Network::forward(const T* p, const Batch<T>& b, Tape<T>& t) const {
  encode(p, b.in, t, Product::kBatched);
  t.tcn.resize(tcn_conv_.size());
  const double keep = 1.0 - cfg_.dropout;
  for (std::size_t i = 0; i < tcn_conv_.size(); ++i) {
    const Mat<T>& x = i == 0 ? t.features : t.tcn[i - 1].y;
    auto& blk = t.tcn[i];
    tcn_conv_[i].forward(p, x, b.sequences, blk.z);
    if (b.train && cfg_.dropout > 0) {
      blk.mask.resize(cfg_.tcn_channels, b.in.columns);
      for (int tick = 0; tick < b.ticks; ++tick)
        for (int s = 0; s < b.sequences; ++s) {
          const engine::RngKey key{b.dropout_seed, b.seq_id[s],
                                   (b.dropout_epoch << 32) | std::uint64_t(b.tick0[s] + tick),
                                   engine::Stream::kDropout};
          for (int c = 0; c < cfg_.tcn_channels; ++c)
            blk.mask(c, tick * b.sequences + s) =
                engine::uniform(key, i * cfg_.tcn_channels + c) < keep ? T(1.0 / keep) : T(0);
        }
    } else {
      blk.mask.resize(0, 0);
    }
    block_post(p, int(i), x, t, Product::kBatched);
  }
  head_forward(p, t.tcn.back().y, t, Product::kBatched);
}

template <class T>
void Network::backward(const T* p, T* g, const Batch<T>& b, Tape<T>& t, const Mat<T>& dout) const {
  const T slope = T(cfg_.leaky_slope);
  // Head: out = output_scale * tanh(z).
  Mat<T> d = dout * T(output_scale_);
  Mat<T> unit = t.out / T(output_scale_);
  tanh_backward(unit, d);
  const Mat<T>& h = t.tcn.back().y;
  Mat<T> dx;
  out_.backward(p, g, head_.empty() ? h : t.head.back(), d, &dx);
  if (!head_.empty()) mlp_backward(p, g, head_, h, slope, t.head, std::move(dx), &dx);
  // TCN, last block first; dx is dLoss/d(block output).
  for (std::size_t i = tcn_conv_.size(); i-- > 0;) {
    auto& blk = t.tcn[i];
    const Mat<T>& x = i == 0 ? t.features : t.tcn[i - 1].y;
    Mat<T> dres;
    if (tcn_has_res_[i]) tcn_res_[i].backward(p, g, x, dx, &dres);
    else dres = dx;
    if (blk.mask.size() > 0) dx.array() *= blk.mask.array();
    relu_backward(blk.r, dx);
    Mat<T> dz;
    tcn_norm_[i].backward(p, g, blk.xhat, blk.inv_std, dx, dz);
    Mat<T> dxin;
    tcn_conv_[i].backward(p, g, x, b.sequences, dz, &dxin);
    dx = dxin + dres;
  }
  encode_backward(p, g, b.in, t, dx);
}

template <class T>
void Network::step(const T* p, const Inputs<T>& in, std::span<T* const> history,
                   std::span<const int> tick, Tape<T>& t) const {
  encode(p, in, t, Product::kPerColumn);
  t.tcn.resize(tcn_conv_.size());
  const int n = in.columns;
  for (std::size_t i = 0; i < tcn_conv_.size(); ++i) {
    const Conv1D& conv = tcn_conv_[i];
    const Mat<T>& x = i == 0 ? t.features : t.tcn[i - 1].y;
    Mat<T> stacked(Eigen::Index(conv.kernel) * conv.in, n);
    for (int c = 0; c < n; ++c) {
      T* ring = history[c] + ring_offset_[i];
      Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(ring + std::size_t(tick[c] % ring_) * conv.in,
                                                      conv.in) = x.col(c);
      for (int j = 0; j < conv.kernel; ++j) {
        const int past = tick[c] - (conv.kernel - 1 - j) * conv.dilation;
        auto dst = stacked.block(Eigen::Index(j) * conv.in, c, conv.in, 1);
        if (past < 0) dst.setZero();  // causal zero padding before the episode's first tick
        else dst = CMapVec<T>(ring + std::size_t(past % ring_) * conv.in, conv.in);
      }
    }
    conv.step(p, stacked, t.tcn[i].z);
    t.tcn[i].mask.resize(0, 0);
    block_post(p, int(i), x, t, Product::kPerColumn);
  }
  head_forward(p, t.tcn.back().y, t, Product::kPerColumn);
}

#define SWARMSIM_NN_NETWORK(T)                                                                    \
  template void Network::init<T>(std::uint64_t, T*) const;                                        \
  template void Network::forward<T>(const T*, const Batch<T>&, Tape<T>&) const;                   \
  template void Network::backward<T>(const T*, T*, const Batch<T>&, Tape<T>&, const Mat<T>&)      \
      const;                                                                                      \
  template void Network::step<T>(const T*, const Inputs<T>&, std::span<T* const>,                 \
                                 std::span<const int>, Tape<T>&) const;

SWARMSIM_NN_NETWORK(float)
SWARMSIM_NN_NETWORK(double)
#undef SWARMSIM_NN_NETWORK

}  // namespace swarmsim::policies::nn
