// DAgger collection speed (issue 6): agent-steps per second collected with the expert labelling
// every step and the student evaluated as one batch, in the forest at full frame size, with 1 and
// 2 threads (OpenMP threads = expert worker processes); counters give the share of wall time in
// rendering, expert, student, recording, dynamics and HDF5 output. The second argument 1 renders
// whole gray frames (sensors.gray_frame: full), as collection did before issue 26.
#include <omp.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dagger/recorder.hpp"
#include "dagger/dataset.hpp"
#include "experiments/experiment.hpp"
#include "experiments/runner.hpp"
#include "policies/nn/trainer.hpp"
#include "policies/student.hpp"

namespace swarmsim::dagger {
namespace {

// Episodes x simulated seconds of one measured collection (the first DAgger iteration shape).
constexpr int kEpisodes = 2;
constexpr double kSeconds = 6.0;

void BM_Collect(benchmark::State& state) {
  const int threads = int(state.range(0));
  omp_set_num_threads(threads);
  std::vector<std::string> set{"sim.t_max=" + std::to_string(kSeconds)};
  if (state.range(1)) set.push_back("sensors.gray_frame=full");
  auto e = experiments::load_experiment(SWARMSIM_SOURCE_DIR "/experiments/forest.yaml", set);
  e.expert.workers = threads;
  const engine::Model m = experiments::compile_model(e, true, false);
  expert::ExpertPolicy expert(e.expert);
  ExpertLabeller labeller(expert);
  // An untrained student: inference costs the same as a trained one; xi = 0 keeps the expert flying.
  policies::StudentPolicy student(policies::Trainer(e.student, m.cfg.limits.v_max).weights());
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < kEpisodes; ++k) seeds.push_back(100 + k);
  RecordRequest req;
  req.seeds = seeds;
  req.parallel_episodes = kEpisodes;
  req.iteration = 1;
  req.mix.xi = 0.0;
  const auto dir = std::filesystem::temp_directory_path() / "bench_dagger";
  RecordStats total;
  double io_s = 0, wall_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Recorded got = record_demonstrations(m, e.student, labeller, &student, req);
    const auto t1 = std::chrono::steady_clock::now();
    IterationData data;
    data.demos = std::move(got.demos);
    write_iteration(dir.string(), data);
    const auto t2 = std::chrono::steady_clock::now();
    total.add(got.stats);
    io_s += std::chrono::duration<double>(t2 - t1).count();
    wall_s += std::chrono::duration<double>(t2 - t0).count();
  }
  std::filesystem::remove_all(dir);
  state.counters["agent_steps_per_s"] = double(total.agent_steps) / wall_s;
  state.counters["render_share"] = total.observe_s / wall_s;
  state.counters["expert_share"] = total.expert_s / wall_s;
  state.counters["student_share"] = total.student_s / wall_s;
  state.counters["record_share"] = total.record_s / wall_s;
  state.counters["dynamics_share"] = total.advance_s / wall_s;
  state.counters["io_share"] = io_s / wall_s;
  // Wall time of 20 forest episodes x 5 drones x 60 s at this rate (the iteration target).
  state.counters["iteration_20x60s_min"] = 20.0 * 5 * 600 / (double(total.agent_steps) / wall_s) / 60.0;
}
BENCHMARK(BM_Collect)
    ->ArgNames({"T", "full"})
    ->Args({1, 0})->Args({2, 0})->Args({2, 1})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace swarmsim::dagger
