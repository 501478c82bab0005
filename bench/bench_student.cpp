// Student network speed: inference per agent-step (batch 1, 5, 100, one thread), training
// samples per second (1 and 2 threads), and an Eigen float GEMM peak to read the achieved
// GFLOP/s against. Default architecture (policies/student_config.hpp), 4 boxes per frame.
// Single-thread rates use CPU time (robust on a shared machine); training uses wall time.
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include <Eigen/Core>

#include "engine/rng.hpp"
#include "policies/nn/network.hpp"
#include "policies/nn/sample.hpp"
#include "policies/nn/trainer.hpp"

namespace {

using namespace swarmsim;
using policies::StudentConfig;

constexpr int kBoxes = 4;  // detections per frame in every benchmark

float draw(std::uint64_t a, std::uint64_t b, float lo, float hi) {
  return lo + (hi - lo) * float(engine::uniform({42, a, b, engine::Stream::kUser}, 0));
}

policies::Sequence synthetic(const StudentConfig& cfg, int ticks, std::uint64_t id) {
  policies::Sequence s;
  const int pixels = cfg.depth_height * cfg.depth_width;
  std::uint64_t n = 0;
  for (int t = 0; t < ticks; ++t) {
    std::vector<float> boxes(kBoxes * engine::kBoxSize), depth(pixels), imu(engine::kImuSize);
    for (auto& v : boxes) v = draw(id, n++, 0, 1);
    for (auto& v : depth) v = draw(id, n++, 0.5f, 20);
    for (auto& v : imu) v = draw(id, n++, -1, 1);
    s.push_back({boxes, depth, imu}, engine::Vec3(draw(id, n, -2, 2), 0.5, -0.2));
  }
  return s;
}

// One control tick of `batch` agents through the network (features of the newest tick, TCN
// step against the per-agent histories, head).
void BM_StudentStep(benchmark::State& state) {
  const StudentConfig cfg;
  const policies::nn::Network net(cfg, 3.0);
  std::vector<float> p(net.size());
  net.init(1, p.data());
  const int batch = int(state.range(0)), pixels = cfg.depth_height * cfg.depth_width;
  const policies::Sequence obs = synthetic(cfg, batch, 7);
  const policies::InputStats stats;
  policies::nn::Inputs<float> in;
  policies::reset_inputs(in, batch, batch * kBoxes, engine::kBoxSize, pixels, engine::kImuSize);
  for (int c = 0; c < batch; ++c)
    policies::fill_column(in, stats, policies::BoxFeatures{}, c, obs.tick(c));
  std::vector<std::vector<float>> history(batch, std::vector<float>(net.history_size(), 0.0f));
  std::vector<float*> rings;
  for (auto& h : history) rings.push_back(h.data());
  std::vector<int> tick(batch, 0);
  policies::nn::Tape<float> tape;
  for (auto _ : state) {
    net.step(p.data(), in, std::span<float* const>(rings), std::span<const int>(tick), tape);
    benchmark::DoNotOptimize(tape.out.data());
    for (int& t : tick) ++t;
  }
  const double macs = net.macs_per_step(kBoxes);
  state.counters["us_per_agent_step"] = benchmark::Counter(
      double(state.iterations()) * batch * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["macs_per_agent_step"] = macs;
  state.counters["GFLOPs"] = benchmark::Counter(double(state.iterations()) * batch * 2 * macs * 1e-9,
                                                benchmark::Counter::kIsRate);
  state.counters["params"] = double(net.size());
}
BENCHMARK(BM_StudentStep)->Arg(1)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);

// One epoch (no validation split) over 16 tracks of 64 ticks; items = loss-carrying agent-steps.
void BM_StudentTrain(benchmark::State& state) {
  StudentConfig cfg;
  cfg.train.epochs = 1;
  cfg.train.val_fraction = 0;
  std::vector<policies::Sequence> data;
  for (int i = 0; i < 16; ++i) data.push_back(synthetic(cfg, 64, 100 + i));
  long long samples = 0;
  const std::clock_t cpu0 = std::clock();  // process CPU time, all threads
  for (auto _ : state) {
    policies::Trainer trainer(cfg, 3.0);
    samples += trainer.fit(data, int(state.range(0))).samples;
  }
  state.SetItemsProcessed(samples);
  state.counters["samples_per_s"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
  // Per second of one core, all threads summed: the rate an unloaded core would give.
  state.counters["samples_per_cpu_s"] = double(samples) * CLOCKS_PER_SEC / double(std::clock() - cpu0);
}
BENCHMARK(BM_StudentTrain)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The yardstick: a square single-threaded float GEMM.
void BM_EigenGemmPeak(benchmark::State& state) {
  const int n = int(state.range(0));
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOPs"] = benchmark::Counter(double(state.iterations()) * 2.0 * n * n * n * 1e-9,
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EigenGemmPeak)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMicrosecond);

}  // namespace
