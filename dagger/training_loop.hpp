// `swarmsim train`: the DAgger rounds of paper Algorithm 1 with checkpoints.
//   round 0            collect iteration 0 with the expert (D = D_expert)
//   round r = 1..N     train on D = iter_0 .. iter_{r-1}, then collect iteration r with that student
//   round N + 1        train on everything: the final student (DIR/student.weights)
// After every round DIR/checkpoint.yaml (written atomically) names the rounds done and the
// weights file; --resume continues after the last complete round, and with a larger
// `iterations` extends the run, finished or not, to what a run started with that many would have
// done (the rounds so far are the same in both). Nothing else needs saving:
// every random draw is keyed by (seed, iteration, episode, agent, tick), and the Trainer restarts
// Adam at every fit() (its moments are not part of a checkpoint by design), so a resumed run
// repeats exactly what an uninterrupted one would have done.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "dagger/recorder.hpp"
#include "dagger/dagger_config.hpp"
#include "engine/model.hpp"
#include "expert/expert_config.hpp"
#include "policies/nn/trainer.hpp"
#include "policies/student_config.hpp"
#include "policies/weights.hpp"

namespace swarmsim::dagger {

struct TrainSetup {
  const engine::Model* model = nullptr;  // compiled with policy_reads_frames = true
  expert::ExpertConfig expert;
  policies::StudentConfig student;
  DaggerConfig dagger;
  std::string experiment_yaml;  // resolved experiment (DIR/config.yaml)
  std::string dagger_yaml;      // resolved DAgger file (DIR/dagger.yaml)
  int threads = 1;              // training threads (the result does not depend on it)
  policies::EpochFn after_epoch;  // progress inside each training (optional)
  std::function<void(int round, const RecordProgress&)> during_collection;  // progress inside each collection (optional)
};

struct RoundReport {
  int round = 0;                   // 0 .. iterations + 1
  int rounds = 0;                  // iterations + 2
  bool trained = false;
  policies::TrainReport train;     // when trained
  bool collected = false;
  RecordStats collect;            // when collected
  long long aggregate = 0;         // agent-steps in D after the round
  double train_s = 0, collect_s = 0, io_s = 0;  // wall time of the round's parts
};
using ProgressFn = std::function<void(const RoundReport&)>;

// DIR/checkpoint.yaml.
struct Checkpoint {
  int rounds_done = 0;       // rounds 0 .. rounds_done - 1 are complete
  int weights_round = 0;     // the round whose training made `weights` (0: none yet)
  std::string weights;       // latest weights file ("" before the first training round)
  std::string digest;        // its weights_digest
};

// A run in `out` after its completed rounds: the checkpoint, the aggregate D of its datasets and
// the latest weights, each checked against the others and against this setup. A fresh folder
// gets config.yaml and dagger.yaml; one holding a run needs `resume`. train_dagger starts here.
struct RunState {
  Checkpoint ckpt;
  std::vector<policies::Sequence> aggregate;
  std::optional<policies::Weights> weights;
  long long samples = 0;  // agent-steps in `aggregate`
};
RunState open_run(const TrainSetup& setup, const std::string& out, bool resume);

// Runs the rounds into `out` (or continues them with `resume`); returns the final weights.
// Throws engine::ConfigError when `out` already holds a run and resume is false, when a resumed
// run's configuration differs (other than a larger `iterations`), or when a dataset or checkpoint file is unreadable.
policies::Weights train_dagger(const TrainSetup& setup, const std::string& out, bool resume,
                               const ProgressFn& progress = {});

// A student trained on every dataset of an earlier run in `data_dir` (iter_0, iter_1, ... as far
// as they go) with this setup's training settings, no collection: to compare losses, weightings or
// architectures on the same data. Fresh weights, or fine-tuned from `start` when given. Writes
// OUT/student.weights, OUT/config.yaml, OUT/dagger.yaml and OUT/refit.yaml (the data folder, its
// file count, the start's digest or "fresh"); `out` must not hold a run yet.
struct RefitReport {
  int iterations = 0;              // dataset files trained on
  long long aggregate = 0;         // agent-steps in them
  policies::TrainReport train;
};
policies::Weights refit_student(const TrainSetup& setup, const std::string& data_dir, const std::string& out,
                                const policies::Weights* start = nullptr, RefitReport* report = nullptr);

// XXH3-128 of the parameters and normalisation, 32 hex digits (the reproducibility check).
std::string weights_digest(const policies::Weights& w);

}  // namespace swarmsim::dagger
