// Render throughput on the forest: the engine's render stage against a raw-Embree packet
// reference that traces the same rays (same cameras, same triangles and spheres) with the bare
// API and nothing around it. Ratio = engine rays/s over raw rays/s.
//   bench_render --benchmark_filter='Depth|Gray'
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/detector.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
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
    cfg.sensors.render = "always";
    cfg.sensors.isa = isa;
    engine::Scene scene = scenes::load_scene(std::string(SWARMSIM_SOURCE_DIR) + "/scenes/forest.yaml");
    if (n != static_cast<int>(scene.starts.size())) {
      scene.starts.clear();
      for (int j = 0; j < n; ++j)
        scene.starts.push_back({1.0 + 5.0 * (j % 10), -7.5 + 10.0 * (j / 10), 3.0 + 0.3 * (j % 7)});
    }
    return engine::compile(cfg, scene, true);
  }
};

// Bare-API reference: one flat scene (static triangles + drone spheres), 4x4 (or 4x2) tiles.
struct RawScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  int packet = 16;
  // curves: trunks as native round linear curves instead of the engine's triangles.
  // with_drones false: the static obstacles only (what blocks lines of sight in eq. 1).
  explicit RawScene(const Fixture& f, bool curves = false, bool with_drones = true) {
    const std::string isa = engine::render_isa(*f.m.render);
    packet = engine::render_packet_width(*f.m.render);
    const std::string cfg = "isa=" + isa + ",frequency_level=" +
                            (isa == "avx512" ? "simd512" : isa == "avx2" ? "simd256" : "simd128") +
                            ",threads=1";
    device = rtcNewDevice(cfg.c_str());
    scene = rtcNewScene(device);
    engine::Scene tri_scene = f.m.scene;
    if (curves) tri_scene.cylinders.clear();
    const engine::StaticMesh mesh = engine::tessellate_scene(tri_scene);
    if (curves) {
      const auto& cyl = f.m.scene.cylinders;
      RTCGeometry c = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
      auto* cv = static_cast<float*>(rtcSetNewGeometryBuffer(c, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                            16, 2 * cyl.size()));
      auto* ci = static_cast<unsigned*>(rtcSetNewGeometryBuffer(c, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                                               4, cyl.size()));
      for (std::size_t k = 0; k < cyl.size(); ++k) {
        const float r = static_cast<float>(cyl[k].radius);
        const float x = static_cast<float>(cyl[k].x), y = static_cast<float>(cyl[k].y);
        const float seg[8] = {x, y, 0.0f, r, x, y, static_cast<float>(cyl[k].height), r};
        std::copy(seg, seg + 8, cv + 8 * k);
        ci[k] = static_cast<unsigned>(2 * k);
      }
      rtcCommitGeometry(c);
      rtcAttachGeometry(scene, c);
      rtcReleaseGeometry(c);
    }
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          12, mesh.vertices.size() / 3));
    std::copy(mesh.vertices.begin(), mesh.vertices.end(), vb);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             12, mesh.triangles.size() / 3));
    std::copy(mesh.triangles.begin(), mesh.triangles.end(), ib);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    if (!with_drones) {
      rtcCommitScene(scene);
      return;
    }
    RTCGeometry p = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* pb = static_cast<float*>(rtcSetNewGeometryBuffer(p, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          16, f.d.n));
    for (int j = 0; j < f.d.n; ++j) {
      pb[4 * j] = static_cast<float>(f.d.pos[j].x());
      pb[4 * j + 1] = static_cast<float>(f.d.pos[j].y());
      pb[4 * j + 2] = static_cast<float>(f.d.pos[j].z());
      pb[4 * j + 3] = static_cast<float>(f.m.cfg.quad.r_body);
    }
    rtcCommitGeometry(p);
    rtcAttachGeometry(scene, p);
    rtcReleaseGeometry(p);
    rtcCommitScene(scene);
  }
  ~RawScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

template <int N, class RayHit, class Intersect>
float raw_trace(RTCScene scene, const CameraRays& c, Intersect intersect) {
  constexpr int tw = N == 4 ? 2 : 4, th = N / tw;
  alignas(64) RayHit rh;
  alignas(64) int valid[N];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  float sum = 0;
  for (int py0 = 0; py0 < c.height; py0 += th) {
    for (int px0 = 0; px0 < c.width; px0 += tw) {
      for (int l = 0; l < N; ++l) {
        const int px = px0 + l % tw, py = py0 + l / tw;
        valid[l] = (px < c.width && py < c.height) ? -1 : 0;
        const float u = c.u(px), v = c.v(py);
        rh.ray.org_x[l] = c.org[0], rh.ray.org_y[l] = c.org[1], rh.ray.org_z[l] = c.org[2];
        rh.ray.dir_x[l] = c.fwd[0] + u * c.right[0] + v * c.up[0];
        rh.ray.dir_y[l] = c.fwd[1] + u * c.right[1] + v * c.up[1];
        rh.ray.dir_z[l] = c.fwd[2] + u * c.right[2] + v * c.up[2];
        rh.ray.tnear[l] = c.tnear, rh.ray.tfar[l] = c.tfar, rh.ray.time[l] = 0;
        rh.ray.mask[l] = ~0u, rh.ray.id[l] = l, rh.ray.flags[l] = 0;
        rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      }
      intersect(valid, scene, &ctx, &rh);
      for (int l = 0; l < N; ++l) sum += rh.ray.tfar[l] < 1e30f ? rh.ray.tfar[l] : 0.0f;
    }
  }
  return sum;
}

float raw_frame(const RawScene& raw, const CameraRays& c) {
  if (raw.packet == 16) return raw_trace<16, RTCRayHit16>(raw.scene, c, rtcIntersect16);
  if (raw.packet == 8) return raw_trace<8, RTCRayHit8>(raw.scene, c, rtcIntersect8);
  return raw_trace<4, RTCRayHit4>(raw.scene, c, rtcIntersect4);
}

enum Kind { kDepth, kGray };

void report(benchmark::State& state, const Fixture& f, Kind kind, int packet) {
  const auto& cam = kind == kDepth ? f.m.cfg.sensors.depth : f.m.cfg.sensors.gray;
  const double rays = double(cam.width) * cam.height * f.d.n;
  state.counters["frames/s"] = benchmark::Counter(f.d.n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["Mrays/s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s/agent"] = benchmark::Counter(f.d.n, benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
  state.SetLabel(engine::render_isa(*f.m.render) + " x" + std::to_string(packet));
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
  report(state, f, kind, engine::render_packet_width(*f.m.render));
}

// packet: 0 = the engine's width for the ISA, else force 16 / 8 / 4 lanes.
void BM_Raw(benchmark::State& state, Kind kind, std::string isa, bool curves = false, int packet = 0) {
  Fixture f(static_cast<int>(state.range(0)), isa);
  RawScene raw(f, curves);
  if (packet) raw.packet = packet;
  std::vector<CameraRays> cams;
  for (int i = 0; i < f.d.n; ++i)
    cams.push_back(kind == kDepth ? engine::depth_camera(f.m, f.d, i) : engine::gray_camera(f.m, f.d, i));
  for (auto _ : state) {
    float sum = 0;
    for (const auto& c : cams) sum += raw_frame(raw, c);
    benchmark::DoNotOptimize(sum);
  }
  report(state, f, kind, raw.packet);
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
    for (const auto& b : engine::id_boxes(ids, s.gray.width, s.gray.height)) {
      engine::NormBox nb;
      engine::normalise_box(b, s.gray.width, s.gray.height, nb.data());
      truth.push_back(nb);
      if (b.pixels >= s.min_box_pixels) big.push_back(nb);
    }
    const float* det = f.d.detections.data() + i * s.max_detections * 4;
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
  RawScene raw(f, false, false);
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

BENCHMARK(BM_NeighbourAnalytic)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NeighbourEmbree)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_Engine, Depth, kDepth, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, Depth, kDepth, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, Gray, kGray, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, Gray, kGray, "auto")->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, DepthAvx2, kDepth, "avx2")->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthAvx2, kDepth, "avx2")->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthAvx2x16, kDepth, "avx2", false, 16)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Raw, DepthCurves, kDepth, "auto", true)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MoveDrones)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Detect)->Arg(5)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
