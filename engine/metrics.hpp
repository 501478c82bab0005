// Paper 3.3.1, eqs. (12)-(18): per-tick accumulation and the per-episode figures.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Folds the current state (positions, velocities, N_i(t)) into d.metrics.
void accumulate_metrics(const Model& m, Data& d);

// A drone that failed (failure:), left out of every figure below.
struct FailedAgent {
  int agent = 0;
  double t = 0;      // s, when it failed
  std::string mode;  // failure.mode
};

// A crashed agent: when and into what (a failure analysis without replaying the trajectory).
struct Crash {
  int agent = 0;
  double t = 0;  // s, the inner tick of the contact
  CrashHit hit = CrashHit::kNothing;
};

struct EpisodeMetrics {
  std::optional<double> d_min_obs;  // m, null where the scene has no obstacle metric
  double d_min_uav = 0;             // m
  double d_g = 0;                   // m
  double phi_order = 0;             // 1 = aligned
  double speed = 0;                 // m/s
  bool success = false;
  int crashes = 0;
  std::vector<Crash> crash_log;     // every crashed agent, in the order they crashed
  int policy_failures = 0;          // expert fallbacks
  double sim_time_s = 0;
  std::optional<std::vector<FailedAgent>> failed_agents;  // set when failure.count > 0
};
EpisodeMetrics episode_metrics(const Model& m, const Data& d);

struct MeanStd {
  double mean = 0, std = 0;  // population std over episodes
  int count = 0;             // episodes that had a value
};
MeanStd mean_std(const std::vector<double>& values);

}  // namespace swarmsim::engine
