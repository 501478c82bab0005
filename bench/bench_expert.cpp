// NMPC expert speed: one solve in the forest (the problems of 5 drones at every 20th tick of the
// first 40 s of an expert flight, with that flight's neighbour and obstacle counts), cold and
// warm; and the real-time factor of a whole 5-drone forest episode under the expert with 1 and
// 2 worker processes.
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/rollout.hpp"
#include "engine/step.hpp"
#include "expert/expert_policy.hpp"
#include "scenes/scene_loader.hpp"

namespace swarmsim::expert {
namespace {

engine::Model forest() {
  const engine::Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
  return engine::compile(engine::EngineConfig{}, scene, false);
}

// The five problems of every `every`-th tick of an expert flight up to `ticks`, with their warm
// starts: one snapshot can be all easy or all hard, a sample along the flight is typical.
std::vector<Problem> forest_problems(int ticks, int every) {
  const engine::Model m = forest();
  ExpertConfig cfg;
  NmpcSolver solver(cfg);
  engine::Data d = engine::make_data(m, 1);
  std::vector<WarmStart> warm(d.n);
  std::vector<Problem> problems;
  for (int t = 0; t <= ticks; ++t) {
    engine::observe(m, d);
    for (int i = 0; i < d.n; ++i) {
      const Problem p = make_problem(cfg, m, d, i, warm[i]);
      d.action[i] = make_plan(cfg, p, solver.solve(p), warm[i]).command;
      if (t > 0 && t % every == 0) problems.push_back(p);
    }
    engine::advance(m, d);
  }
  return problems;
}

void solve_loop(benchmark::State& state, const std::vector<Problem>& problems) {
  NmpcSolver solver(ExpertConfig{});
  std::vector<double> ms;
  std::size_t k = 0, nb = 0, obs = 0, failed = 0, iterations = 0;
  for (auto _ : state) {
    const Problem& p = problems[k++ % problems.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const Solution s = solver.solve(p);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    nb += p.neighbours.size();
    obs += p.obstacles.size();
    failed += !s.ok();
    iterations += s.iterations;
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["solves_per_s"] = benchmark::Counter(static_cast<double>(ms.size()), benchmark::Counter::kIsRate);
  state.counters["neighbours"] = static_cast<double>(nb) / ms.size();
  state.counters["obstacles"] = static_cast<double>(obs) / ms.size();
  state.counters["failed"] = static_cast<double>(failed);
  state.counters["iterations"] = static_cast<double>(iterations) / ms.size();  // load-independent
}

const std::vector<Problem>& flight_problems() {
  static const std::vector<Problem> problems = forest_problems(400, 20);
  return problems;
}

void BM_SolveWarm(benchmark::State& state) { solve_loop(state, flight_problems()); }

void BM_SolveCold(benchmark::State& state) {
  static const std::vector<Problem> problems = [] {
    std::vector<Problem> p = flight_problems();
    for (Problem& q : p) q.warm_u.clear(), q.warm_duals = Duals{};
    return p;
  }();
  solve_loop(state, problems);
}

// One whole forest episode per iteration; real_time_factor = simulated s / wall s.
void BM_ForestEpisode(benchmark::State& state) {
  const engine::Model m = forest();
  ExpertConfig cfg;
  cfg.workers = static_cast<int>(state.range(0));
  ExpertPolicy policy(cfg);
  double sim = 0, wall = 0;
  int failures = 0, success = 0;
  for (auto _ : state) {
    engine::Batch episodes(m, 1, 1);
    policy.begin(m, episodes.all());
    const auto t0 = std::chrono::steady_clock::now();
    engine::rollout(m, episodes, [&](std::span<engine::Data* const> live) { policy.act(m, live); });
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim += episodes[0].t;
    failures += episodes[0].policy_failures;
    success += episodes[0].success;
  }
  state.counters["real_time_factor"] = sim / wall;
  state.counters["sim_s"] = sim / state.iterations();
  state.counters["expert_failures"] = failures;
  state.counters["success"] = success;
}

BENCHMARK(BM_SolveCold)->Unit(benchmark::kMillisecond)->Iterations(300);
BENCHMARK(BM_SolveWarm)->Unit(benchmark::kMillisecond)->Iterations(300);
BENCHMARK(BM_ForestEpisode)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace swarmsim::expert
