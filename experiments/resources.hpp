// Up-front checks of what a valid but absurd request would cost: memory (frames x drones x
// parallel episodes, trajectories kept until the end, a DAgger aggregate) is refused when it
// exceeds the machine's, and a run whose lower-bound time is more than a week needs --yes.
#pragma once

#include <string>

#include "dagger/dagger_config.hpp"
#include "experiments/experiment.hpp"

namespace swarmsim::experiments {

struct RunEstimate {
  double bytes = 0;        // peak memory: the largest part (cells and rounds run one after another)
  std::string bytes_what;  // what that memory holds, for the message
  double seconds = 0;      // lower bound on the wall time on this machine (parts add up)
  std::string seconds_what;
  RunEstimate& operator+=(const RunEstimate& o);
};

// Memory of the parallel episodes' frames and state plus the trajectories kept in memory, and the
// wall time of the integrator alone (the cheapest stage) for every agent-step.
RunEstimate estimate_run(const Experiment& e);
// The frames and state of `envs` episodes stepped together (Python's VecEnv): memory only, since
// a learner decides how long it steps them.
RunEstimate estimate_envs(const Experiment& e, int envs);
// A DAgger run: its collection episodes, and the aggregate dataset held for training.
RunEstimate estimate_train(const Experiment& e, const dagger::DaggerConfig& dc);

// Physical memory of this machine, bytes.
double machine_memory();

// ConfigError "this needs X GiB ...; the machine has Y GiB" when the memory does not fit, and
// "... at least N days ...; pass --yes" when the time exceeds a week and `confirmed` is false.
void check_resources(const RunEstimate& need, bool confirmed);

}  // namespace swarmsim::experiments
