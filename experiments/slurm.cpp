#include "experiments/slurm.hpp"

namespace swarmsim::experiments {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurm_script(const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# Written by `swarmsim sweep --slurm`; submit with: sbatch " + o.log_dir + "/sweep.sbatch\n";
  s += "# Each array task runs the cells i with i mod " + std::to_string(o.tasks) +
       " == its index; finished cells are skipped, so resubmitting resumes.\n";
  s += "#SBATCH --job-name=" + o.job_name + "\n";
  s += "#SBATCH --array=0-" + std::to_string(o.tasks - 1) + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  s += "#SBATCH --output=" + o.log_dir + "/slurm-%A_%a.out\n";
  for (const auto& x : o.extra) s += "#SBATCH " + x + "\n";
  s += "set -euo pipefail\n";
  s += "cd " + shell_quote(o.workdir) + "\n";
  s += "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-" + std::to_string(o.cpus_per_task) + "}\"\n";
  s += "exec";
  for (const auto& a : o.command) {
    s += ' ';
    s += shell_quote(a);
  }
  s += "\n";
  s += "# When the array has finished: swarmsim collect " + o.log_dir + "\n";
  return s;
}

}  // namespace swarmsim::experiments
