// The vectorised DAgger recorder (paper Algorithm 1, ARCHITECTURE.md, DAgger): many episodes in
// lockstep; every tick renders all agents, runs the student as one batch over every agent of
// every live episode, asks the expert for every agent's plan, executes per the mixing rule and
// stores (o, a_exp) for every agent-step.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "dagger/dagger_config.hpp"
#include "engine/data.hpp"
#include "engine/model.hpp"
#include "expert/expert_policy.hpp"
#include "policies/nn/sample.hpp"
#include "policies/policy.hpp"

namespace swarmsim::dagger {

// Whoever labels the agent-steps: the NMPC expert in production, a stub in tests.
class Labeller {
 public:
  virtual ~Labeller() = default;
  virtual void begin(const engine::Model& m, std::span<engine::Data* const> episodes) = 0;
  // plans[e][i] for every agent of every live episode.
  virtual std::vector<std::vector<expert::Plan>> plan(const engine::Model& m,
                                                      std::span<engine::Data* const> live) = 0;
};

class ExpertLabeller final : public Labeller {
 public:
  explicit ExpertLabeller(expert::ExpertPolicy& expert) : expert_(expert) {}
  void begin(const engine::Model& m, std::span<engine::Data* const> episodes) override {
    expert_.begin(m, episodes);
  }
  std::vector<std::vector<expert::Plan>> plan(const engine::Model& m,
                                              std::span<engine::Data* const> live) override {
    return expert_.plan(m, live);
  }

 private:
  expert::ExpertPolicy& expert_;
};

// One agent's track of one episode.
struct Demo {
  int episode = 0;                          // index within the iteration
  int agent = 0;
  std::uint64_t seed = 0;                   // the episode's seed
  bool success = false;                     // the episode's outcome
  policies::Sequence seq;                   // observations and expert labels per tick
  std::vector<std::uint8_t> executed_expert;  // (seq.ticks) 1 = the expert's action was flown
};

struct RecordStats {
  int episodes = 0;
  int successes = 0;
  long long agent_steps = 0;      // recorded (o, a_exp) pairs
  long long student_steps = 0;    // of which the student's action was executed
  long long expert_failures = 0;  // expert solves that fell back
  double observe_s = 0;           // s, wall: the tick's render and perception stages
  double student_s = 0;           // s, student batch inference
  double expert_s = 0;            // s, expert plans (worker pool)
  double record_s = 0;            // s, mixing rule + encoding + storing
  double advance_s = 0;           // s, the tick's dynamics and bookkeeping (contacts, metrics)
  void add(const RecordStats& o);
};

struct Recorded {
  std::vector<Demo> demos;  // ordered by (episode, agent)
  RecordStats stats;
};

// Where a collection stands, for a progress line: a forest round runs for many minutes.
struct RecordProgress {
  int episodes_done = 0;   // finished, over every batch so far
  int episodes = 0;        // in the request
  std::uint64_t first_seed = 0, last_seed = 0;  // of the batch in flight
  double t = 0;            // s, simulated time of the batch in flight
  int live = 0;            // its episodes still flying
  double wall = 0;         // s, since the batch started
};
using RecordProgressFn = std::function<void(const RecordProgress&)>;

struct RecordRequest {
  std::span<const std::uint64_t> seeds;  // one episode per seed
  int parallel_episodes = 8;             // episodes per lockstep batch
  int iteration = 0;                     // 0: the expert executes everything
  double beta = 1.0;                     // P(expert) under the beta rule
  MixConfig mix;
  RecordProgressFn progress;             // optional: called every `progress_every` s of wall time
  double progress_every = 30;            // s
};

// `student` may be null only for iteration 0. The model must render (policy_reads_frames).
Recorded record_demonstrations(const engine::Model& m, const policies::StudentConfig& student_cfg,
                               Labeller& labeller, policies::Policy* student, const RecordRequest& req);

}  // namespace swarmsim::dagger
