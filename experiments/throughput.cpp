#include "experiments/throughput.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/metrics.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/step.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/runner.hpp"
#include "policies/nn/network.hpp"
#include "policies/student.hpp"

namespace swarmsim::experiments {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double cpu_now(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

template <class F>
double timed(F&& f) {
  const auto t0 = Clock::now();
  f();
  return since(t0);
}

// Runs f and books its wall and thread-CPU time on `stage` of the calling thread, and its CPU
// time on work item k of the region.
template <class F>
void clocked(std::vector<ThreadTimes>& threads, std::vector<double>& items, int k, Stage stage, F&& f) {
  ThreadTimes& th = threads[omp_get_thread_num()];
  const double c0 = cpu_now(CLOCK_THREAD_CPUTIME_ID);
  th.wall[stage] += timed(f);
  const double cpu = cpu_now(CLOCK_THREAD_CPUTIME_ID) - c0;
  th.cpu[stage] += cpu;
  items[k] += cpu;
}

// Books a region: its wall time split in proportion to the stages' thread-seconds, their CPU
// time as measured, and the idle-machine estimate (the region's items replayed on `lanes`
// threads); then clears the per-thread and per-item times for the next region.
void book(double wall, std::vector<ThreadTimes>& threads, std::vector<double>& items, int lanes,
          StageTimes& t) {
  std::array<double, kStageCount> sum{};
  double all = 0;
  for (auto& th : threads) {
    for (int s = 0; s < kStageCount; ++s) sum[s] += th.wall[s], all += th.wall[s], t.cpu[s] += th.cpu[s];
    th = ThreadTimes{};
  }
  t.idle_estimate += makespan(items, lanes);
  std::fill(items.begin(), items.end(), 0.0);
  if (all <= 0) {
    t.seconds[kBookkeeping] += wall;
    return;
  }
  for (int s = 0; s < kStageCount; ++s) t.seconds[s] += wall * sum[s] / all;
}

// A serial region of one stage, on the calling thread; `own_work` false when the work runs in
// other processes (the expert's solver workers), whose CPU time run() books instead.
template <class F>
void serial(Stage stage, StageTimes& t, bool own_work, F&& f) {
  const double c0 = cpu_now(CLOCK_THREAD_CPUTIME_ID);
  const double wall = timed(f);
  const double cpu = cpu_now(CLOCK_THREAD_CPUTIME_ID) - c0;
  t.seconds[stage] += wall;
  t.cpu[stage] += cpu;
  if (own_work) t.idle_estimate += cpu;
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
  w.v_max = e.engine.limits.v_max;
  const policies::nn::Network net(w.config, w.v_max);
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

double thread_cpu_s() { return cpu_now(CLOCK_THREAD_CPUTIME_ID); }

double makespan(std::span<const double> items, int threads) {
  std::vector<double> free_at(std::max(threads, 1), 0.0);
  for (double c : items) *std::min_element(free_at.begin(), free_at.end()) += c;
  return *std::max_element(free_at.begin(), free_at.end());
}

double StageTimes::total() const {
  double sum = 0;
  for (double s : seconds) sum += s;
  return sum;
}

double StageTimes::cpu_total() const {
  double sum = 0;
  for (double s : cpu) sum += s;
  return sum;
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  for (int s = 0; s < kStageCount; ++s) seconds[s] += o.seconds[s], cpu[s] += o.cpu[s];
  idle_estimate += o.idle_estimate;
  return *this;
}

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
  if (w.agents > 0) e_.scene.starts = grid_starts(e_.scene, w.agents);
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
  m_ = compile_model(e_, policy_->reads_frames());
  episodes_.reserve(w.episodes);
  for (int k = 0; k < w.episodes; ++k) {
    episodes_.push_back(engine::make_data(m_, e_.seed + k));
    episodes_.back().slot = k;
  }
}

void StepBench::reset() {
  std::vector<engine::Data*> all;
  for (int k = 0; k < w_.episodes; ++k) {
    engine::reset(m_, episodes_[k], e_.seed + k);
    all.push_back(&episodes_[k]);
  }
  policy_->begin(m_, all);
  if (labeller_) labeller_->begin(m_, all);
}

// The body of engine::tick() (engine/rollout.cpp), its calls split one level further
// (begin_observe, observe_agent) so that each stage gets its own clock.
void StepBench::tick(StageTimes& t) {
  serial(kBookkeeping, t, true, [&] {
    live_.clear();
    pairs_.clear();
    for (auto& d : episodes_)
      if (!d.done) live_.push_back(&d);
    for (int e = 0; e < static_cast<int>(live_.size()); ++e)
      for (int i = 0; i < live_[e]->n; ++i) pairs_.emplace_back(e, i);
    threads_.resize(omp_get_max_threads());
    items_.assign(std::max(live_.size(), pairs_.size()), 0.0);
  });
  const int n_live = static_cast<int>(live_.size());
  const int n_pairs = static_cast<int>(pairs_.size());
  constexpr int kMinPairs = 16;  // as engine::tick: no fork-join for a few agents without frames
  const bool wide = m_.render_frames || n_pairs >= kMinPairs;
  const int threads = omp_get_max_threads();  // as engine::tick: no more threads than items
  const int ep_threads = std::max(1, std::min(threads, n_live));
  const int pair_threads = std::max(1, std::min(threads, n_pairs));

  auto t0 = Clock::now();
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(ep_threads)
  for (int e = 0; e < n_live; ++e) {
    engine::Data& d = *live_[e];
    clocked(threads_, items_, e, kPerception, [&] { engine::neighbour_set(m_, d); });
    clocked(threads_, items_, e, kBookkeeping, [&] { engine::accumulate_metrics(m_, d); });
    if (m_.render_frames) clocked(threads_, items_, e, kRender, [&] { engine::move_drones(m_, d); });
  }
  book(since(t0), threads_, items_, wide ? ep_threads : 1, t);

  t0 = Clock::now();
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(pair_threads)
  for (int k = 0; k < n_pairs; ++k) {
    engine::Data& d = *live_[pairs_[k].first];
    const int i = pairs_[k].second;
    clocked(threads_, items_, k, kPerception, [&] { engine::imu_sample(m_, d, i); });
    if (m_.render_frames) {
      clocked(threads_, items_, k, kRender, [&] { engine::render_agent(m_, d, i); });
      clocked(threads_, items_, k, kPerception, [&] { engine::detect_agent(m_, d, i); });
    }
  }
  book(since(t0), threads_, items_, wide ? pair_threads : 1, t);

  const bool expert_in_process = e_.expert.workers == 0;
  serial(policy_is_expert_ ? kExpert : kPolicy, t, !policy_is_expert_ || expert_in_process,
         [&] { policy_->act(m_, live_); });
  if (labeller_) serial(kExpert, t, expert_in_process, [&] { labeller_->plan(m_, live_); });

  t0 = Clock::now();
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(pair_threads)
  for (int k = 0; k < n_pairs; ++k)
    clocked(threads_, items_, k, kDynamics, [&] { engine::advance_agent(m_, *live_[pairs_[k].first], pairs_[k].second); });
  book(since(t0), threads_, items_, wide ? pair_threads : 1, t);

  t0 = Clock::now();
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(ep_threads)
  for (int e = 0; e < n_live; ++e) clocked(threads_, items_, e, kBookkeeping, [&] { engine::end_advance(m_, *live_[e]); });
  book(since(t0), threads_, items_, wide ? ep_threads : 1, t);
}

Figures StepBench::run() {
  reset();
  Figures f;
  const double workers0 = children_cpu_s();
  for (int k = 0; k < w_.steps; ++k) {
    for (const auto& d : episodes_)
      if (!d.done) f.agent_steps += d.n, f.sim_s += m_.cfg.sim.dt_control;
    const double c0 = cpu_now(CLOCK_PROCESS_CPUTIME_ID);
    f.wall_s += timed([&] { tick(f.times); });
    f.cpu_s += cpu_now(CLOCK_PROCESS_CPUTIME_ID) - c0;
  }
  f.worker_cpu_s = children_cpu_s() - workers0;
  // The solves of a tick spread over the workers (assumes they balance).
  if ((policy_is_expert_ || labeller_) && e_.expert.workers > 0)
    f.times.idle_estimate += f.worker_cpu_s / std::min(e_.expert.workers, m_.n_agents * w_.episodes);
  for (const auto& d : episodes_)
    for (int i = 0; i < d.n; ++i) f.crashes += d.crashed[i];
  return f;
}

nlohmann::json StepBench::report(const Figures& f) const {
  const auto& s = m_.cfg.sensors;
  nlohmann::json shares = nlohmann::json::object(), cpu_shares = nlohmann::json::object();
  const double total = f.times.total(), cpu_total = f.times.cpu_total();
  for (int k = 0; k < kStageCount; ++k) {
    shares[kStageNames[k]] = total > 0 ? f.times.seconds[k] / total : 0.0;
    cpu_shares[kStageNames[k]] = cpu_total > 0 ? f.times.cpu[k] / cpu_total : 0.0;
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
      {"isa", m_.render ? engine::render_isa(*m_.render) : "none"},
      {"render", m_.render_frames},
      {"gray", {s.gray.width, s.gray.height}},
      {"depth", {s.depth.width, s.depth.height}},
      {"dt_control", m_.cfg.sim.dt_control},
      {"wall_s", f.wall_s},
      {"agent_steps", f.agent_steps},
      {"agent_steps_per_s", f.agent_steps / f.wall_s},
      {"us_per_agent_step", 1e6 * f.wall_s / static_cast<double>(f.agent_steps)},
      {"real_time_factor", f.sim_s / f.wall_s},
      {"shares", shares},
      {"cpu_s", f.cpu_s},
      {"cpu_shares", cpu_shares},
      {"expert_worker_cpu_s", f.worker_cpu_s},
      // The same ticks on an idle machine: each region's measured per-item CPU times replayed
      // on the threads (the machine is shared, so wall-clock rates also measure the neighbours).
      {"idle_estimate_agent_steps_per_s", f.agent_steps / f.times.idle_estimate},
      {"idle_estimate_real_time_factor", f.sim_s / f.times.idle_estimate},
      {"load1", load_average()},
      {"crashes", f.crashes},
  };
  if (student_macs_ > 0) j["student_macs_per_step"] = student_macs_;
  return j;
}

}  // namespace swarmsim::experiments
