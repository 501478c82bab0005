// Render throughput on the forest: the engine's render stage against a raw-Embree packet
// reference that traces the same rays (same cameras, same triangles and spheres) with the bare
// API and nothing around it. Ratio = engine rays/s over raw rays/s; Raw/*Static traces the
// static triangles only (no drones): the ray ceiling. mean_depth shows both saw the same world.
//   bench_render --benchmark_filter='Depth|Gray'
// BM_DrawWorld: the per-episode cost of a scene drawn per episode (draw + obstacle grid + BVH).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench/raw_embree.hpp"
#include "engine/detector.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/world.hpp"
#include "scenes/scene_draw.hpp"
#include "scenes/scene_loader.hpp"

namespace {

using namespace swarmsim;
using engine::CameraRays;

// The forest with n drones: the scene's own five, or a 10 x 10 grid 5 m apart in x, spread
// over the gaps between tree rows (so each camera sees forest much like the five do).
struct Fixture {
  engine::Model m;
  engine::Data d;
  Fixture(int n, const std::string& isa)
      : m(make_model(n, isa)), d(engine::make_data(m, 1)) {
    for (int j = 0; j < d.n; ++j)  // level, camera along the heading
      d.att[j] = engine::Quat(Eigen::AngleAxisd(d.heading[j], engine::Vec3::UnitZ()));
    engine::move_drones(m, d);
  }
  static engine::Model make_model(int n, const std::string& isa) {
    engine::EngineConfig cfg;
    cfg.sensors.render = engine::RenderMode::kAlways;
    cfg.sensors.isa = engine::enum_from_name<engine::Isa>(isa).value();
    engine::Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
    if (n != static_cast<int>(scene.starts.size())) {
      scene.starts.clear();
      for (int j = 0; j < n; ++j)
        scene.starts.push_back({1.0 + 5.0 * (j % 10), -7.5 + 10.0 * (j / 10), 3.0 + 0.3 * (j % 7)});
    }
    return engine::compile(cfg, scene, true);
  }
};

using bench::raw_frame;
using bench::RawDrones;
// Bare-API reference (bench/raw_embree.hpp): the static triangles, and the drone spheres unless kNone.
struct RawScene : bench::RawScene {
  explicit RawScene(const Fixture& f, RawDrones drones = RawDrones::kFlat, bool curves = false)
      : bench::RawScene(f.m, f.d, drones, curves) {}
};

enum Kind { kDepth, kGray };

// depth_sum: the frames' summed depth (m), equal for engine and reference when both see the same world.
void report(benchmark::State& state, const Fixture& f, Kind kind, int packet, double depth_sum = 0) {
  const auto& cam = kind == kDepth ? f.m.cfg.sensors.depth : f.m.cfg.sensors.gray;
  const double rays = double(cam.width) * cam.height * f.d.n;
  state.counters["frames/s"] = benchmark::Counter(f.d.n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["Mrays/s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s/agent"] = benchmark::Counter(f.d.n, benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
  if (kind == kDepth) state.counters["mean_depth"] = depth_sum / rays;
  state.SetLabel(engine::render_isa(*f.m.world->render) + " x" + std::to_string(packet));
}

void BM_Engine(benchmark::State& state, Kind kind, std::string isa) {
  Fixture f(static_cast<int>(state.range(0)), isa);
  for (auto _ : state) {
    for (int i = 0; i < f.d.n; ++i) {
      if (kind == kDepth) engine::render_depth(f.m, f.d, i);
      else engine::render_gray(f.m, f.d, i);
    }
    benchmark::DoNotOptimize(f.d.depth.data());
    benchmark::DoNotOptimize(f.d.gray.data());
  }
  double depth_sum = 0;
  for (float z : f.d.depth) depth_sum += z;
  report(state, f, kind, engine::render_packet_width(*f.m.world->render), depth_sum);
}

// packet: 0 = the engine's width for the ISA, else force 16 / 8 / 4 lanes.
void BM_Raw(benchmark::State& state, Kind kind, std::string isa, RawDrones drones = RawDrones::kFlat,
            bool curves = false, int packet = 0) {
  Fixture f(static_cast<int>(state.range(0)), isa);
  RawScene raw(f, drones, curves);
  if (packet) raw.packet = packet;
  std::vector<CameraRays> cams;
  for (int i = 0; i < f.d.n; ++i)
    cams.push_back(kind == kDepth ? engine::depth_camera(f.m, f.d, i) : engine::gray_camera(f.m, f.d, i));
  double sum = 0;
  for (auto _ : state) {
    sum = 0;
    for (const auto& c : cams) sum += raw_frame(raw, c);
    benchmark::DoNotOptimize(sum);
  }
  report(state, f, kind, raw.packet, sum);
}

// Episode-level cost per tick: update the drone spheres and rebuild their BVH.
void BM_MoveDrones(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), "auto");
  for (auto _ : state) {
    for (int j = 0; j < f.d.n; ++j) f.d.pos[j].x() += 1e-3;
    engine::move_drones(f.m, f.d);
  }
}

// The detector alone on the gray frames of agents 0..n-1, with its precision and recall
// against the ground-truth boxes of the same frames.
void BM_Detect(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), "auto");
  for (int i = 0; i < f.d.n; ++i) engine::render_gray(f.m, f.d, i);
  for (auto _ : state)
    for (int i = 0; i < f.d.n; ++i) engine::detect_agent(f.m, f.d, i);
  const auto& s = f.m.cfg.sensors;
  // Recall over every visible drone, and over those with at least min_box_pixels visible.
  engine::DetectionScore score, score_big;
  std::vector<int> ids;
  for (int i = 0; i < f.d.n; ++i) {
    engine::render_drone_ids(f.m, f.d, i, ids);
    std::vector<engine::NormBox> truth, big;
    for (const auto& b : engine::id_boxes(ids, s.gray.width, s.gray.height, s.gray.wraps())) {
      engine::NormBox nb;
      engine::normalise_box(b, s.gray.width, s.gray.height, nb.data());
      truth.push_back(nb);
      if (b.pixels >= s.min_box_pixels) big.push_back(nb);
    }
    const float* det = engine::detections_of(f.m, f.d, i).data();
    score += engine::score_detections(det, f.d.detection_count[i], truth);
    score_big += engine::score_detections(det, f.d.detection_count[i], big);
  }
  state.counters["recall_big"] = score_big.recall();
  state.counters["s/agent"] = benchmark::Counter(f.d.n, benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
  state.counters["truths"] = score.truths;
  state.counters["precision"] = score.precision();
  state.counters["recall"] = score.recall();
}

// Eq. (1) neighbour sets: the engine's analytic grid test against Embree occlusion rays
// (rtcOccluded1 on the static obstacles) for the same range and sector candidates.
void BM_NeighbourAnalytic(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), "auto");
  for (auto _ : state) engine::neighbour_set(f.m, f.d);
  state.counters["links"] = static_cast<double>(f.d.nb_index.size());
}

void BM_NeighbourEmbree(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), "auto");
  RawScene raw(f, RawDrones::kNone);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  std::size_t links = 0;
  for (auto _ : state) {
    links = 0;
    for (int i = 0; i < f.d.n; ++i) {
      const engine::Vec3 los(std::cos(f.d.heading[i]), std::sin(f.d.heading[i]), 0.0);
      for (int j = 0; j < f.d.n; ++j) {
        const engine::Vec3 pij = f.d.pos[j] - f.d.pos[i];
        const double dist = pij.norm();
        if (i == j || dist > f.m.cfg.fov.range || pij.dot(los) < f.m.cos_half_fov * dist) continue;
        RTCRay ray{};
        ray.org_x = static_cast<float>(f.d.pos[i].x()), ray.org_y = static_cast<float>(f.d.pos[i].y());
        ray.org_z = static_cast<float>(f.d.pos[i].z());
        ray.dir_x = static_cast<float>(pij.x()), ray.dir_y = static_cast<float>(pij.y());
        ray.dir_z = static_cast<float>(pij.z());
        ray.tnear = 0.0f, ray.tfar = 1.0f, ray.mask = ~0u;
        rtcOccluded1(raw.scene, &ctx, &ray);
        links += ray.tfar >= 0;  // tfar = -inf when blocked
      }
    }
    benchmark::DoNotOptimize(links);
  }
  state.counters["links"] = static_cast<double>(links);
}

// What a scene drawn per episode costs at reset (scenes/forest_random.yaml): the draw (Poisson
// forest) and its World, the obstacle grid and (range 1) the Embree device and BVH.
void BM_DrawWorld(benchmark::State& state) {
  const bool render = state.range(0) != 0;
  engine::EngineConfig cfg;
  const engine::Scene dist = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest_random.yaml");
  std::uint64_t seed = 0;
  double trees = 0;
  for (auto _ : state) {
    const auto world = engine::build_world(cfg, scenes::draw_scene(dist, seed++), render);
    trees += static_cast<double>(world->scene.cylinders.size());
    benchmark::DoNotOptimize(world.get());
  }
  state.counters["trees"] = trees / static_cast<double>(seed);
}
BENCHMARK(BM_DrawWorld)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_NeighbourAnalytic)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NeighbourEmbree)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_Engine, Depth, kDepth, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, Depth, kDepth, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, Gray, kGray, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, Gray, kGray, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, DepthAvx2, kDepth, "avx2")->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthAvx2, kDepth, "avx2")->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthAvx2x16, kDepth, "avx2", RawDrones::kFlat, false, 16)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthCurves, kDepth, "auto", RawDrones::kFlat, true)->Arg(5)->Unit(benchmark::kMillisecond);
// The ray ceiling: the same rays against the static triangles alone (no drones to hit).
BENCHMARK_CAPTURE(BM_Raw, DepthStatic, kDepth, "auto", RawDrones::kNone)->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, GrayStatic, kGray, "auto", RawDrones::kNone)->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MoveDrones)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Detect)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
