// Dynamics-stage throughput in agent-steps (0.1 s of flight = 10 inner ticks) per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench/bare_cvode.hpp"
#include "engine/dynamics.hpp"

namespace {

using namespace swarmsim::engine;
using swarmsim::bench::make_swarm;

constexpr double kTick = 0.01;  // s, inner-controller period
constexpr int kTicksPerStep = 10;

// Full stage: a command that keeps turning, the inner controller at 100 Hz, CVODE between ticks.
void BM_DynamicsStage(benchmark::State& state) {
  const QuadConfig cfg;
  const int n = static_cast<int>(state.range(0));
  auto swarm = make_swarm(cfg, n);
  long step = 0;
  for (auto _ : state) {
    const double t = 0.1 * static_cast<double>(step++);
    for (int i = 0; i < n; ++i) {
      const double a = 0.5 * t + i;
      const Vec3 v_des(2.0 * std::cos(a), 2.0 * std::sin(a), 0.3 * std::sin(2.0 * a));
      for (int k = 0; k < kTicksPerStep; ++k) {
        const QuadInput u = inner_control(cfg, swarm[i].state(), v_des, a);
        swarm[i].advance(u, kTick);
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  long cv_steps = 0;
  for (const auto& q : swarm) cv_steps += q.steps_taken();
  state.counters["cvode_steps_per_tick"] =
      static_cast<double>(cv_steps) / static_cast<double>(state.iterations() * n * kTicksPerStep);
}

// Reference: the same right-hand side and re-initialisation every tick, hover input, no controller.
void BM_BareCvode(benchmark::State& state) {
  const QuadConfig cfg;
  const int n = static_cast<int>(state.range(0));
  auto swarm = make_swarm(cfg, n);
  const QuadInput hover = swarmsim::bench::hover_input(cfg);
  for (auto _ : state) {
    for (auto& q : swarm) swarmsim::bench::bare_cvode_step(q, hover, kTick, kTicksPerStep);
  }
  state.SetItemsProcessed(state.iterations() * n);
}

BENCHMARK(BM_DynamicsStage)->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BareCvode)->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
