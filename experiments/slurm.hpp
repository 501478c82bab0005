// `swarmsim sweep --slurm`: an sbatch array script whose tasks each run one shard of the sweep
// (the shard comes from SLURM_ARRAY_TASK_ID/COUNT, see shard.hpp).
#pragma once

#include <string>
#include <vector>

namespace swarmsim::experiments {

struct SlurmOptions {
  std::string job_name;                // --job-name
  int tasks = 1;                       // array size, at most the number of cells
  int cpus_per_task = 1;               // --cpus-per-task, also the OpenMP threads per task
  std::string time;                    // --time limit (empty: the partition's default)
  std::vector<std::string> extra;      // further #SBATCH lines, e.g. "--partition=short"
  std::string workdir;                 // absolute folder the tasks start in
  std::string log_dir;                 // absolute folder for slurm-%A_%a.out
  std::vector<std::string> command;    // argv of the sweep command each task runs (absolute paths)
};

std::string slurm_script(const SlurmOptions& o);

// Single-quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

}  // namespace swarmsim::experiments
