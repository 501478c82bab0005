#include "dagger/training_loop.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "dagger/dataset.hpp"
#include "engine/atomic_file.hpp"
#include "engine/digest.hpp"
#include "expert/expert_policy.hpp"
#include "policies/student.hpp"

namespace swarmsim::dagger {

namespace fs = std::filesystem;
using engine::ConfigError;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_atomic(const fs::path& p, const std::string& text) { engine::write_file_atomic(p.string(), text); }

fs::path weights_file(const std::string& out, int round) {
  return fs::path(out) / "checkpoints" / ("round_" + std::to_string(round) + ".weights");
}

void write_checkpoint(const std::string& out, const Checkpoint& c) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "rounds_done" << YAML::Value << c.rounds_done
    << YAML::Key << "weights_round" << YAML::Value << c.weights_round
    << YAML::Key << "weights" << YAML::Value << c.weights << YAML::Key << "weights_digest"
    << YAML::Value << c.digest << YAML::EndMap;
  write_atomic(fs::path(out) / "checkpoint.yaml", std::string(e.c_str()) + "\n");
}

Checkpoint read_checkpoint(const std::string& file) {
  const YAML::Node n = engine::load_yaml_file(file);
  Checkpoint c;
  try {
    c.rounds_done = n["rounds_done"].as<int>();
    // Checkpoints of earlier versions lack the key; their weights are always the last round's.
    c.weights_round = n["weights_round"] ? n["weights_round"].as<int>() : std::max(0, c.rounds_done - 1);
    c.weights = n["weights"].as<std::string>();
    c.digest = n["weights_digest"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": not a checkpoint written by swarmsim train (" + e.what() + ")");
  }
  return c;
}

// The `iterations` a run in `dagger_file` was started with. Resuming may raise it (extending the
// run) but change nothing else of the DAgger file.
int started_iterations(const fs::path& dagger_file, const TrainSetup& s) {
  const std::string text = read_text(dagger_file);
  if (text == s.dagger_yaml) return s.dagger.iterations;
  auto started = engine::read_config<DaggerConfig>(engine::load_yaml_file(dagger_file.string()), dagger_file.string());
  const int iterations = started.iterations;
  started.iterations = s.dagger.iterations;
  if (engine::write_config(started) != s.dagger_yaml || s.dagger.iterations < iterations)
    throw ConfigError(dagger_file.string() + ": the run was started with another configuration; resume with "
                      "the same files and --set options (only a larger `iterations` may extend it)");
  return iterations;
}

// Makes a run started with `started_with` iterations one of more (s.dagger.iterations): the
// rounds run so far are the same in both. A finished run's last round trained on everything and
// collected nothing; in the longer run that round also collects, so its training is kept.
// Checkpoint first, then the DAgger file: interrupted between the two, the run resumes as before.
void extend_run(const std::string& out, int started_with, const std::string& dagger_yaml, Checkpoint& ckpt) {
  const int rounds_done = std::min(ckpt.rounds_done, started_with + 1);
  if (rounds_done != ckpt.rounds_done) {
    ckpt.rounds_done = rounds_done;
    write_checkpoint(out, ckpt);
  }
  write_atomic(fs::path(out) / "dagger.yaml", dagger_yaml);
}

TakeoverWeighting takeover_weighting(const TrainSetup& s) {
  return {s.dagger.takeover_weight, int(std::lround(s.dagger.takeover_lead / s.model->cfg.sim.dt_control))};
}

// Training continues from `start` when given (its architecture, this setup's training settings);
// either way the student records this experiment's cameras, the ones of its data.
policies::Trainer make_trainer(const TrainSetup& s, const policies::Weights* start) {
  policies::StudentConfig cfg = s.student;
  cfg.train.epochs = s.dagger.epochs;
  const policies::Frames frames = policies::frames_of(s.model->cfg.sensors);
  if (start) {
    policies::Weights w = *start;
    w.config.train = cfg.train;
    w.frames = frames;
    return policies::Trainer(std::move(w));
  }
  return policies::Trainer(cfg, s.model->cfg.limits.v_max, frames);
}

}  // namespace

std::string weights_digest(const policies::Weights& w) {
  engine::Digest d;
  d.update(w.params);
  d.update(policies::pack_stats(w.stats));  // the bytes of the former fixed-size struct: digests hold
  return d.hex();
}

RunState open_run(const TrainSetup& s, const std::string& out, bool resume) {
  const DaggerConfig& dc = s.dagger;
  const fs::path dir(out);
  const fs::path ckpt_file = dir / "checkpoint.yaml";
  fs::create_directories(dir / "checkpoints");

  RunState state;
  Checkpoint& ckpt = state.ckpt;
  if (fs::exists(ckpt_file)) {
    if (!resume)
      throw ConfigError(out + ": already holds a training run (checkpoint.yaml); pass --resume or use another --out");
    ckpt = read_checkpoint(ckpt_file.string());
    if (read_text(dir / "config.yaml") != s.experiment_yaml)
      throw ConfigError((dir / "config.yaml").string() + ": the run was started with another experiment "
                        "configuration; resume with the same files and --set options");
    const int started_with = started_iterations(dir / "dagger.yaml", s);
    if (ckpt.rounds_done < 0 || ckpt.rounds_done > started_with + 2 || ckpt.weights_round > ckpt.rounds_done)
      throw ConfigError(ckpt_file.string() + ": rounds_done out of range");
    // The weights are the file its round wrote, never a path the checkpoint makes up.
    const bool weights_of_round = ckpt.weights_round >= 1 &&
                                  ckpt.weights == fs::relative(weights_file(out, ckpt.weights_round), dir).string();
    if (ckpt.weights_round < 0 || (ckpt.weights_round == 0 ? !ckpt.weights.empty() : !weights_of_round))
      throw ConfigError(ckpt_file.string() + ": weights '" + ckpt.weights + "' is not the file of weights_round " +
                        std::to_string(ckpt.weights_round));
    if (started_with != dc.iterations) extend_run(out, started_with, s.dagger_yaml, ckpt);
  } else {
    write_atomic(dir / "config.yaml", s.experiment_yaml);
    write_atomic(dir / "dagger.yaml", s.dagger_yaml);
  }

  if (ckpt.rounds_done > 0) {
    state.aggregate = load_sequences(out, std::min(ckpt.rounds_done - 1, dc.iterations), takeover_weighting(s));
    for (const auto& q : state.aggregate) state.samples += q.ticks;
  }
  if (!ckpt.weights.empty()) {
    state.weights = policies::load_weights((dir / ckpt.weights).string());
    if (weights_digest(*state.weights) != ckpt.digest)
      throw ConfigError((dir / ckpt.weights).string() + ": digest differs from checkpoint.yaml");
  }
  return state;
}

policies::Weights train_dagger(const TrainSetup& s, const std::string& out, bool resume,
                               const ProgressFn& progress) {
  const DaggerConfig& dc = s.dagger;
  const int rounds = dc.iterations + 2;
  const fs::path dir(out);
  // State after the completed rounds: the aggregate D and the latest weights.
  RunState state = open_run(s, out, resume);
  Checkpoint& ckpt = state.ckpt;
  std::vector<policies::Sequence>& aggregate = state.aggregate;
  std::optional<policies::Weights>& weights = state.weights;
  long long& samples = state.samples;
  const TakeoverWeighting takeovers = takeover_weighting(s);

  std::optional<expert::ExpertPolicy> expert;
  const std::string config_text = "# experiment\n" + s.experiment_yaml + "---\n# dagger\n" + s.dagger_yaml;
  for (int r = ckpt.rounds_done; r < rounds; ++r) {
    RoundReport rep;
    rep.round = r;
    rep.rounds = rounds;
    if (r >= 1 && r > ckpt.weights_round) {
      const auto t0 = Clock::now();
      policies::Trainer trainer = make_trainer(s, dc.warm_start && weights ? &*weights : nullptr);
      rep.train = trainer.fit(aggregate, s.threads, s.after_epoch);
      rep.trained = true;
      weights = trainer.weights();
      rep.train_s = since(t0);
      const auto t1 = Clock::now();
      const fs::path wf = weights_file(out, r);
      policies::save_weights(wf.string(), *weights);
      ckpt.weights = fs::relative(wf, dir).string();
      ckpt.weights_round = r;
      ckpt.digest = weights_digest(*weights);
      rep.io_s += since(t1);
    }
    if (r <= dc.iterations) {
      const auto t0 = Clock::now();
      if (!expert) expert.emplace(s.expert);
      ExpertLabeller labeller(*expert);
      std::optional<policies::StudentPolicy> student;
      if (r >= 1) student.emplace(*weights);
      const int episodes = r == 0 ? dc.initial_episodes : dc.episodes;
      std::vector<std::uint64_t> seeds(episodes);
      for (int k = 0; k < episodes; ++k) seeds[k] = episode_seed(dc, r, k);
      RecordRequest req;
      req.seeds = seeds;
      req.parallel_episodes = dc.parallel_episodes;
      req.iteration = r;
      req.beta = beta_of(dc.mix, r);
      req.mix = dc.mix;
      if (s.during_collection) req.progress = [&](const RecordProgress& p) { s.during_collection(r, p); };
      Recorded got = record_demonstrations(*s.model, s.student, labeller, student ? &*student : nullptr, req);
      rep.collected = true;
      rep.collect = got.stats;
      rep.collect_s = since(t0);
      const auto t1 = Clock::now();
      IterationData data;
      data.iteration = r;
      data.seed = seeds.front();
      data.config = config_text;
      data.depth_height = s.student.depth_height;
      data.depth_width = s.student.depth_width;
      data.demos = std::move(got.demos);
      write_iteration(out, data);
      for (auto& demo : data.demos) {
        weigh_takeovers(demo, r, takeovers);
        samples += demo.seq.ticks;
        aggregate.push_back(std::move(demo.seq));
      }
      rep.io_s += since(t1);
    }
    rep.aggregate = samples;
    ckpt.rounds_done = r + 1;
    write_checkpoint(out, ckpt);
    if (progress) progress(rep);
  }
  if (!weights) throw ConfigError(out + ": the run has no trained weights");
  policies::save_weights((dir / "student.weights").string(), *weights);
  return *weights;
}

policies::Weights refit_student(const TrainSetup& s, const std::string& data_dir, const std::string& out,
                                const policies::Weights* start, RefitReport* report) {
  const fs::path dir(out);
  if (fs::exists(dir / "student.weights"))
    throw ConfigError(out + ": already holds a student (student.weights); use another --out");
  int last = -1;
  while (fs::exists(iteration_file(data_dir, last + 1))) ++last;
  if (last < 0) throw ConfigError(iteration_file(data_dir, 0) + ": dataset file does not exist");
  const std::vector<policies::Sequence> data = load_sequences(data_dir, last, takeover_weighting(s));
  fs::create_directories(dir);
  write_atomic(dir / "config.yaml", s.experiment_yaml);
  write_atomic(dir / "dagger.yaml", s.dagger_yaml);
  YAML::Emitter e;  // what the student was trained on and from
  e << YAML::BeginMap << YAML::Key << "data" << YAML::Value << data_dir << YAML::Key << "dataset_files"
    << YAML::Value << last + 1 << YAML::Key << "start_digest" << YAML::Value
    << (start ? weights_digest(*start) : std::string("fresh")) << YAML::EndMap;
  write_atomic(dir / "refit.yaml", std::string(e.c_str()) + "\n");
  policies::Trainer trainer = make_trainer(s, start);
  RefitReport rep;
  rep.iterations = last + 1;
  for (const auto& q : data) rep.aggregate += q.ticks;
  rep.train = trainer.fit(data, s.threads, s.after_epoch);
  const policies::Weights& w = trainer.weights();
  policies::save_weights((dir / "student.weights").string(), w);
  if (report) *report = rep;
  return w;
}

}  // namespace swarmsim::dagger
