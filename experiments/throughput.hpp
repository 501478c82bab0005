// Step throughput (issue 8), shared by `swarmsim bench` and bench/bench_step.cpp: engine::tick()
// with its stage timer, and the workload it runs on. Every run starts from the same state:
// Batch::reset (episode k from seed + k) and policy->begin() (Data is move-only, so a saved copy
// is not an option; reset rebuilds the start exactly).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/batch.hpp"
#include "engine/model.hpp"
#include "engine/timers.hpp"
#include "experiments/experiment.hpp"
#include "expert/expert_policy.hpp"
#include "policies/policy.hpp"

namespace swarmsim::experiments {

// What the report calls each stage: the engine's stages with the act gap split between the
// policy and the expert labeller.
enum ReportStage { kRender, kPerception, kPolicy, kDynamics, kExpert, kBookkeeping, kReportStages };
inline constexpr std::array<const char*, kReportStages> kReportStageNames{
    "render", "perception", "policy", "dynamics", "expert", "bookkeeping"};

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
  engine::StageTimes times;  // the engine's stages (act: policy and labeller together)
  double expert_s = 0;     // s, wall of the act stage spent by the expert (policy or labeller)
  double expert_cpu_s = 0; // s, the calling thread's CPU of that part
  int crashes = 0;         // crashed agents at the end of the run (their dynamics are skipped)
  double rays = 0;         // gray + depth rays cast over the timed ticks
  Figures& operator+=(const Figures& o);
  // s, wall (or thread CPU) of a reported stage.
  double seconds(ReportStage s) const;
  double cpu(ReportStage s) const;
};

class StepBench {
 public:
  // Compiles the experiment's model (with w.agents synthetic starts) and builds the policies.
  StepBench(const Experiment& e, const Workload& w);

  void reset();                // every episode k back to seed + k; policies begin() again
  Figures run();               // reset(), then w.steps ticks (reset untimed)

  const engine::Model& model() const { return m_; }
  const Workload& workload() const { return w_; }
  engine::Batch& batch() { return *batch_; }
  std::span<engine::Data> episodes() { return batch_->episodes(); }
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
  std::unique_ptr<engine::Batch> batch_;
};

}  // namespace swarmsim::experiments
