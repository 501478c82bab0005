// Whole-step throughput (issue 8): lockstep ticks of the forest experiment — render gray +
// depth for every agent, perception, policy, inner control + CVODE, contacts, metrics — with
// the share of each stage, over policies, swarm sizes, parallel episodes, threads and frame
// sizes; and, in the same binary, the raw references each stage reads against:
//   Raw/rays     bare Embree packets over the same rays (render ceiling, bench/raw_embree.hpp)
//   Raw/cvode    bare CVODE of the same quadrotor, hover input (dynamics ceiling, bench/bare_cvode.hpp)
//   Raw/gemm     an Eigen float GEMM (network ceiling)
// Every iteration resets to the same start (engine::reset, policy begin()) and times `steps`
// ticks; the reset is not timed (manual time). See bench/README.md.
//   bench_step --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <Eigen/Core>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bare_cvode.hpp"
#include "bench/raw_embree.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "experiments/experiment.hpp"
#include "experiments/throughput.hpp"

namespace {

using namespace swarmsim;
using experiments::StepBench;

enum Frames { kPaper, kSmall };  // forest.yaml's 720x360 panorama + 224x224 depth, or 160x80 + 64x64

struct Point {
  std::string policy = "flocking";
  int agents = 0;     // 0: the scene's five starts, else a synthetic grid
  int episodes = 1;
  int threads = 2;
  Frames frames = kPaper;
  int steps = 10;     // ticks per iteration
  bool labels = false;  // expert labelling on top of the policy
  bool full_gray = false;  // sensors.gray_frame=full: every gray pixel, not only the drones'

  std::string name() const {
    return policy + (labels ? "+labels" : "") + "/n:" + std::to_string(agents ? agents : 5) +
           (agents ? "grid" : "") + "/E:" + std::to_string(episodes) + "/T:" + std::to_string(threads) +
           (frames == kPaper ? "/720x360+224" : "/160x80+64") + (full_gray ? "/full" : "");
  }
};

experiments::Experiment load(const Point& p) {
  std::vector<std::string> set{"sensors.render=always", "sim.stop_on_crash=false"};
  if (p.full_gray) set.push_back("sensors.gray_frame=full");
  if (p.frames == kSmall)
    set.insert(set.end(), {"sensors.gray.width=160", "sensors.gray.height=80",
                           "sensors.depth.width=64", "sensors.depth.height=64"});
  return experiments::load_experiment(std::string(SWARMSIM_SOURCE_DIR) + "/experiments/forest.yaml", set);
}

experiments::Workload workload(const Point& p) {
  experiments::Workload w;
  w.policy = p.policy;
  w.expert_labels = p.labels;
  w.agents = p.agents;
  w.episodes = p.episodes;
  w.steps = p.steps;
  return w;
}

// What the same work would deliver on an idle machine (see engine::makespan): the
// machine is shared, so wall-clock rates alone measure the neighbours too.
void idle_estimate(benchmark::State& state, double agent_steps, double sim_s, double idle_s) {
  state.counters["idle_items/s"] = agent_steps / idle_s;
  if (sim_s > 0) state.counters["idle_rtf"] = sim_s / idle_s;
}

void set_label(benchmark::State& state, const StepBench& b) {
  state.SetLabel(engine::render_isa(*b.model().world->render));
}

// Full step through StepBench's timed tick: agent-steps/s, real-time factor, stage shares
// and microseconds per agent-step of each stage.
void BM_Step(benchmark::State& state, Point p) {
  omp_set_num_threads(p.threads);
  StepBench b(load(p), workload(p));
  b.run();  // warm-up: first-touch of frames, solver workers, caches
  experiments::Figures all;
  for (auto _ : state) {
    const experiments::Figures f = b.run();
    state.SetIterationTime(f.wall_s);
    all += f;
  }
  idle_estimate(state, static_cast<double>(all.agent_steps), all.sim_s, all.times.idle_estimate);
  state.SetItemsProcessed(all.agent_steps);
  state.counters["rtf"] = benchmark::Counter(all.sim_s, benchmark::Counter::kIsRate);
  const double total = all.times.total();
  for (int s = 0; s < experiments::kReportStages; ++s) {
    const auto stage = static_cast<experiments::ReportStage>(s);
    const std::string name = experiments::kReportStageNames[s];
    state.counters[name + "%"] = 100 * all.seconds(stage) / total;
    state.counters[name + "_us"] = 1e6 * all.seconds(stage) / static_cast<double>(all.agent_steps);
    state.counters[name + "_cpu_us"] = 1e6 * all.cpu(stage) / static_cast<double>(all.agent_steps);
  }
  if (b.student_macs() > 0)  // achieved network speed, against Raw/gemm
    state.counters["policy_GMAC/s"] =
        b.student_macs() * static_cast<double>(all.agent_steps) / all.seconds(experiments::kPolicy) * 1e-9;
  if (all.worker_cpu_s > 0)  // the expert's solves, in its worker processes
    state.counters["expert_worker_cpu_us"] = 1e6 * all.worker_cpu_s / static_cast<double>(all.agent_steps);
  state.counters["crashed"] = all.crashes;
  state.counters["rays/agent_step"] = all.rays / static_cast<double>(all.agent_steps);
  set_label(state, b);
}

// The same workload through engine::tick() without a timer: the timer's overhead check.
void BM_EngineTick(benchmark::State& state, Point p) {
  omp_set_num_threads(p.threads);
  StepBench b(load(p), workload(p));
  const auto act = [&](std::span<engine::Data* const> live) { b.policy().act(b.model(), live); };
  long agent_steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    b.reset();
    state.ResumeTiming();
    for (int k = 0; k < p.steps; ++k) agent_steps += static_cast<long>(engine::tick(b.model(), b.batch(), act).size()) * b.model().n_agents;
  }
  const double sim_s = static_cast<double>(agent_steps) / b.model().n_agents * b.model().cfg.sim.dt_control;
  state.SetItemsProcessed(agent_steps);
  state.counters["rtf"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  set_label(state, b);
}

// Render ceiling: the gray + depth rays of every agent of the workload at its start, traced by
// bare Embree packets over the static triangles (RawDrones::kNone: Embree's own spheres run at
// ~1/4 of that, the engine intersects drones per ray beside the BVH) with the same OpenMP
// pattern over (episode, agent) pairs.
void BM_RawRays(benchmark::State& state, Point p) {
  omp_set_num_threads(p.threads);
  p.policy = "goal";
  StepBench b(load(p), workload(p));
  b.reset();
  const engine::Model& m = b.model();
  std::vector<std::unique_ptr<bench::RawScene>> scenes;
  std::vector<std::pair<engine::CameraRays, int>> cams;  // camera, scene index
  for (const auto& d : b.episodes()) {
    scenes.push_back(std::make_unique<bench::RawScene>(m, d, bench::RawDrones::kNone));
    for (int i = 0; i < d.n; ++i) {
      cams.emplace_back(engine::gray_camera(m, d, i), static_cast<int>(scenes.size()) - 1);
      cams.emplace_back(engine::depth_camera(m, d, i), static_cast<int>(scenes.size()) - 1);
    }
  }
  const int n_cams = static_cast<int>(cams.size());
  std::vector<double> cpu(n_cams), sums(n_cams);
  double idle_s = 0;
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < n_cams; ++k) {
      const double c0 = engine::thread_cpu_s();
      sums[k] = bench::raw_frame(*scenes[cams[k].second], cams[k].first);
      cpu[k] = engine::thread_cpu_s() - c0;
    }
    benchmark::DoNotOptimize(sums.data());
    idle_s += engine::makespan(cpu, p.threads);
  }
  const double agents = n_cams / 2;
  const double iterations = static_cast<double>(state.iterations());
  idle_estimate(state, iterations * agents, iterations * p.episodes * m.cfg.sim.dt_control, idle_s);
  state.SetItemsProcessed(static_cast<long>(state.iterations() * agents));
  state.counters["rtf"] = benchmark::Counter(p.episodes * m.cfg.sim.dt_control, benchmark::Counter::kIsIterationInvariantRate);
  const auto& s = m.cfg.sensors;
  const double rays = agents * (double(s.gray.width) * s.gray.height + double(s.depth.width) * s.depth.height);
  state.counters["Mrays/s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["render_us"] = benchmark::Counter(agents * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                      benchmark::Counter::kInvert);
  set_label(state, b);
}

// Dynamics ceiling: the same quadrotor (config and inner step of the experiment) under a
// hover input, one agent-step = inner_steps re-initialised CVODE integrations.
void BM_RawCvode(benchmark::State& state, int agents, int threads) {
  omp_set_num_threads(threads);
  const experiments::Experiment e = load(Point{});
  const double dt = e.engine.sim.dt_control / e.engine.sim.inner_steps;
  auto swarm = bench::make_swarm(e.engine.quad, agents);
  const engine::QuadInput hover = bench::hover_input(e.engine.quad);
  std::vector<double> cpu(agents);
  double idle_s = 0;
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1) if (agents >= 16)
    for (int i = 0; i < agents; ++i) {
      const double c0 = engine::thread_cpu_s();
      bench::bare_cvode_step(swarm[i], hover, dt, e.engine.sim.inner_steps);
      cpu[i] = engine::thread_cpu_s() - c0;
    }
    idle_s += engine::makespan(cpu, agents >= 16 ? threads : 1);
  }
  state.SetItemsProcessed(state.iterations() * agents);
  idle_estimate(state, static_cast<double>(state.iterations()) * agents, 0, idle_s);
  state.counters["dynamics_us"] = benchmark::Counter(agents * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                        benchmark::Counter::kInvert);
}

// Network ceiling: single-threaded Eigen float GEMM (rows x inner) * (inner x columns).
void BM_RawGemm(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0)), inner = static_cast<int>(state.range(1)),
            cols = static_cast<int>(state.range(2));
  const Eigen::MatrixXf a = Eigen::MatrixXf::Constant(rows, inner, 0.01f);
  const Eigen::MatrixXf b = Eigen::MatrixXf::Constant(inner, cols, 0.02f);
  Eigen::MatrixXf c(rows, cols);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GMAC/s"] = benchmark::Counter(double(rows) * inner * cols * 1e-9,
                                                benchmark::Counter::kIsIterationInvariantRate);
}

void step_point(const Point& p) {
  benchmark::RegisterBenchmark(("Step/" + p.name()).c_str(), BM_Step, p)
      ->UseManualTime()->Unit(benchmark::kMillisecond);
}

void raw_point(const Point& p) {
  benchmark::RegisterBenchmark(("Raw/rays/" + p.name().substr(p.name().find('/') + 1)).c_str(), BM_RawRays, p)
      ->UseRealTime()->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  // Idle libgomp threads spin unless told otherwise; on a shared machine that decides the figures.
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  benchmark::AddCustomContext("OMP_WAIT_POLICY", wait ? wait : "unset");
  // 1. Policies at the paper's workload: forest, 5 drones, both frames, 2 threads; the gray
  //    camera casts the drones' footprints (nothing reads its pixels), and for the student and
  //    flocking also every pixel (/full), the ratio that issue 26 reads.
  for (const char* policy : {"goal", "flocking", "student", "expert"}) step_point({.policy = policy});
  for (const char* policy : {"flocking", "student"}) step_point({.policy = policy, .full_gray = true});
  step_point({.policy = "student", .labels = true});
  step_point({.policy = "student", .episodes = 8, .steps = 5});
  step_point({.policy = "student", .threads = 1});
  benchmark::RegisterBenchmark("Tick/student/n:5/E:1/T:2/720x360+224", BM_EngineTick, Point{.policy = "student"})
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  // 2. Scaling: agents per episode (synthetic grid), both frame sizes.
  for (Frames f : {kPaper, kSmall})
    for (int n : {1, 5, 20, 100}) step_point({.agents = n, .frames = f, .steps = n >= 100 ? 3 : 10});
  //    parallel episodes
  for (int e : {1, 8, 64}) step_point({.episodes = e, .frames = kSmall, .steps = e >= 64 ? 3 : 10});
  step_point({.episodes = 8, .steps = 3});
  //    threads, on render-bound points
  for (int t : {1, 2}) {
    step_point({.episodes = 8, .threads = t, .steps = 3});
    step_point({.agents = 100, .threads = t, .steps = 2});
    step_point({.episodes = 8, .threads = t, .frames = kSmall});
  }
  // 3. Raw references.
  for (int t : {1, 2}) {
    raw_point({.threads = t});
    raw_point({.episodes = 8, .threads = t});
    raw_point({.agents = 100, .threads = t});
    raw_point({.episodes = 8, .threads = t, .frames = kSmall});
  }
  for (int n : {5, 100})
    for (int t : {1, 2})
      benchmark::RegisterBenchmark(("Raw/cvode/n:" + std::to_string(n) + "/T:" + std::to_string(t)).c_str(),
                                   BM_RawCvode, n, t)
          ->UseRealTime()->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Raw/gemm", BM_RawGemm)
      ->Args({128, 256, 5})->Args({128, 256, 40})->Args({256, 256, 256})->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
