// A DAgger file (`swarmsim train DAGGER.yaml`): which experiment to train in, how the recorder
// mixes student and expert (paper Algorithm 1, or the beta mixture of Ross et al. 2011), and
// how many rounds of train-on-aggregate / collect / aggregate to run. Every default is here.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config_io.hpp"

namespace swarmsim::dagger {

using engine::Range;

// switch: Algorithm 1, the student acts when |a_std - a_exp| < xi and no collision is predicted;
// beta: Ross et al. 2011, the expert acts with probability beta[iteration].
enum class MixRule { kSwitch, kBeta };
constexpr std::array<const char*, 2> enum_names(MixRule) { return {"switch", "beta"}; }

// Who executes each agent-step of a collection round.
struct MixConfig {
  MixRule rule = MixRule::kSwitch;
  double xi = 0.5;                 // m/s, action gap below which the student's action is executed
  double horizon = 1.5;            // s, look-ahead of the collision prediction
  double margin = 0.3;             // m, added to r_body (obstacles, ground) and 2 r_body (drones)
  // P(expert executes) per iteration 1, 2, ... (the last value repeats); iteration 0 is all expert.
  std::vector<double> beta{0.5, 0.25, 0.125};
  template <class V>
  void visit(V& v) {
    v("rule", rule);
    v("xi", xi, Range{0, 100});
    v("horizon", horizon, Range{0, 60});
    v("margin", margin, Range{0, 10});
    v("beta", beta, Range{0, 1});
  }
};

struct DaggerConfig {
  std::string experiment;          // experiment YAML, relative to the DAgger file
  std::vector<std::string> set;    // overrides of the experiment, "dotted.key=value", in order
  std::uint64_t seed = 1000;       // episode k of iteration j runs seed seed + 1000 j + k
  int iterations = 3;              // collection rounds with the student after the expert rollouts
  int initial_episodes = 10;       // iteration 0: pure expert rollouts
  int episodes = 10;               // episodes per later iteration
  int parallel_episodes = 10;      // episodes stepped in lockstep (one student batch)
  int epochs = 20;                 // training epochs per round (replaces student.train.epochs)
  // Each round continues from the previous round's weights (normalisation kept); false: fresh.
  bool warm_start = true;
  // Loss weight of the agent-steps where the expert took over from the student (rounds >= 1),
  // and of the takeover_lead seconds before each: the close calls the student handles worst.
  double takeover_weight = 1;
  double takeover_lead = 0;        // s
  MixConfig mix;
  template <class V>
  void visit(V& v) {
    v("experiment", experiment);
    v("set", set);
    v("seed", seed);
    v("iterations", iterations, Range{0, 999});
    v("initial_episodes", initial_episodes, Range{1, 999});
    v("episodes", episodes, Range{1, 999});
    v("parallel_episodes", parallel_episodes, Range{1, 4096});
    v("epochs", epochs, Range{1, 1e6});
    v("warm_start", warm_start);
    v("takeover_weight", takeover_weight, Range{0, 1e6});
    v("takeover_lead", takeover_lead, Range{0, 60});
    v("mix", mix);
  }
};

// Seed of episode k of iteration j.
inline std::uint64_t episode_seed(const DaggerConfig& c, int iteration, int k) {
  return c.seed + 1000ull * std::uint64_t(iteration) + std::uint64_t(k);
}

// P(expert) of an iteration: 1 for iteration 0, then beta[iteration - 1], the last repeating.
inline double beta_of(const MixConfig& c, int iteration) {
  if (iteration == 0 || c.beta.empty()) return iteration == 0 ? 1.0 : 0.0;
  return c.beta[std::min<std::size_t>(std::size_t(iteration - 1), c.beta.size() - 1)];
}

}  // namespace swarmsim::dagger
