// Every `swarmsim` subcommand registers itself on the CLI11 app through one of these.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "experiments/experiment.hpp"

namespace swarmsim::experiments {

// Options shared by the commands that take an experiment file.
struct ExperimentOptions {
  std::string file;                     // EXPERIMENT.yaml
  std::vector<std::string> overrides;   // --set key=value, applied in order
  std::optional<std::uint64_t> seed;    // --seed
  std::optional<int> episodes;          // --episodes
  std::optional<std::string> policy;    // --policy
  int threads = 0;                      // --threads, 0 = OpenMP default
  bool yes = false;                     // --yes: start even when the estimate says it runs for weeks
};
void add_experiment_options(CLI::App* cmd, ExperimentOptions& o, bool with_policy = true);
// Loads the file with every override applied (command-line flags win over --set), sets the
// OpenMP thread count and checks the run's memory and time estimate (experiments/resources.hpp).
Experiment load(const ExperimentOptions& o);

void add_run_commands(CLI::App& app);     // run, eval, digest
void add_render_command(CLI::App& app);   // render
void add_video_command(CLI::App& app);    // video (experiments/cmd_video.cpp)
void add_train_command(CLI::App& app);    // train (experiments/cmd_train.cpp, DAgger)
void add_bench_command(CLI::App& app);    // bench (experiments/cmd_bench.cpp)
void add_sweep_command(CLI::App& app);    // sweep
void add_collect_command(CLI::App& app);  // collect
void add_verify_command(CLI::App& app);   // verify

// A command that ran to the end but failed (cells failed, digests differ): main exits with `code`.
struct CommandFailed : std::runtime_error {
  CommandFailed(const std::string& what, int code) : std::runtime_error(what), code(code) {}
  int code;  // process exit code
};

}  // namespace swarmsim::experiments
