// The `student:` section of an experiment: the student network's architecture (paper 2.1,
// ARCHITECTURE.md, Student) and how it is trained. Every default of the student lives here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config_io.hpp"

namespace swarmsim::policies {

using engine::Range;

enum class Loss { kL1, kL2 };
constexpr std::array<const char*, 2> enum_names(Loss) { return {"l1", "l2"}; }
enum class LrSchedule { kConstant, kCosine, kStep };
constexpr std::array<const char*, 3> enum_names(LrSchedule) { return {"constant", "cosine", "step"}; }
enum class DepthPool { kMin, kMean };
constexpr std::array<const char*, 2> enum_names(DepthPool) { return {"min", "mean"}; }
enum class DetFeatures { kBox, kBearing };
constexpr std::array<const char*, 2> enum_names(DetFeatures) { return {"box", "bearing"}; }
enum class DetPool { kMean, kSum, kMax };
constexpr std::array<const char*, 3> enum_names(DetPool) { return {"mean", "sum", "max"}; }

// Adam on the loss of eq. (11); see policies/nn/trainer.hpp.
struct TrainConfig {
  Loss loss = Loss::kL1;            // l1: sum |a_exp - a|; l2: sum (a_exp - a)^2, per agent-step
  double lr = 1e-3;                 // Adam step size at the start of the schedule
  LrSchedule lr_schedule = LrSchedule::kCosine;  // constant | cosine (to lr_min over `epochs`) | step
  double lr_min = 1e-5;             // floor of the cosine schedule
  double lr_step_gamma = 0.5;       // step schedule: lr *= gamma every lr_step_epochs
  int lr_step_epochs = 10;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double clip_norm = 1.0;           // global gradient L2 norm clip; 0 disables
  int epochs = 30;
  int batch_chunks = 16;            // sequence chunks per minibatch
  int chunk_ticks = 32;             // loss-carrying ticks per chunk (plus up to window-1 context)
  int task_chunks = 4;              // chunks per gradient task: the fixed reduction unit
  double val_fraction = 0.1;        // share of sequences held out for validation
  int patience = 5;                 // epochs without validation improvement before stopping
  // Probability that a training chunk is seen mirrored left to right in an epoch (inputs and
  // label, see mirror_observation): the expert and the scenes are symmetric, so this doubles the
  // layouts the student learns from. Validation chunks are never mirrored.
  double mirror = 0;
  std::uint64_t seed = 1;           // keys dropout masks and minibatch order
  template <class V>
  void visit(V& v) {
    v("loss", loss);
    v("lr", lr, Range{1e-8, 1});
    v("lr_schedule", lr_schedule);
    v("lr_min", lr_min, Range{0, 1});
    v("lr_step_gamma", lr_step_gamma, Range{1e-3, 1});
    v("lr_step_epochs", lr_step_epochs, Range{1, 1e6});
    v("beta1", beta1, Range{0, 0.999999});
    v("beta2", beta2, Range{0, 0.99999999});
    v("eps", eps, Range{1e-12, 1});
    v("clip_norm", clip_norm, Range{0, 1e6});
    v("epochs", epochs, Range{1, 1e6});
    v("batch_chunks", batch_chunks, Range{1, 1e6});
    v("chunk_ticks", chunk_ticks, Range{1, 1e6});
    v("task_chunks", task_chunks, Range{1, 1e6});
    v("val_fraction", val_fraction, Range{0, 0.9});
    v("patience", patience, Range{1, 1e6});
    v("mirror", mirror, Range{0, 1});
    v("seed", seed);
  }
};

// Network sizes. Input shapes: depth is pooled from the raw frame to depth_height x depth_width;
// detections are up to K boxes of 4 numbers (det_features: 4 or 5 features each, see
// BoxFeatures in policies/nn/sample.hpp); the IMU vector has engine::kImuSize entries.
struct StudentConfig {
  int depth_height = 32;            // px, depth frame after pooling (the raw frame is pooled down)
  int depth_width = 32;             // px
  DepthPool depth_pool = DepthPool::kMin;  // min keeps the nearest obstacle of a block; mean averages
  double leaky_slope = 0.01;        // LeakyReLU negative slope in the branches and the head
  // box: the detector's [x, y, size_x, size_y]; bearing: the box centre's unit direction and its
  // angular extent, continuous across a panorama's seam (x jumps from 1 to 0 right behind).
  DetFeatures det_features = DetFeatures::kBox;
  std::vector<int> det_layers{32, 64, 128, 128};  // per-box shared layers
  DetPool det_pool = DetPool::kMean;  // mean | sum | max of the per-box features over a frame's boxes
  int det_fc = 128;                 // detection branch output features
  int depth_stem = 16;              // channels of the 3x3 stride-2 stem convolution
  std::vector<int> depth_blocks{32, 32};  // depthwise-separable blocks (3x3 dw stride 2 + 1x1 pw)
  std::vector<int> depth_conv1d{128, 64, 64, 64};  // 1-D conv along the image width of the map
  int depth_conv1d_kernel = 3;      // taps, centred ("same" padding)
  int depth_fc = 128;               // depth branch output features
  std::vector<int> imu_layers{128, 64, 64, 64, 32};
  int imu_fc = 128;                 // IMU branch output features
  // The IMU branch also reads the altitude (m above the ground plane, what a barometer gives):
  // without it the student cannot hold the height its teacher flies at (results/generalisation.md).
  bool altitude_input = false;
  int tcn_channels = 128;           // width of every TemporalBlock
  int tcn_kernel = 2;               // taps of the causal convolutions
  // Receptive field 1 + (tcn_kernel - 1) * sum(dilations) = 10 ticks = the paper's 1 s window.
  std::vector<int> tcn_dilations{1, 2, 2, 2, 2};
  double dropout = 0.1;             // TemporalBlock dropout probability (training only)
  std::vector<int> head_layers{128, 64, 64, 64};  // MLP head, then a linear layer to 3, tanh
  TrainConfig train;
  template <class V>
  void visit(V& v) {
    v("depth_height", depth_height, Range{8, 1024});
    v("depth_width", depth_width, Range{8, 1024});
    v("depth_pool", depth_pool);
    v("leaky_slope", leaky_slope, Range{0, 1});
    v("det_features", det_features);
    v("det_layers", det_layers, Range{1, 4096});
    v("det_pool", det_pool);
    v("det_fc", det_fc, Range{1, 4096});
    v("depth_stem", depth_stem, Range{1, 1024});
    v("depth_blocks", depth_blocks, Range{1, 1024});
    v("depth_conv1d", depth_conv1d, Range{1, 4096});
    v("depth_conv1d_kernel", depth_conv1d_kernel, Range{1, 15});
    v("depth_fc", depth_fc, Range{1, 4096});
    v("imu_layers", imu_layers, Range{1, 4096});
    v("imu_fc", imu_fc, Range{1, 4096});
    v("altitude_input", altitude_input);
    v("tcn_channels", tcn_channels, Range{1, 4096});
    v("tcn_kernel", tcn_kernel, Range{1, 16});
    v("tcn_dilations", tcn_dilations, Range{1, 64});
    v("dropout", dropout, Range{0, 0.9});
    v("head_layers", head_layers, Range{1, 4096});
    v("train", train);
  }
};

}  // namespace swarmsim::policies
