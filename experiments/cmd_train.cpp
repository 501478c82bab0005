// swarmsim train DAGGER.yaml --out DIR [--resume | --refit RUN [--init W]]: DAgger (paper Algorithm 1, dagger/).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "dagger/training_loop.hpp"
#include "experiments/commands.hpp"
#include "experiments/resources.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;

namespace {

struct TrainCommand {
  std::string file;                      // DAGGER.yaml
  std::vector<std::string> overrides;    // --set: experiment keys, after the file's `set` list
  std::vector<std::string> params;       // --param: keys of the DAgger file itself
  std::string out;
  bool resume = false;
  std::string refit;                     // --refit: an earlier run whose datasets to train on
  std::string init;                      // --init: weights the refit starts from (else fresh)
  int threads = 0;
  bool yes = false;                      // --yes
};

// "trained E epochs on S samples, loss L (val V, best epoch B) T s"
std::string fit_summary(const policies::TrainReport& t, long long samples, double seconds) {
  const int best = std::max(0, t.best_epoch);
  char buf[160];
  std::snprintf(buf, sizeof buf, "trained %d epochs on %lld samples, loss %.4f (val %.4f, best epoch %d) %.0f s",
                t.epochs, samples, t.train_loss.empty() ? 0.0 : t.train_loss[best],
                t.val_loss.empty() ? 0.0 : t.val_loss[best], t.best_epoch, seconds);
  return buf;
}

std::string progress_line(const dagger::RoundReport& r) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "[train] round %d/%d:", r.round, r.rounds - 1);
  if (r.trained)
    n += std::snprintf(buf + n, sizeof buf - n, " %s;",
                       fit_summary(r.train, r.aggregate - (r.collected ? r.collect.agent_steps : 0), r.train_s).c_str());
  if (r.collected) {
    const auto& c = r.collect;
    n += std::snprintf(buf + n, sizeof buf - n,
                       " collected %d episodes, %lld samples, student executed %.1f%%, success %d/%d, "
                       "expert failures %lld, %.0f s (render %.0f, expert %.0f, student %.0f, dynamics %.0f, io %.1f);",
                       c.episodes, c.agent_steps, 100.0 * double(c.student_steps) / double(std::max(1LL, c.agent_steps)),
                       c.successes, c.episodes, c.expert_failures, r.collect_s, c.observe_s, c.expert_s,
                       c.student_s, c.advance_s, r.io_s);
  }
  std::snprintf(buf + n, sizeof buf - n, " aggregate %lld samples", r.aggregate);
  return buf;
}

void run_train(const TrainCommand& c) {
  YAML::Node root = engine::load_yaml_file(c.file);
  for (const auto& p : c.params) engine::apply_override(root, p);
  auto dc = engine::read_config<dagger::DaggerConfig>(root, c.file);
  if (dc.experiment.empty()) throw engine::ConfigError(c.file + ": key 'experiment': missing");
  fs::path exp_file = dc.experiment;
  if (exp_file.is_relative()) exp_file = fs::path(c.file).parent_path() / exp_file;
  dc.set.insert(dc.set.end(), c.overrides.begin(), c.overrides.end());
  if (c.threads > 0) omp_set_num_threads(c.threads);
  const Experiment e = load_experiment(exp_file.string(), dc.set);
  require_one_swarm_size(e, "swarmsim train");
  if (c.refit.empty()) check_resources(estimate_train(e, dc), c.yes);
  const engine::Model m = compile_model(e, /*policy_reads_frames=*/true, /*gray_read=*/false);

  dagger::TrainSetup setup;
  setup.model = &m;
  setup.expert = e.expert;
  setup.student = e.student;
  setup.dagger = dc;
  setup.experiment_yaml = resolved_yaml(e);
  setup.dagger_yaml = engine::write_config(dc);
  setup.threads = omp_get_max_threads();
  setup.after_epoch = [epochs = dc.epochs](const policies::TrainReport& t) {
    std::fprintf(stderr, "[train]   epoch %d/%d: loss %.4f (val %.4f) %.0f s\n", t.epochs, epochs, t.train_loss.back(),
                 t.val_loss.back(), t.seconds);
  };
  setup.during_collection = [rounds = dc.iterations + 1](int round, const dagger::RecordProgress& p) {
    std::fprintf(stderr, "[train] round %d/%d: collecting seeds %llu-%llu, %d of %d episodes done: %.1f s simulated, "
                 "%d live, %.0f s wall\n", round, rounds, static_cast<unsigned long long>(p.first_seed),
                 static_cast<unsigned long long>(p.last_seed), p.episodes_done, p.episodes, p.t, p.live, p.wall);
  };
  if (!c.refit.empty() && c.resume) throw engine::ConfigError("--refit and --resume exclude each other");
  if (!c.init.empty() && c.refit.empty()) throw engine::ConfigError("--init needs --refit");
  std::optional<policies::Weights> start;
  if (!c.init.empty()) start = policies::load_weights(c.init, &setup.student);
  const auto t0 = std::chrono::steady_clock::now();
  std::ofstream log;
  const auto w = [&] {
    if (c.refit.empty())
      return dagger::train_dagger(setup, c.out, c.resume, [&](const dagger::RoundReport& r) {
        const std::string line = progress_line(r);
        std::fprintf(stderr, "%s\n", line.c_str());
        if (!log.is_open()) log.open(fs::path(c.out) / "progress.txt", std::ios::app);
        log << line << "\n" << std::flush;
      });
    dagger::RefitReport r;
    policies::Weights refit = dagger::refit_student(setup, c.refit, c.out, start ? &*start : nullptr, &r);
    const std::string from = start ? " from " + c.init + " (" + dagger::weights_digest(*start) + ")" : "";
    std::fprintf(stderr, "[train] refit on %d dataset files of %s%s: %s\n", r.iterations, c.refit.c_str(),
                 from.c_str(), fit_summary(r.train, r.aggregate, r.train.seconds).c_str());
    return refit;
  }();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "student: " << (fs::path(c.out) / "student.weights").string()
            << "\nweights digest: " << dagger::weights_digest(w) << "\nwall time: " << wall << " s\n";
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto c = std::make_shared<TrainCommand>();
  auto* cmd = app.add_subcommand("train", "train a student with DAgger (expert rollouts, then rounds of train / collect)");
  cmd->add_option("dagger", c->file, "DAgger YAML file")->required();
  cmd->add_option("--out", c->out, "output folder (datasets, checkpoints, student.weights)")->required();
  cmd->add_option("--set", c->overrides, "override an experiment key: dotted.key=value (repeatable)");
  cmd->add_option("--param", c->params, "override a key of the DAgger file: key=value (repeatable)");
  cmd->add_flag("--resume", c->resume, "continue the run in --out after its last complete round; with a larger "
                "--param iterations=N, extend it (finished or not) by more DAgger rounds");
  cmd->add_option("--refit", c->refit,
                  "no collection: train a student (fresh, or from --init) on the datasets of the earlier run in this folder");
  cmd->add_option("--init", c->init, "with --refit: fine-tune these student weights instead of starting fresh");
  cmd->add_option("--threads", c->threads, "OpenMP threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--yes", c->yes, "start even when the time estimate exceeds a week");
  cmd->callback([c] { run_train(*c); });
}

}  // namespace swarmsim::experiments
