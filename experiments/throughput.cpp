#include "experiments/throughput.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"
#include "policies/nn/network.hpp"
#include "policies/student.hpp"

namespace swarmsim::experiments {

namespace {

double cpu_now(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU seconds used so far by this process's live child processes (the expert's solver
// workers), from /proc; clock-tick resolution (10 ms), so read it once per run.
double children_cpu_s() {
  double ticks = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream children(task.path() / "children");
    long pid = 0;
    while (children >> pid) {
      std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
      std::string line;
      std::getline(stat, line);
      const auto close = line.rfind(')');  // the command name may hold spaces
      if (close == std::string::npos) continue;
      std::istringstream rest(line.substr(close + 1));
      std::string field;
      for (int f = 3; f <= 13; ++f) rest >> field;  // state .. cmajflt
      double utime = 0, stime = 0;
      rest >> utime >> stime;
      ticks += utime + stime;
    }
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The student with He-normal weights of the experiment's architecture: the same work per tick
// as trained weights, for benchmarks without a weight file.
std::unique_ptr<policies::Policy> random_student(const Experiment& e) {
  policies::Weights w;
  w.config = e.student;
  w.output_scale = e.engine.limits.v_max;
  const policies::nn::Network net(w.config, w.output_scale);
  w.params.resize(net.size());
  net.init(e.seed, w.params.data());
  return std::make_unique<policies::StudentPolicy>(std::move(w));
}

// The 1-minute load average: other processes on the machine skew every wall-clock figure.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return load;
}

}  // namespace

Figures& Figures::operator+=(const Figures& o) {
  wall_s += o.wall_s, cpu_s += o.cpu_s, worker_cpu_s += o.worker_cpu_s;
  agent_steps += o.agent_steps, sim_s += o.sim_s, times += o.times, rays += o.rays;
  expert_s += o.expert_s, expert_cpu_s += o.expert_cpu_s;
  crashes = o.crashes;
  return *this;
}

namespace {
// Seconds of a reported stage from the engine's (wall or CPU) and the expert's part of act.
double report_seconds(const std::array<double, engine::kStageCount>& engine_s, double expert, ReportStage s) {
  switch (s) {
    case kRender: return engine_s[engine::kRender];
    case kPerception: return engine_s[engine::kPerception];
    case kPolicy: return std::max(0.0, engine_s[engine::kAct] - expert);
    case kDynamics: return engine_s[engine::kDynamics];
    case kExpert: return std::min(expert, engine_s[engine::kAct]);
    case kBookkeeping: return engine_s[engine::kBookkeeping];
    default: return 0;
  }
}
}  // namespace

double Figures::seconds(ReportStage s) const { return report_seconds(times.seconds, expert_s, s); }
double Figures::cpu(ReportStage s) const { return report_seconds(times.cpu, expert_cpu_s, s); }

std::vector<engine::Triple> grid_starts(const engine::Scene& scene, int n) {
  if (scene.starts.empty() || scene.waypoints.empty())
    throw engine::ConfigError("bench --agents: the scene needs starts and waypoints to place a grid");
  constexpr int kColumns = 10;
  constexpr double kSpacing = 2.5;  // m, > 2 r_body + 2 start_jitter with the defaults
  engine::Vec3 centre = engine::Vec3::Zero();
  for (const auto& s : scene.starts) centre += engine::to_vec(s);
  centre /= static_cast<double>(scene.starts.size());
  engine::Vec3 ahead = engine::to_vec(scene.waypoints.front()) - centre;
  ahead.z() = 0;
  ahead = ahead.norm() > 0 ? ahead.normalized() : engine::Vec3::UnitY();
  const engine::Vec3 side(ahead.y(), -ahead.x(), 0);
  const int columns = std::min(n, kColumns);
  std::vector<engine::Triple> starts;
  for (int j = 0; j < n; ++j) {
    const double c = (j % kColumns) - 0.5 * (columns - 1);
    const engine::Vec3 p = centre + kSpacing * (c * side - (j / kColumns) * ahead);
    starts.push_back({p.x(), p.y(), p.z()});
  }
  return starts;
}

StepBench::StepBench(const Experiment& e, const Workload& w) : e_(e), w_(w) {
  if (w.episodes < 1 || w.steps < 1 || w.agents < 0)
    throw engine::ConfigError("bench: --episodes and --steps must be >= 1, --agents >= 0");
  if (w.agents > 0 && e_.scene.random_starts.enabled)
    throw engine::ConfigError(e_.file + ": bench --agents: the scene draws its starts (random_starts); set " +
                              "scene.random_starts.count instead");
  if (w.agents > 0) e_.scene.starts = grid_starts(e_.scene, w.agents);
  require_one_swarm_size(e_, "swarmsim bench");
  if (w.policy == "student") {
    policy_ = random_student(e_);
  } else {
    policy_ = make_policy(e_, w.policy);
  }
  policy_is_expert_ = policy_->name() == "expert";
  if (w.expert_labels) {
    if (policy_is_expert_) throw engine::ConfigError("bench --expert-labels: the policy is the expert already");
    labeller_ = std::make_unique<expert::ExpertPolicy>(e_.expert);
  }
  if (auto* s = dynamic_cast<policies::StudentPolicy*>(policy_.get())) student_macs_ = s->network().macs_per_step(0);
  m_ = compile_model(e_, policy_->reads_frames(), policy_->reads_gray());
  batch_ = std::make_unique<engine::Batch>(m_, e_.seed, w.episodes);
}

void StepBench::reset() {
  batch_->reset(m_, e_.seed);
  policy_->begin(m_, batch_->all());
  if (labeller_) labeller_->begin(m_, batch_->all());
}

Figures StepBench::run() {
  reset();
  Figures f;
  engine::TickTimer timer;
  const bool expert_in_process = e_.expert.workers == 0;
  // The act stage: the policy, then the labeller; the expert's part is clocked on its own.
  const auto expert_part = [&](auto&& plan) {
    const double w0 = engine::wall_s(), c0 = engine::thread_cpu_s();
    plan();
    f.expert_s += engine::wall_s() - w0;
    f.expert_cpu_s += engine::thread_cpu_s() - c0;
  };
  const engine::ActFn act = [&](std::span<engine::Data* const> live) {
    if (policy_is_expert_) expert_part([&] { policy_->act(m_, live); });
    else policy_->act(m_, live);
    if (labeller_) expert_part([&] { labeller_->plan(m_, live); });
  };
  const double workers0 = children_cpu_s();
  const auto rays_now = [&] {
    double n = 0;
    for (const auto& d : batch_->episodes()) n += static_cast<double>(engine::rays_cast(d));
    return n;
  };
  const double rays0 = rays_now();
  for (int k = 0; k < w_.steps; ++k) {
    for (const auto& d : batch_->episodes())
      if (!d.done) f.agent_steps += d.n, f.sim_s += m_.cfg.sim.dt_control;
    const double w0 = engine::wall_s(), c0 = cpu_now(CLOCK_PROCESS_CPUTIME_ID);
    engine::tick(m_, *batch_, act, &timer);
    f.wall_s += engine::wall_s() - w0;
    f.cpu_s += cpu_now(CLOCK_PROCESS_CPUTIME_ID) - c0;
  }
  f.times = timer.times;
  f.rays = rays_now() - rays0;
  f.worker_cpu_s = children_cpu_s() - workers0;
  if ((policy_is_expert_ || labeller_) && !expert_in_process) {
    // The solves of a tick spread over the workers (assumes they balance); the calling thread
    // only waited for them.
    f.times.idle_estimate += f.worker_cpu_s / std::min(e_.expert.workers, m_.n_agents * w_.episodes);
    f.times.idle_estimate -= f.expert_cpu_s;
  }
  for (const auto& d : batch_->episodes())
    for (int i = 0; i < d.n; ++i) f.crashes += d.crashed[i];
  return f;
}

nlohmann::json StepBench::report(const Figures& f) const {
  const auto& s = m_.cfg.sensors;
  nlohmann::json shares = nlohmann::json::object(), cpu_shares = nlohmann::json::object();
  const double total = f.times.total(), cpu_total = f.times.cpu_total();
  for (int k = 0; k < kReportStages; ++k) {
    const auto stage = static_cast<ReportStage>(k);
    shares[kReportStageNames[k]] = total > 0 ? f.seconds(stage) / total : 0.0;
    cpu_shares[kReportStageNames[k]] = cpu_total > 0 ? f.cpu(stage) / cpu_total : 0.0;
  }
  const double threads = omp_get_max_threads();
  nlohmann::json j = {
      {"experiment", e_.file},
      {"scene", e_.scene.name},
      {"policy", w_.policy},
      {"expert_labels", w_.expert_labels},
      {"agents", m_.n_agents},
      {"episodes", w_.episodes},
      {"steps", w_.steps},
      {"threads", static_cast<int>(threads)},
      {"isa", m_.world->render ? engine::render_isa(*m_.world->render) : "none"},
      {"render", m_.render_frames},
      {"gray_frame", m_.gray_drones_only ? "drones" : "full"},
      {"gray", {s.gray.width, s.gray.height}},
      {"depth", {s.depth.width, s.depth.height}},
      {"dt_control", m_.cfg.sim.dt_control},
      {"wall_s", f.wall_s},
      {"agent_steps", f.agent_steps},
      {"agent_steps_per_s", f.agent_steps / f.wall_s},
      {"us_per_agent_step", 1e6 * f.wall_s / static_cast<double>(f.agent_steps)},
      {"real_time_factor", f.sim_s / f.wall_s},
      {"rays_per_agent_step", f.rays / static_cast<double>(f.agent_steps)},
      {"shares", shares},
      {"cpu_s", f.cpu_s},
      {"cpu_shares", cpu_shares},
      {"expert_worker_cpu_s", f.worker_cpu_s},
      // The same ticks on an idle machine: each region's measured per-item CPU times replayed
      // on the threads (the machine is shared, so wall-clock rates also measure the neighbours).
      {"idle_estimate_agent_steps_per_s", f.agent_steps / f.times.idle_estimate},
      {"idle_estimate_real_time_factor", f.sim_s / f.times.idle_estimate},
      {"load1", load_average()},
      // libgomp's idle threads spin unless told otherwise, which on a shared machine takes the
      // core from the thread that works (bench/README.md).
      {"omp_wait_policy", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "unset"},
      {"crashes", f.crashes},
  };
  if (student_macs_ > 0) j["student_macs_per_step"] = student_macs_;
  return j;
}

}  // namespace swarmsim::experiments
