// The student network of paper 2.1 (ARCHITECTURE.md, Student) on the layers of nn/layers.hpp:
//   detections -> per-box shared layers -> mean, sum or max over the frame's valid boxes -> FC
//   depth      -> 3x3 stride-2 stem -> depthwise-separable blocks -> 1-D conv along the width -> FC
//   IMU        -> MLP -> FC
//   concat per tick -> TCN of residual TemporalBlocks (causal dilated conv, LayerNorm, ReLU,
//   dropout, + residual) -> MLP head -> 3 -> tanh * output_scale.
// The TCN's receptive field is its window (1 + (k-1) * sum(dilations) ticks), so a sequence
// evaluated at once (training) and tick by tick with per-agent histories (inference) agree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/data.hpp"
#include "policies/nn/layers.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::policies::nn {

// Entries of the vector the IMU branch reads: the engine's IMU + reference vector (kImuSize), then
// the altitude (m) when StudentConfig::altitude_input is on.
inline int imu_inputs(const StudentConfig& cfg) { return engine::kImuSize + (cfg.altitude_input ? 1 : 0); }

inline constexpr int kBearingFeatures = 5;  // direction (3) and extent (2) of a box
// Features per box the detection branch reads (student.det_features).
inline int box_features(const StudentConfig& cfg) {
  return cfg.det_features == DetFeatures::kBearing ? kBearingFeatures : engine::kBoxSize;
}
inline constexpr int kActionSize = 3;

// Normalised inputs for `columns` agent-ticks. In a training batch the columns are time-major
// (column = tick * sequences + sequence); at inference one column per agent.
template <class T>
struct Inputs {
  int columns = 0;
  Mat<T> boxes;                  // (box features x total boxes) valid boxes of every column, in column order
  std::vector<int> box_offsets;  // (columns + 1) boxes of column c: [box_offsets[c], [c+1])
  Mat<T> depth;                  // (1 x columns * h * w) pooled depth frames, row-major each
  Mat<T> imu;                    // (imu_inputs x columns)
};

// Training batch: `sequences` chunks of `ticks` ticks; dropout keyed per (sequence id, tick).
template <class T>
struct Batch {
  Inputs<T> in;
  int sequences = 0;
  int ticks = 0;
  bool train = false;                  // dropout on
  std::uint64_t dropout_seed = 0;      // TrainConfig::seed
  std::uint64_t dropout_epoch = 0;     // new masks every epoch
  std::vector<std::uint64_t> seq_id;   // (sequences) index of the source sequence
  std::vector<int> tick0;              // (sequences) source tick of position 0
};

// Every intermediate a backward pass needs (one per thread).
template <class T>
struct Tape {
  std::vector<Mat<T>> det;        // per-box layer outputs
  Mat<T> det_pool, det_out;
  Mat<T> stem_cols, stem;         // im2col of the input, stem output
  std::vector<Mat<T>> dw, pw;     // per depthwise-separable block
  std::vector<Mat<T>> conv1d;     // [0] = width sequence of the last map, then each layer's output
  Mat<T> depth_flat, depth_out;
  std::vector<Mat<T>> imu;        // MLP layer outputs
  Mat<T> imu_out;
  Mat<T> features;                // (det_fc + depth_fc + imu_fc) x columns
  struct Block {
    Mat<T> z, xhat, r, mask, y;   // conv output, normalised, ReLU, dropout mask, block output
    RowVec<T> inv_std;
  };
  std::vector<Block> tcn;
  std::vector<Mat<T>> head;       // MLP head layer outputs
  Mat<T> out;                     // (3 x columns) m/s
};

class Network {
 public:
  // Throws engine::ConfigError when the sizes do not make a network (e.g. frame too small).
  Network(const StudentConfig& cfg, double output_scale);

  const StudentConfig& config() const { return cfg_; }
  double output_scale() const { return output_scale_; }
  std::size_t size() const { return size_; }  // parameters
  int window() const;                         // TCN receptive field, ticks
  int feature_size() const { return det_fc_.out + depth_fc_.out + imu_fc_.out; }
  // Multiply-adds of one agent-step at inference with `boxes` detections.
  double macs_per_step(int boxes) const;

  // He-normal weights from engine/rng.hpp keyed by seed; zero biases; unit LayerNorm gains.
  template <class T>
  void init(std::uint64_t seed, T* p) const;

  // Whole sequences at once; tape.out = actions (m/s).
  template <class T>
  void forward(const T* p, const Batch<T>& b, Tape<T>& tape) const;
  // Accumulates dLoss/dparams into g from dLoss/dout (3 x columns).
  template <class T>
  void backward(const T* p, T* g, const Batch<T>& b, Tape<T>& tape, const Mat<T>& dout) const;

  // Inference, one tick per agent: history[c] is agent c's ring of past TCN inputs
  // (history_size() values, zeroed at the start of an episode), tick[c] its ticks so far.
  // An agent's output does not depend on the other columns (Product::kPerColumn).
  std::size_t history_size() const { return history_size_; }
  template <class T>
  void step(const T* p, const Inputs<T>& in, std::span<T* const> history,
            std::span<const int> tick, Tape<T>& tape) const;

 private:
  template <class T>
  void encode(const T* p, const Inputs<T>& in, Tape<T>& t, Product mode) const;
  template <class T>
  void encode_backward(const T* p, T* g, const Inputs<T>& in, Tape<T>& t, const Mat<T>& df) const;
  template <class T>
  void block_post(const T* p, int i, const Mat<T>& x, Tape<T>& t, Product mode) const;  // LN, ReLU, +res
  template <class T>
  void head_forward(const T* p, const Mat<T>& h, Tape<T>& t, Product mode) const;

  struct InitSpec {
    std::size_t offset, count, fan_in;
    double gain;  // std = gain * sqrt(1 / fan_in)
  };
  void add_init(std::size_t offset, std::size_t count, std::size_t fan_in, double gain);

  StudentConfig cfg_;
  double output_scale_;
  ImageShape depth_in_;
  std::vector<Linear> det_;
  Pool det_pool_ = Pool::kMean;
  Linear det_fc_;
  Conv2D stem_;
  std::vector<DepthwiseConv2D> dw_;
  std::vector<Linear> pw_;
  std::vector<ImageShape> dw_shape_;  // input shape of each depthwise block, then the final map
  std::vector<Conv1D> conv1d_;
  Linear depth_fc_;
  std::vector<Linear> imu_;
  Linear imu_fc_;
  std::vector<Conv1D> tcn_conv_;
  std::vector<LayerNorm> tcn_norm_;
  std::vector<Linear> tcn_res_;        // 1x1 projection where a block changes width
  std::vector<bool> tcn_has_res_;
  std::vector<std::size_t> ring_offset_;  // per block, into an agent's history
  int ring_ = 1;                          // ticks kept per block input
  std::vector<Linear> head_;
  Linear out_;
  std::vector<InitSpec> init_;
  std::vector<std::size_t> gains_;        // LayerNorm gain offsets (initialised to 1)
  std::size_t size_ = 0;
  std::size_t history_size_ = 0;
};

}  // namespace swarmsim::policies::nn
