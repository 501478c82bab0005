// bench: step throughput of an experiment's own scene, one JSON line per run on stdout.
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "experiments/commands.hpp"
#include "experiments/throughput.hpp"

namespace swarmsim::experiments {

namespace {

struct BenchCommand {
  ExperimentOptions exp;
  Workload work;
  int repeat = 3;
  int warmup = 1;
  bool compare_full = false;  // alternate each run with one of whole gray frames
};

}  // namespace

void add_bench_command(CLI::App& app) {
  auto b = std::make_shared<BenchCommand>();
  auto* cmd = app.add_subcommand(
      "bench", "step throughput: one JSON line per run (agent-steps/s, real-time factor, stage shares)");
  add_experiment_options(cmd, b->exp, /*with_policy=*/false);
  cmd->add_option("--policy", b->work.policy,
                  "goal | flocking | expert | student (random weights) | student:WEIGHTS | rl:ACTOR")
      ->capture_default_str();
  cmd->add_option("--steps", b->work.steps, "ticks per run, each run from the same reset")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--agents", b->work.agents, "synthetic grid of N starts (0 = the scene's starts)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_flag("--expert-labels", b->work.expert_labels, "the expert also plans every agent (DAgger labelling)");
  cmd->add_option("--repeat", b->repeat, "timed runs")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--warmup", b->warmup, "untimed runs first")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_flag("--compare-full", b->compare_full,
                "alternate every run with the same run on whole gray frames (sensors.gray_frame=full)");
  cmd->callback([b] {
    // --episodes is the lockstep batch here, not the experiment's episode count.
    b->work.episodes = b->exp.episodes.value_or(1);
    // The full step renders for every policy; --set sensors.render=auto measures without frames.
    b->exp.overrides.insert(b->exp.overrides.begin(), "sensors.render=always");
    std::vector<std::unique_ptr<StepBench>> benches;
    benches.push_back(std::make_unique<StepBench>(load(b->exp), b->work));
    if (b->compare_full) {
      ExperimentOptions full = b->exp;
      full.overrides.push_back("sensors.gray_frame=full");
      benches.push_back(std::make_unique<StepBench>(load(full), b->work));
    }
    for (auto& bench : benches)
      for (int k = 0; k < b->warmup; ++k) bench->run();
    // Interleaved, so a neighbour's load falls on both alike.
    std::vector<double> wall(benches.size(), 0.0);
    for (int k = 0; k < b->repeat; ++k)
      for (std::size_t v = 0; v < benches.size(); ++v) {
        const Figures f = benches[v]->run();
        wall[v] += f.wall_s;
        nlohmann::json j = benches[v]->report(f);
        j["run"] = k;
        std::cout << j.dump() << std::endl;
      }
    if (b->compare_full) std::cout << nlohmann::json{{"speedup_vs_full", wall[1] / wall[0]}}.dump() << std::endl;
  });
}

}  // namespace swarmsim::experiments
