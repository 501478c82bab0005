// swarmsim video: one episode as an MP4 (experiments/video.hpp), at the episode's clock times --speed.
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/rollout.hpp"
#include "experiments/commands.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"
#include "experiments/video.hpp"

namespace swarmsim::experiments {

namespace {

struct VideoCommand {
  ExperimentOptions exp;
  int agent = 0;
  double speed = 1.0;   // video seconds per simulated second, inverted: 4 = four times faster
  int size = 480;       // px, height of the video (the width is twice that)
  bool progress = true;
  std::string out;
};

constexpr double kMaxFps = 30.0;  // faster clocks keep every k-th tick instead

void video_command(const VideoCommand& c) {
  const Experiment e = load(c.exp);
  auto policy = make_policy(e, e.policy);
  const engine::Model m = compile_model(with_swarm_size_of(e, e.seed), policy->reads_frames(), true, true);
  if (c.agent >= m.n_agents)
    throw engine::ConfigError("--agent " + std::to_string(c.agent) + ": the scene has " + std::to_string(m.n_agents) +
                              " drones");
  const double tick_rate = c.speed / m.cfg.sim.dt_control;  // ticks per video second
  const int every = std::max(1, static_cast<int>(std::ceil(tick_rate / kMaxFps - 1e-9)));
  engine::Batch batch(m, e.seed, 1);
  engine::Data& d = batch[0];
  EpisodeFilm film(d, c.agent, c.size, c.speed);
  FfmpegWriter video(c.out, film.width(), film.height(), tick_rate / every);
  policy->begin(m, batch.all());
  int frames = 0;
  const int ticks_per_s = std::max(1, static_cast<int>(std::lround(1.0 / m.cfg.sim.dt_control)));
  // Filmed between observe and advance: the state, frames and boxes the policy acts on.
  const engine::ActFn act = [&](std::span<engine::Data* const> live) {
    policy->act(m, live);
    if (d.step % every == 0) {
      video.write(film.frame(m, d));
      ++frames;
    }
    if (c.progress && d.step % ticks_per_s == 0)  // once per simulated second
      std::fprintf(stderr, "\r[video] t = %.0f / %.0f s, %d frames", d.t, m.cfg.sim.t_max, frames);
  };
  engine::rollout(m, batch, act);
  video.finish();
  if (c.progress) std::fprintf(stderr, "\n");
  std::printf("%s: %d frames at %.4g fps (%.1f s of episode, x%g), seed %llu: %s\n", c.out.c_str(), frames,
              tick_rate / every, d.t, c.speed, static_cast<unsigned long long>(d.seed),
              d.success ? "success" : d.metrics.crashes ? "crashed" : "did not finish");
}

}  // namespace

void add_video_command(CLI::App& app) {
  auto v = std::make_shared<VideoCommand>();
  auto* cmd = app.add_subcommand("video", "an episode as an MP4: top view, one drone's gray and depth frames");
  add_experiment_options(cmd, v->exp);
  cmd->add_option("--agent", v->agent, "drone whose camera is shown")->check(CLI::NonNegativeNumber);
  cmd->add_option("--speed", v->speed, "faster-than-real-time factor (1 = the episode's clock)")
      ->check(CLI::Range(0.01, 1000.0));
  cmd->add_option("--size", v->size, "video height in px (even; the width is twice it)")
      ->check(CLI::Range(32, 4096));
  cmd->add_flag("!--no-progress", v->progress, "no progress line on stderr");
  cmd->add_option("--out", v->out, "output file (.mp4)")->required();
  cmd->callback([v] {
    if (v->size % 2) throw engine::ConfigError("--size " + std::to_string(v->size) + ": must be even (yuv420p)");
    video_command(*v);
  });
}

}  // namespace swarmsim::experiments
