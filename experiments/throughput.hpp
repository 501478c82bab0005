// Step throughput (issue 8), shared by `swarmsim bench` and bench/bench_step.cpp: the lockstep
// tick of engine::tick() with a clock around each stage, and the workload it runs on.
// Every run starts from the same state: engine::reset(m, d, seed + k) and policy->begin()
// (Data is move-only, so a saved copy is not an option; reset rebuilds the start exactly).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "experiments/experiment.hpp"
#include "expert/expert_policy.hpp"
#include "policies/policy.hpp"

namespace swarmsim::experiments {

enum Stage { kRender, kPerception, kPolicy, kDynamics, kExpert, kBookkeeping, kStageCount };
inline constexpr std::array<const char*, kStageCount> kStageNames{
    "render", "perception", "policy", "dynamics", "expert", "bookkeeping"};

// Seconds per stage. Wall: a parallel region's wall time split between the stages it runs in
// proportion to their thread-seconds, so fork-join and imbalance land on the stage they slow.
// CPU: thread CPU time summed over threads, blind to preemption by other processes (the
// machine is shared) and to idle threads (imbalance). Expert solver processes are not counted.
struct StageTimes {
  std::array<double, kStageCount> seconds{};  // s, wall
  std::array<double, kStageCount> cpu{};      // s, thread CPU
  double idle_estimate = 0;                   // s, the same work on an idle machine (makespan)
  double total() const;                       // s, wall
  double cpu_total() const;                   // s, thread CPU
  StageTimes& operator+=(const StageTimes& o);
};

// Wall time of `items` (CPU seconds each) handed out in order to the first free of `threads`
// threads, as OpenMP's schedule(dynamic, 1) does on an otherwise idle machine.
double makespan(std::span<const double> items, int threads);
double thread_cpu_s();  // s, CPU time of the calling thread

// Seconds per stage of one thread in one parallel region (own cache line each).
struct alignas(64) ThreadTimes {
  std::array<double, kStageCount> wall{};  // s
  std::array<double, kStageCount> cpu{};   // s, thread CPU
};

struct Workload {
  std::string policy = "flocking";  // goal | flocking | expert | student (random weights) | student:WEIGHTS
  bool expert_labels = false;       // the expert also plans every agent every tick (DAgger labels)
  int agents = 0;                   // 0: the scene's own starts; else grid_starts(scene, agents)
  int episodes = 1;                 // episodes stepped together in lockstep
  int steps = 10;                   // ticks per run, every run from the same reset
};

// n starts in rows of up to 10, 2.5 m apart, centred on the scene's own starts and stacked away
// from the first migration point (so a larger swarm sees the same world, not other obstacles).
std::vector<engine::Triple> grid_starts(const engine::Scene& scene, int n);

// One run's figures.
struct Figures {
  double wall_s = 0;       // s, the timed ticks only
  double cpu_s = 0;        // s, CPU time of this process (all threads) over the timed ticks
  double worker_cpu_s = 0; // s, CPU time of the expert's solver processes over the run
  long agent_steps = 0;    // agent-ticks of live episodes
  double sim_s = 0;        // s, simulated seconds summed over episodes
  StageTimes times;
  int crashes = 0;         // crashed agents at the end of the run (their dynamics are skipped)
};

class StepBench {
 public:
  // Compiles the experiment's model (with w.agents synthetic starts) and builds the policies.
  StepBench(const Experiment& e, const Workload& w);

  void reset();                // every episode k back to seed + k; policies begin() again
  void tick(StageTimes& t);    // one lockstep tick of the live episodes, stage times added to t
  Figures run();               // reset(), then w.steps ticks (reset untimed)

  const engine::Model& model() const { return m_; }
  const Workload& workload() const { return w_; }
  std::span<engine::Data> episodes() { return episodes_; }
  policies::Policy& policy() { return *policy_; }
  // Multiply-adds per agent-step of the student network with no detections (0: not a student).
  double student_macs() const { return student_macs_; }

  // One JSON object: agent_steps_per_s, real_time_factor, shares, isa, threads, frames, ...
  nlohmann::json report(const Figures& f) const;

 private:
  Experiment e_;
  Workload w_;
  engine::Model m_;
  std::unique_ptr<policies::Policy> policy_;
  std::unique_ptr<expert::ExpertPolicy> labeller_;  // only with w.expert_labels
  bool policy_is_expert_ = false;
  double student_macs_ = 0;
  std::vector<engine::Data> episodes_;
  std::vector<engine::Data*> live_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<ThreadTimes> threads_;    // per-thread stage clocks of one parallel region
  std::vector<double> items_;           // s, CPU time per work item of one parallel region
};

}  // namespace swarmsim::experiments
