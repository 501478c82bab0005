// swarmsim sweep: expand a sweep file and run this shard's cells, each into DIR/<cell>/, skipping
// the cells already finished with the same config (or copying them from --reuse folders); or write
// the Slurm array script for it.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "engine/atomic_file.hpp"
#include "experiments/collect.hpp"
#include "experiments/commands.hpp"
#include "experiments/resources.hpp"
#include "experiments/results.hpp"
#include "experiments/runner.hpp"
#include "experiments/shard.hpp"
#include "experiments/slurm.hpp"
#include "experiments/sweep.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;

namespace {

struct SweepCommand {
  std::string file;                    // SWEEP.yaml
  std::string out;                     // --out
  std::vector<std::string> overrides;  // --set, applied to every cell
  std::string shard;                   // --shard K/N
  std::string cells;                   // --cells REGEX on cell names
  std::vector<std::string> reuse;      // --reuse, folders searched for finished cells to copy
  int threads = 0;                     // --threads
  bool dry_run = false;                // --dry-run
  bool yes = false;                    // --yes
  bool slurm = false;                  // --slurm
  int slurm_tasks = 0;                 // --slurm-tasks, 0 = one per cell (at most 1000)
  std::string slurm_time;              // --slurm-time
  std::vector<std::string> slurm_options;  // --slurm-option
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The stored config, read by this build, is the cell's: it was written by an older build that had
// fewer keys, and the keys added since are at their defaults (which leave results unchanged).
bool resolves_the_same(const fs::path& stored, const std::string& resolved) {
  try {
    return resolved_yaml(load_experiment(stored.string())) == resolved;
  } catch (const engine::ConfigError&) {  // a key this build no longer has, or a value out of its range
    return false;
  }
}

// Finished = the stored config is the one this cell resolves to and every episode is in metrics.json.
std::string cell_status(const fs::path& dir, const Experiment& e) {
  if (!fs::exists(dir / "metrics.json") || !fs::exists(dir / "digest.txt")) return "todo";
  const std::string resolved = resolved_yaml(e);
  if (read_text(dir / "config.yaml") != resolved && !resolves_the_same(dir / "config.yaml", resolved)) return "stale";
  try {
    if (static_cast<int>(read_metrics_json((dir / "metrics.json").string()).size()) == e.episodes) return "done";
  } catch (const engine::ConfigError&) {
  }
  return "todo";
}

// The finished cells one or two levels below the folders (a sweep's out folder, or a folder of
// them), by their config as this build resolves it: each stored config is read once per sweep.
std::map<std::string, fs::path> finished_cells(const std::vector<std::string>& roots) {
  std::map<std::string, fs::path> found;
  for (const auto& root : roots) {
    const auto opts = fs::directory_options::skip_permission_denied;
    for (auto it = fs::recursive_directory_iterator(root, opts); it != fs::recursive_directory_iterator(); ++it) {
      if (it.depth() >= 1) it.disable_recursion_pending();
      const fs::path config = it->path() / "config.yaml";
      if (!it->is_directory() || !fs::exists(config)) continue;
      try {
        const Experiment stored = load_experiment(config.string());
        if (cell_status(it->path(), stored) == "done") found.emplace(resolved_yaml(stored), it->path());
      } catch (const engine::ConfigError&) {  // a config this build cannot read is not reusable
      }
    }
  }
  return found;
}

// The copy is made the way a run writes its folder: config first, digest and metrics last, each
// atomically, so an interrupted copy leaves a cell that reruns.
void copy_cell(const fs::path& from, const fs::path& to, const Experiment& e) {
  begin_result_folder(to.string(), resolved_yaml(e));
  for (const auto& f : fs::directory_iterator(from)) {
    const std::string name = f.path().filename().string();
    if (!f.is_regular_file() || name.ends_with(".tmp")) continue;
    if (name == "config.yaml" || name == "metrics.json" || name == "digest.txt" || name == "cell.json" ||
        name == "error.txt")
      continue;
    engine::write_file_atomic((to / name).string(), read_text(f.path()));
  }
  engine::write_file_atomic((to / "digest.txt").string(), read_text(from / "digest.txt"));
  engine::write_file_atomic((to / "metrics.json").string(), read_text(from / "metrics.json"));
}

void write_slurm(const SweepCommand& c, const Sweep& s, int selected) {
  SlurmOptions o;
  o.job_name = "swarmsim-" + name_piece(s.name);
  o.tasks = std::min(selected, c.slurm_tasks > 0 ? c.slurm_tasks : 1000);
  o.cpus_per_task = c.threads > 0 ? c.threads : 1;
  o.time = c.slurm_time;
  o.extra = c.slurm_options;
  o.workdir = fs::current_path().string();
  o.log_dir = fs::absolute(c.out).lexically_normal().string();
  o.command = {fs::read_symlink("/proc/self/exe").string(), "sweep", fs::absolute(c.file).lexically_normal().string(),
               "--out", o.log_dir};
  for (const auto& x : c.overrides) o.command.insert(o.command.end(), {"--set", x});
  for (const auto& r : c.reuse) o.command.insert(o.command.end(), {"--reuse", fs::absolute(r).lexically_normal().string()});
  if (!c.cells.empty()) o.command.insert(o.command.end(), {"--cells", c.cells});
  fs::create_directories(o.log_dir);
  const std::string path = o.log_dir + "/sweep.sbatch";
  engine::write_file_atomic(path, slurm_script(o));
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::cout << "wrote " << path << " (" << o.tasks << " array tasks for " << selected << " cells)\n"
            << "submit:  sbatch " << path << "\n"
            << "then:    swarmsim collect " << o.log_dir << "\n";
}

void run_sweep(const SweepCommand& c) {
  const Sweep s = load_sweep(c.file, c.overrides);
  std::vector<const SweepCell*> cells;
  std::regex filter;
  try {
    filter = std::regex(c.cells.empty() ? ".*" : c.cells);
  } catch (const std::regex_error& e) {
    throw engine::ConfigError("--cells '" + c.cells + "': bad regular expression: " + e.what());
  }
  for (const auto& cell : s.cells)
    if (std::regex_search(cell.name, filter)) cells.push_back(&cell);
  if (cells.empty()) throw engine::ConfigError(c.file + ": no cell matches --cells '" + c.cells + "'");
  // Every cell is checked before anything runs, so a typo fails all shards at once.
  std::vector<Experiment> experiments;
  RunEstimate cost;
  for (const auto* cell : cells) {
    experiments.push_back(load_cell(s, *cell));
    cost += estimate_run(experiments.back());
  }
  if (!c.dry_run) check_resources(cost, c.yes);
  if (c.slurm) return write_slurm(c, s, static_cast<int>(cells.size()));

  const MpiSession mpi;
  const Shard shard = c.shard.empty() ? environment_shard(std::getenv, mpi) : parse_shard(c.shard);
  if (c.threads > 0) omp_set_num_threads(c.threads);

  // The job list.
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(cells.size()); ++i)
    if (shard.owns(i)) mine.push_back(i);
  std::ostringstream list;
  list << "sweep " << s.file << ": " << s.cells.size() << " cells";
  if (cells.size() != s.cells.size()) list << ", " << cells.size() << " match --cells";
  list << "; shard " << shard.index << "/" << shard.count << " has " << mine.size();
  if (!s.base.empty()) list << ", base " << s.base;
  list << ", out " << c.out << "\n";
  std::vector<std::string> status(cells.size());
  std::vector<std::optional<fs::path>> source(cells.size());
  const auto reusable = finished_cells(c.reuse);
  for (const int i : mine) {
    const fs::path dir = fs::path(c.out) / cells[i]->name;
    status[i] = cell_status(dir, experiments[i]);
    list << "  [" << cells[i]->index << "] " << cells[i]->name << "  " << status[i];
    // Episodes are deterministic, so a finished cell with this config holds this cell's results.
    const auto hit = status[i] == "done" ? reusable.end() : reusable.find(resolved_yaml(experiments[i]));
    if (hit != reusable.end()) list << ", copy of " << (source[i] = hit->second)->string();
    list << "\n";
  }
  std::cout << list.str() << std::flush;
  if (c.dry_run) return;

  int ran = 0, skipped = 0, copied = 0;
  std::vector<std::string> failed;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const int i = mine[k];
    const SweepCell& cell = *cells[i];
    const fs::path dir = fs::path(c.out) / cell.name;
    char head[64];
    std::snprintf(head, sizeof head, "[sweep %zu/%zu]", k + 1, mine.size());
    if (status[i] == "done") {
      std::fprintf(stderr, "%s %s: skipped, already complete\n", head, cell.name.c_str());
      ++skipped;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      fs::create_directories(dir);
      fs::remove(dir / "error.txt");
      write_cell_json(dir.string(), s.file, cell.index, cell.name, cell.keys);
      if (source[i]) {
        copy_cell(*source[i], dir, experiments[i]);
        std::fprintf(stderr, "%s %s: copied from %s (same config)\n", head, cell.name.c_str(), source[i]->c_str());
        ++copied;
        continue;
      }
      const auto episodes = run_into(experiments[i], dir.string(), experiments[i].trajectories, cell.name);
      int successes = 0;
      for (const auto& e : episodes) successes += e.metrics.success;
      std::fprintf(stderr, "%s %s: done, %d/%zu episodes succeeded, %.1f s\n", head, cell.name.c_str(), successes,
                   episodes.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      ++ran;
    } catch (const std::exception& e) {
      // One broken cell (say, missing student weights) must not stop the rest of the sweep.
      engine::write_file_atomic((dir / "error.txt").string(), std::string(e.what()) + "\n");
      std::fprintf(stderr, "%s %s: FAILED: %s\n", head, cell.name.c_str(), e.what());
      failed.push_back(cell.name);
    }
  }
  std::fprintf(stderr, "[sweep] shard %d/%d: %d ran, %d copied, %d skipped, %zu failed\n", shard.index, shard.count,
               ran, copied, skipped, failed.size());
  mpi.barrier();
  if (!failed.empty()) {
    std::string names;
    for (const auto& f : failed) names += " " + f;
    throw CommandFailed(std::to_string(failed.size()) + " cell(s) failed (see their error.txt):" + names, 1);
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto c = std::make_shared<SweepCommand>();
  auto* cmd = app.add_subcommand("sweep", "run a sweep's cells (this shard's) into DIR/<cell>/; reruns resume");
  cmd->add_option("sweep", c->file, "sweep YAML file (base, set, grid, zip)")->required();
  cmd->add_option("--out", c->out, "output folder, one subfolder per cell")->required();
  cmd->add_option("--set", c->overrides, "override a key in every cell: dotted.key=value (repeatable)");
  cmd->add_option("--shard", c->shard,
                  "run cells i with i mod N == K (default: Slurm array task and/or MPI rank, else 0/1)");
  cmd->add_option("--cells", c->cells, "only cells whose name matches this regular expression");
  cmd->add_option("--reuse", c->reuse,
                  "copy a cell instead of running it when a finished cell with the same config is one or two "
                  "levels below this folder (repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--threads", c->threads, "OpenMP threads per cell (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--dry-run", c->dry_run, "list the cells and their state, run nothing");
  cmd->add_flag("--yes", c->yes, "start even when the time estimate of the cells exceeds a week");
  cmd->add_flag("--slurm", c->slurm, "write DIR/sweep.sbatch (a Slurm array over the cells) and exit");
  cmd->add_option("--slurm-tasks", c->slurm_tasks, "array size (default: one task per cell, at most 1000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--slurm-time", c->slurm_time, "time limit per array task, e.g. 01:00:00");
  cmd->add_option("--slurm-option", c->slurm_options, "extra #SBATCH line, e.g. --partition=short (repeatable)");
  cmd->callback([c] { run_sweep(*c); });
}

}  // namespace swarmsim::experiments
