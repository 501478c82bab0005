// Supervised training of the student on expert-labelled sequences (loss of eq. 11) with Adam.
// Sequences are cut into chunks of TrainConfig::chunk_ticks loss-carrying ticks, each preceded by
// up to window-1 context ticks, so every tick's branch features are computed once per chunk and
// shared by all the windows that contain it. A minibatch is split into fixed tasks of
// task_chunks chunks; each task's gradient goes to its own buffer and the buffers are summed in
// task order, so the weights after training are bit-identical for any thread count.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "policies/nn/network.hpp"
#include "policies/nn/sample.hpp"
#include "policies/weights.hpp"

namespace swarmsim::policies {

struct TrainReport {
  int epochs = 0;                   // epochs run (early stop may cut them short)
  int best_epoch = -1;              // epoch whose weights were kept
  std::vector<double> train_loss;   // (epochs) weighted mean loss per agent-step, dropout on
  std::vector<double> val_loss;     // (epochs) weighted mean loss per agent-step, dropout off
  long long samples = 0;            // loss-carrying agent-steps trained on
  double seconds = 0;               // wall time of the training epochs
};
// Called after every epoch with the report so far (a progress line on long trainings).
using EpochFn = std::function<void(const TrainReport&)>;

class Trainer {
 public:
  // A piece of a sequence: loss on ticks [start, start + ticks), inputs from start - context;
  // `mirrored`: inputs and labels as seen in the mirrored world (mirror_observation).
  struct Chunk {
    int seq, start, ticks, context;
    bool mirrored = false;
  };

  // Fresh network: parameters initialised from cfg.train.seed, stats fitted at the first fit().
  // `frames`: the cameras of the data (needed by det_features bearing), kept in weights().
  Trainer(const StudentConfig& cfg, double output_scale, std::optional<Frames> frames = std::nullopt);
  // Continues from saved weights (keeps their normalisation and frames).
  explicit Trainer(Weights w);

  // Trains on `data` (validation split by TrainConfig::val_fraction, per sequence); keeps the
  // weights of the best validation epoch. `threads` OpenMP threads; the result does not depend
  // on it.
  TrainReport fit(std::span<const Sequence> data, int threads, const EpochFn& after_epoch = {});
  // Mean loss per agent-step (weighted by Sequence::weight) with dropout off.
  double evaluate(std::span<const Sequence> data, int threads) const;
  // Network outputs (ticks * 3, m/s) of one whole sequence, dropout off.
  std::vector<float> predict(const Sequence& s) const;

  const Weights& weights() const { return w_; }
  const nn::Network& network() const { return net_; }

 private:
  std::vector<Chunk> chunks(std::span<const Sequence> data, std::span<const int> seqs) const;
  void make_batch(std::span<const Sequence> data, std::span<const Chunk> task, bool train,
                  int epoch, nn::Batch<float>& b) const;
  // Loss summed over the task's loss ticks; adds d(loss * scale)/dparams into g if non-null.
  double task_loss(std::span<const Sequence> data, std::span<const Chunk> task, bool train,
                   int epoch, double scale, float* g, nn::Tape<float>& tape) const;
  double mean_loss(std::span<const Sequence> data, std::span<const Chunk> all, int threads) const;

  Weights w_;
  nn::Network net_;
  BoxFeatures features_;
  bool stats_fitted_ = false;
};

}  // namespace swarmsim::policies
