#include "experiments/runner.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>

#include "engine/atomic_file.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "experiments/policy_factory.hpp"
#include "scenes/scene_draw.hpp"

namespace swarmsim::experiments {

engine::Model compile_model(const Experiment& e, bool policy_reads_frames, bool gray_read, bool force_render) {
  engine::EngineConfig cfg = e.engine;
  if (force_render) cfg.sensors.render = engine::RenderMode::kAlways;
  engine::SceneDraw draw;
  if (e.scene.per_episode) draw = [scene = e.scene](std::uint64_t seed) { return scenes::draw_scene(scene, seed); };
  return engine::compile(cfg, e.scene, policy_reads_frames, gray_read || force_render, std::move(draw));
}

Experiment with_swarm_size_of(const Experiment& e, std::uint64_t seed) {
  if (!scenes::draws_swarm_size(e.scene)) return e;
  Experiment one = e;
  one.scene = scenes::with_swarm_size(e.scene, scenes::drawn_swarm_size(e.scene, seed));
  return one;
}

void require_one_swarm_size(const Experiment& e, const std::string& what) {
  if (!scenes::draws_swarm_size(e.scene)) return;
  const auto& c = e.scene.random_starts.count;
  throw engine::ConfigError(e.file + ": key 'scene.random_starts.count': " + what + " steps one swarm size, " +
                            "not a range [" + std::to_string(c.lo) + ", " + std::to_string(c.hi) +
                            "]; fix it, e.g. --set scene.random_starts.count=" + std::to_string(c.hi));
}

namespace {

// The episodes of a run that share one Model: all of them, or one swarm size each when the
// scene draws it. Seeds ascend within a group.
struct EpisodeGroup {
  Experiment experiment;
  std::vector<std::uint64_t> seeds;
};

std::vector<EpisodeGroup> group_by_swarm_size(const Experiment& e) {
  std::map<int, std::vector<std::uint64_t>> seeds;
  for (int k = 0; k < e.episodes; ++k)
    seeds[scenes::drawn_swarm_size(e.scene, e.seed + k)].push_back(e.seed + k);
  std::vector<EpisodeGroup> groups;
  for (auto& [n, s] : seeds) groups.push_back({with_swarm_size_of(e, s.front()), std::move(s)});
  return groups;
}

// "success", "timeout" or the first crash: "crash (agent 2 hit obstacle at 34.0 s)".
std::string outcome(const engine::EpisodeMetrics& m) {
  if (m.success) return "success";
  if (m.crash_log.empty()) return "timeout";
  const engine::Crash& c = m.crash_log.front();
  char buf[96];
  std::snprintf(buf, sizeof buf, "crash (agent %d hit %s at %.1f s)", c.agent, engine::name_of(c.hit), c.t);
  return buf;
}

// Moves episode k's trajectory and drawn scene out of `out` into their files.
void write_episode_files(const std::string& dir, std::uint64_t seed, RunOutput& out, std::size_t k) {
  namespace fs = std::filesystem;
  const std::string id = std::to_string(seed);
  if (k < out.trajectories.size()) {
    engine::write_file_atomic((fs::path(dir) / ("traj_" + id + ".csv")).string(), out.trajectories[k]);
    std::string().swap(out.trajectories[k]);
  }
  if (k < out.scenes.size() && !out.scenes[k].empty()) {
    engine::write_file_atomic((fs::path(dir) / ("scene_" + id + ".yaml")).string(), out.scenes[k]);
    std::string().swap(out.scenes[k]);
  }
}

}  // namespace

RunOutput run_episodes(const Experiment& e, policies::Policy& policy, const RunOptions& opt) {
  using Clock = std::chrono::steady_clock;
  RunOutput out;
  out.episodes.resize(e.episodes);
  if (opt.trajectories) out.trajectories.assign(e.episodes, trajectory_header());
  if (e.scene.per_episode) out.scenes.resize(e.episodes);
  std::vector<std::string> digests(e.episodes);
  int finished = 0;
  for (const EpisodeGroup& group : group_by_swarm_size(e)) {
    const engine::Model m = compile_model(group.experiment, policy.reads_frames(), policy.reads_gray(), opt.frame_digest);
    for (std::size_t first = 0; first < group.seeds.size(); first += e.parallel_episodes) {
      const auto seeds = std::span(group.seeds).subspan(first, std::min<std::size_t>(e.parallel_episodes, group.seeds.size() - first));
      engine::Batch batch(m, seeds);
      std::vector<engine::Digest> frames(seeds.size());
      policy.begin(m, batch.all());
      const auto start = Clock::now();
      auto last_report = start;
      engine::rollout(
          m, batch,
          [&](std::span<engine::Data* const> live) {
            // A lockstep batch finishes its episodes together: say where it is every 30 s.
            if (opt.progress && Clock::now() - last_report > std::chrono::seconds(30)) {
              last_report = Clock::now();
              std::fprintf(stderr, "[%s] seeds %llu-%llu (%d drones), %d of %d episodes done: %.1f s simulated, %zu live, %.0f s wall\n",
                           opt.label.c_str(), static_cast<unsigned long long>(seeds.front()),
                           static_cast<unsigned long long>(seeds.back()), m.n_agents, finished, e.episodes,
                           live[0]->t, live.size(), std::chrono::duration<double>(last_report - start).count());
            }
            policy.act(m, live);
          },
          [&](const engine::Data& d) {
            const int slot = d.slot;
            const auto k = static_cast<std::size_t>(d.seed - e.seed);
            if (opt.trajectories) append_trajectory(out.trajectories[k], m, d);
            if (opt.frame_digest) {
              frames[slot].update(d.gray);
              frames[slot].update(d.depth);
            }
            if (!d.done) return;
            auto& r = out.episodes[k];
            r.seed = d.seed;
            if (m.draw) out.scenes[k] = engine::write_config(d.world->scene);
            r.metrics = engine::episode_metrics(m, d);
            r.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
            r.digest = opt.frame_digest ? engine::combine_digests({d.digest.hex(), frames[slot].hex()})
                                        : d.digest.hex();
            digests[k] = r.digest;
            if (!opt.episode_dir.empty()) write_episode_files(opt.episode_dir, d.seed, out, k);
            ++finished;
            if (opt.progress)
              std::fprintf(stderr, "[%s] episode %d/%d seed %llu: %s, %.1f s simulated, %.1f s wall\n",
                           opt.label.c_str(), finished, e.episodes,
                           static_cast<unsigned long long>(d.seed), outcome(r.metrics).c_str(), d.t, r.wall_time_s);
          });
    }
    if (m.world->render) out.isa = engine::render_isa(*m.world->render);
  }
  out.digest = engine::combine_digests(digests);
  return out;
}

std::vector<EpisodeResult> run_into(const Experiment& e, const std::string& out, bool trajectories,
                                    const std::string& label) {
  auto policy = make_policy(e, e.policy);
  begin_result_folder(out, resolved_yaml(e));
  RunOptions opt;
  opt.trajectories = trajectories;
  opt.label = label;
  opt.episode_dir = out;
  const RunOutput r = run_episodes(e, *policy, opt);
  finish_result_folder(out, r.episodes, r.digest);
  return r.episodes;
}

}  // namespace swarmsim::experiments
