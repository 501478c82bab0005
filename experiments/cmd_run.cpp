// run, eval and digest: the same episodes, reported three ways.
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "experiments/commands.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/resources.hpp"
#include "experiments/results.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;

void add_experiment_options(CLI::App* cmd, ExperimentOptions& o, bool with_policy) {
  cmd->add_option("experiment", o.file, "experiment YAML file")->required();
  cmd->add_option("--set", o.overrides, "override a config key: dotted.key=value (repeatable)");
  cmd->add_option("--seed", o.seed, "seed of the first episode (episode k runs seed + k)");
  cmd->add_option("--episodes", o.episodes, "number of episodes")->check(CLI::PositiveNumber);
  if (with_policy)
    cmd->add_option("--policy", o.policy, "goal | flocking | expert | student:WEIGHTS | rl:ACTOR");
  cmd->add_option("--threads", o.threads, "OpenMP threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--yes", o.yes, "start even when the time estimate exceeds a week");
}

Experiment load(const ExperimentOptions& o) {
  auto overrides = o.overrides;
  if (o.seed) overrides.push_back("seed=" + std::to_string(*o.seed));
  if (o.episodes) overrides.push_back("episodes=" + std::to_string(*o.episodes));
  if (o.policy) overrides.push_back("policy=" + *o.policy);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  Experiment e = load_experiment(o.file, overrides);
  check_resources(estimate_run(e), o.yes);
  return e;
}

namespace {

struct RunCommand {
  ExperimentOptions exp;
  std::string out;
};

}  // namespace

void add_run_commands(CLI::App& app) {
  auto run = std::make_shared<RunCommand>();
  auto* cmd = app.add_subcommand("run", "run an experiment's episodes and write results into --out");
  add_experiment_options(cmd, run->exp);
  cmd->add_option("--out", run->out, "output folder")->required();
  cmd->callback([run] {
    const Experiment e = load(run->exp);
    run_into(e, run->out, e.trajectories, "run");
  });

  auto eval = std::make_shared<RunCommand>();
  cmd = app.add_subcommand("eval", "evaluate a policy over episodes and print a Table 1 row");
  add_experiment_options(cmd, eval->exp);
  cmd->add_option("--out", eval->out, "output folder")->required();
  cmd->callback([eval] {
    if (!eval->exp.episodes) eval->exp.episodes = 20;
    const Experiment e = load(eval->exp);
    const auto episodes = run_into(e, eval->out, e.trajectories, "eval");
    std::cout << table_header() << table_row(e.scene.name, e.policy, episodes);
  });

  auto digest = std::make_shared<ExperimentOptions>();
  auto frames = std::make_shared<bool>(false);
  cmd = app.add_subcommand("digest", "print the reproducibility digest (xxHash-128 of every state)");
  add_experiment_options(cmd, *digest);
  cmd->add_flag("--frames", *frames, "render every tick and fold the frames into the digest");
  cmd->callback([digest, frames] {
    const Experiment e = load(*digest);
    auto policy = make_policy(e, e.policy);
    RunOptions opt;
    opt.frame_digest = *frames;
    opt.progress = false;
    const RunOutput r = run_episodes(e, *policy, opt);
    std::cout << r.digest;
    if (!r.isa.empty()) std::cout << "  isa=" << r.isa;
    std::cout << "\n";
  });
}

}  // namespace swarmsim::experiments
