#include "experiments/resources.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "engine/config_io.hpp"
#include "engine/data.hpp"

namespace swarmsim::experiments {

namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
// CPU seconds of one 100 Hz CVODE step of one drone on a fast core: a floor, about half of the
// measured ~4.5 us (bench/results, Raw/cvode), so the estimate never exceeds the real time.
constexpr double kInnerStepSeconds = 2e-6;
// One NMPC solve, the expert's label for one agent-step: a floor (measured 5-20 ms).
constexpr double kSolveSeconds = 1e-3;
constexpr double kTrajectoryRowBytes = 128;  // one agent-tick of a traj_<seed>.csv kept in memory
constexpr double kWeek = 7 * 86400.0;

double ticks_of(const Experiment& e) { return e.engine.sim.t_max / e.engine.sim.dt_control; }

// One episode's frames and state: what engine::Data allocates, and the renderer's buffers as much again.
double episode_bytes(const Experiment& e) {
  const double n = double(e.scene.starts.size());
  const auto& s = e.engine.sensors;
  double per_agent = 1024.0 + 8.0 * e.engine.sim.inner_steps * 3;
  if (s.render != engine::RenderMode::kNever)
    per_agent += 2.0 * (double(s.gray.width) * s.gray.height + 4.0 * s.depth.width * s.depth.height +
                        4.0 * engine::kBoxSize * s.max_detections);
  const double memory = e.engine.fov.memory > 0 ? 4.0 * n * n : 0.0;  // seen_step
  return n * per_agent + memory;
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes >= 10 * kGiB ? "%.0f GiB" : "%.1f GiB", bytes / kGiB);
  return buf;
}

}  // namespace

RunEstimate& RunEstimate::operator+=(const RunEstimate& o) {
  if (o.bytes > bytes) bytes = o.bytes, bytes_what = o.bytes_what;
  seconds += o.seconds;
  if (seconds_what.empty()) seconds_what = o.seconds_what;
  return *this;
}

RunEstimate estimate_run(const Experiment& e) {
  const double n = double(e.scene.starts.size()), ticks = ticks_of(e);
  const double parallel = std::min(e.parallel_episodes, e.episodes);
  RunEstimate r;
  r.bytes = parallel * episode_bytes(e);
  r.bytes_what = "frames and state of " + std::to_string(int(n)) + " drones x " + std::to_string(int(parallel)) +
                 " parallel episodes";
  if (e.trajectories) {  // written as each episode ends: only the live episodes' are held
    r.bytes += parallel * n * ticks * kTrajectoryRowBytes;
    r.bytes_what += " and their trajectories";
  }
  const double agent_steps = double(e.episodes) * n * ticks;
  r.seconds = agent_steps * e.engine.sim.inner_steps * kInnerStepSeconds / std::max(1, omp_get_max_threads());
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.3g agent-steps (%d episodes x %d drones x %.0f ticks)", agent_steps,
                e.episodes, int(n), ticks);
  r.seconds_what = buf;
  return r;
}

RunEstimate estimate_envs(const Experiment& e, int envs) {
  RunEstimate r;
  r.bytes = envs * episode_bytes(e);
  r.bytes_what = "frames and state of " + std::to_string(e.scene.starts.size()) + " drones x " + std::to_string(envs) +
                 " environments";
  return r;
}

RunEstimate estimate_train(const Experiment& e, const dagger::DaggerConfig& dc) {
  const double n = double(e.scene.starts.size()), ticks = ticks_of(e);
  const double episodes = dc.initial_episodes + double(dc.iterations) * dc.episodes;
  const double agent_steps = episodes * n * ticks;
  const double parallel = std::min(dc.parallel_episodes, std::max(dc.initial_episodes, dc.episodes));
  const auto& st = e.student;
  const double tick_bytes =  // pooled depth, boxes, IMU, label and weight of one stored agent-step
      4.0 * (double(st.depth_height) * st.depth_width + 8 * engine::kBoxSize + engine::kImuSize + 3 + 2);
  char steps[160];
  std::snprintf(steps, sizeof steps, "%.3g agent-steps (%.0f episodes x %d drones x %.0f ticks)", agent_steps,
                episodes, int(n), ticks);
  RunEstimate r;
  r.bytes = parallel * episode_bytes(e) + agent_steps * tick_bytes;
  r.bytes_what = std::string("a dataset of ") + steps;
  const double workers = std::max(1, e.expert.workers);
  r.seconds = agent_steps * (e.engine.sim.inner_steps * kInnerStepSeconds / std::max(1, omp_get_max_threads()) +
                             kSolveSeconds / workers);
  r.seconds_what = std::string(steps) + ", each with an expert solve";
  return r;
}

double machine_memory() { return double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE)); }

void check_resources(const RunEstimate& need, bool confirmed) {
  const double have = machine_memory();
  if (need.bytes > have)
    throw engine::ConfigError("this needs " + gib(need.bytes) + " of memory (" + need.bytes_what +
                              "); the machine has " + gib(have));
  if (need.seconds > kWeek && !confirmed) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f days", need.seconds / 86400.0);
    throw engine::ConfigError("this would run for at least " + std::string(buf) + " on this machine (" +
                              need.seconds_what + "); pass --yes to start it anyway");
  }
}

}  // namespace swarmsim::experiments
