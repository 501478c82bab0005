// Faults and perturbations (issue 29): drone failures, detector and frame faults, latencies,
// wind (motion blur: tests/engine/test_render.cpp). Each one checked against a closed form or a count with a binomial / Poisson bound.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/detector.hpp"
#include "engine/failure.hpp"
#include "engine/metrics.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "engine/sensor_faults.hpp"
#include "engine/step.hpp"
#include "engine/wind.hpp"

namespace swarmsim::engine {
namespace {

// `n` drones 3 m apart along x at 3 m altitude, their migration point 20 m along +y.
Scene line_scene(int n) {
  Scene s;
  s.name = "line";
  for (int i = 0; i < n; ++i) s.starts.push_back({3.0 * i, 0.0, 3.0});
  s.waypoints.push_back({3.0, 20.0, 3.0});
  return s;
}

// Two drones at a and b, their migration point `goal`.
Scene two_drones(const Triple& a, const Triple& b, const Triple& goal) {
  Scene s;
  s.name = "pair";
  s.starts = {a, b};
  s.waypoints.push_back(goal);
  return s;
}

// No jitter anywhere: what a test sees is what the perturbation did.
EngineConfig calm() {
  EngineConfig cfg;
  cfg.sim.start_jitter = 0;
  cfg.los.sigma_deg = 0;
  cfg.sim.t_max = 30;
  return cfg;
}

// Small frames for the sensing tests.
EngineConfig with_frames(EngineConfig cfg) {
  cfg.sensors.render = RenderMode::kAlways;
  cfg.sensors.gray = {.width = 160, .height = 120, .hfov_deg = 90.0};
  cfg.sensors.depth = {.width = 64, .height = 64, .hfov_deg = 90.0};
  return cfg;
}

// Every agent flies straight ahead (+y) at `speed`.
ActFn fly_north(double speed) {
  return [speed](std::span<Data* const> live) {
    for (Data* d : live)
      for (int i = 0; i < d->n; ++i) d->action[i] = Vec3(0, speed, 0);
  };
}

std::vector<int> scheduled(const Data& d) {
  std::vector<int> out;
  for (int i = 0; i < d.n; ++i)
    if (std::isfinite(d.fail_time[i])) out.push_back(i);
  return out;
}

// --- drone failure ---

TEST(Failure, CountAgentsFailPerEpisodeAtTimesInTheRange) {
  EngineConfig cfg = calm();
  cfg.failure = {.count = 2, .t_min = 3.0, .t_max = 7.0, .mode = FailureMode::kHover};
  const Model m = compile(cfg, line_scene(6), false);
  std::vector<int> chosen(6, 0);
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Data d = make_data(m, seed);
    const std::vector<int> who = scheduled(d);
    ASSERT_EQ(who.size(), 2u);
    for (int i : who) {
      ++chosen[i];
      EXPECT_GE(d.fail_time[i], 3.0);
      EXPECT_LE(d.fail_time[i], 7.0);
    }
    EXPECT_EQ(who, scheduled(make_data(m, seed)));  // a function of the seed
  }
  for (int i = 0; i < 6; ++i) EXPECT_GT(chosen[i], 3) << "agent " << i;  // 80 picks over 6 agents
  cfg.failure.count = 0;
  EXPECT_TRUE(scheduled(make_data(compile(cfg, line_scene(6), false), 1)).empty());
}

TEST(Failure, AHoveringFailedDroneHoldsItsPositionAndTheSurvivorsSucceed) {
  EngineConfig cfg = calm();
  cfg.failure = {.count = 1, .t_min = 1.0, .t_max = 1.0, .mode = FailureMode::kHover};
  Scene s = line_scene(3);
  s.acceptance_radius = 5;  // flying north, every drone passes the point
  const Model m = compile(cfg, s, false);
  Batch b(m, 4, 1);
  Data& d = b[0];
  const int f = scheduled(d).at(0);
  Vec3 held;
  bool seen_failed = false;
  while (!tick(m, b, fly_north(2.0)).empty()) {
    if (d.t <= 1.0 + 1e-9) {
      EXPECT_FALSE(failed(d, f));
      continue;
    }
    if (!seen_failed) held = d.pos[f], seen_failed = true;
    ASSERT_EQ(d.failed[f], kHovering);
    ASSERT_EQ(d.pos[f], held);  // bit for bit
    ASSERT_EQ(d.vel[f], Vec3::Zero());
  }
  ASSERT_TRUE(seen_failed);
  EXPECT_GT(held.y(), 0.3);  // it had started flying
  EXPECT_TRUE(d.success);    // the others reached the point, the failed one never will
  EXPECT_EQ(d.waypoint[f], 0);
  EXPECT_EQ(d.metrics.crashes, 0);
  const EpisodeMetrics e = episode_metrics(m, d);
  ASSERT_TRUE(e.failed_agents.has_value());
  ASSERT_EQ(e.failed_agents->size(), 1u);
  EXPECT_EQ((*e.failed_agents)[0].agent, f);
  EXPECT_EQ((*e.failed_agents)[0].t, 1.0);
  EXPECT_EQ((*e.failed_agents)[0].mode, "hover");
  cfg.failure.count = 0;
  const Model off = compile(cfg, s, false);
  EXPECT_FALSE(episode_metrics(off, make_data(off, 4)).failed_agents);
}

TEST(Failure, AFallingDroneDropsToTheGroundWithoutCountingAsACrash) {
  EngineConfig cfg = calm();
  cfg.failure = {.count = 1, .t_min = 2.0, .t_max = 2.0, .mode = FailureMode::kFall};
  const Model m = compile(cfg, line_scene(3), false);
  Batch b(m, 9, 1);
  Data& d = b[0];
  const int f = scheduled(d).at(0);
  double z_fail = 0;
  int falling_ticks = 0;
  while (!tick(m, b, fly_north(1.0)).empty() && d.t < 6.0) {
    if (d.failed[f] == kFalling) {
      if (falling_ticks++ == 0) z_fail = d.pos[f].z();
    }
  }
  EXPECT_EQ(d.failed[f], kDown);
  EXPECT_LT(d.pos[f].z(), m.cfg.quad.r_body);
  EXPECT_GT(d.pos[f].z(), 0.0);
  EXPECT_EQ(d.vel[f], Vec3::Zero());
  EXPECT_EQ(d.crashed[f], 0);
  EXPECT_EQ(d.metrics.crashes, 0);
  // From about 3 m: free fall to r_body takes sqrt(2 * 2.75 / g) = 0.75 s (drag and the thrust
  // lag add a tick or two).
  EXPECT_GT(z_fail, 2.5);
  EXPECT_GE(falling_ticks, 7);
  EXPECT_LE(falling_ticks, 10);
}

TEST(Failure, AVanishedDroneIsNeitherSeenNorRenderedNorCounted) {
  EngineConfig cfg = with_frames(calm());
  cfg.fov.omega_deg = 360;
  cfg.failure = {.count = 1, .t_min = 0.0, .t_max = 0.0, .mode = FailureMode::kVanish};
  const Scene s = two_drones({0.0, 0.0, 3.0}, {6.0, 0.0, 3.0}, {50.0, 0.0, 3.0});
  const Model m = compile(cfg, s, true);
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    Data d = make_data(m, seed);
    const int f = scheduled(d).at(0), other = 1 - f;
    observe(m, d);
    EXPECT_EQ(d.failed[f], kGone);
    EXPECT_TRUE(fov_neighbours(d, other).empty());
    EXPECT_EQ(d.detection_count[other], 0);
    accumulate_metrics(m, d);
    EXPECT_TRUE(std::isinf(d.metrics.d_min_uav));  // no pair of survivors
  }
  cfg.failure.count = 0;  // the same drones, none failing: they see each other
  const Model seen = compile(cfg, s, true);
  Data d = make_data(seen, 0);
  d.heading[0] = 0;
  d.att[0] = Quat::Identity();
  observe(seen, d);
  EXPECT_EQ(fov_neighbours(d, 0).size(), 1u);
  EXPECT_EQ(d.detection_count[0], 1);
}

TEST(Failure, AFailedDronesCamerasAreOff) {
  EngineConfig cfg = with_frames(calm());
  cfg.fov.omega_deg = 360;
  cfg.failure = {.count = 1, .t_min = 0.0, .t_max = 0.0, .mode = FailureMode::kHover};
  const Model m = compile(cfg, two_drones({0.0, 0.0, 3.0}, {6.0, 0.0, 3.0}, {50.0, 0.0, 3.0}), true);
  Data d = make_data(m, 2);
  const int f = scheduled(d).at(0), other = 1 - f;
  const std::vector<float> before_f(depth_of(m, d, f).begin(), depth_of(m, d, f).end());
  const std::vector<float> before_other(depth_of(m, d, other).begin(), depth_of(m, d, other).end());
  observe(m, d);
  ASSERT_EQ(d.failed[f], kHovering);
  EXPECT_TRUE(std::equal(before_f.begin(), before_f.end(), depth_of(m, d, f).begin()));  // not rendered
  EXPECT_FALSE(std::equal(before_other.begin(), before_other.end(), depth_of(m, d, other).begin()));
  EXPECT_EQ(d.detection_count[f], 0);
}

TEST(Failure, ASurvivorThatHitsAHoveringFailedDroneCrashesAlone) {
  EngineConfig cfg = calm();
  cfg.failure = {.count = 1, .t_min = 0.0, .t_max = 0.0, .mode = FailureMode::kHover};
  const Model m = compile(cfg, two_drones({0.0, 0.0, 3.0}, {0.0, 4.0, 3.0}, {0.0, 50.0, 3.0}), false);
  Batch b(m, 2, 1);
  Data& d = b[0];
  const int f = scheduled(d).at(0), other = 1 - f;
  const ActFn ram = [&](std::span<Data* const> live) {
    for (Data* e : live) e->action[other] = 2.0 * (e->pos[f] - e->pos[other]).normalized();
  };
  rollout(m, b, ram);
  EXPECT_EQ(d.crashed[other], 1);
  EXPECT_EQ(d.crashed[f], 0);
  EXPECT_EQ(d.metrics.crashes, 1);
  EXPECT_FALSE(d.success);
}

TEST(Failure, NoSurvivorIsAConfigError) {
  EngineConfig cfg = calm();
  cfg.failure.count = 3;
  EXPECT_THROW(compile(cfg, line_scene(3), false), ConfigError);
}

// --- detector and frame faults ---

// Agent 0 looking along +x at agent 1, 8 m ahead.
struct FacingPair {
  Model m;
  Data d;
  explicit FacingPair(const EngineConfig& cfg)
      : m(compile(cfg, two_drones({0.0, 0.0, 5.0}, {8.0, 0.0, 5.0}, {100.0, 0.0, 5.0}), true)), d(make_data(m, 3)) {
    d.heading[0] = 0;
    d.att[0] = Quat::Identity();
    move_drones(m, d);
    render_agent(m, d, 0);
  }
  // Boxes the detector reports at tick `step` (its draws are keyed by the tick).
  int boxes_at(int step) {
    d.step = step;
    detect_agent(m, d, 0);
    corrupt_frame(m, d, 0);
    return d.detection_count[0];
  }
};

// |count - p N| within 4 standard deviations of a binomial.
void expect_binomial(int count, int trials, double p) {
  const double sd = std::sqrt(trials * p * (1 - p));
  EXPECT_NEAR(count, p * trials, 4 * sd) << count << " of " << trials << " at p = " << p;
}

TEST(SensorFaults, MissRateDropsAboutPNOfNDetections) {
  EngineConfig cfg = with_frames(calm());
  cfg.sensors.detection_dropout = 0.3;
  FacingPair s(cfg);
  constexpr int kFrames = 600;
  int misses = 0;
  for (int t = 0; t < kFrames; ++t) misses += s.boxes_at(t) == 0;
  expect_binomial(misses, kFrames, 0.3);
  cfg.sensors.detection_dropout = 0;
  FacingPair clean(cfg);
  for (int t = 0; t < 20; ++t) EXPECT_EQ(clean.boxes_at(t), 1);
}

TEST(SensorFaults, FalsePositivesArePoissonPerFrameAndInsideTheImage) {
  EngineConfig cfg = with_frames(calm());
  cfg.faults.false_positives = 0.5;
  FacingPair s(cfg);
  constexpr int kFrames = 600;
  int extra = 0;
  for (int t = 0; t < kFrames; ++t) {
    const int n = s.boxes_at(t);
    extra += n - 1;
    const std::span<const float> boxes = detections_of(s.m, s.d, 0);
    for (float v : boxes) {
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
    }
  }
  // Poisson: mean and variance 0.5 per frame.
  EXPECT_NEAR(extra, 0.5 * kFrames, 4 * std::sqrt(0.5 * kFrames));
  cfg.faults.false_positives = 200;  // more than the free slots: capped at K
  FacingPair full(cfg);
  EXPECT_EQ(full.boxes_at(1), cfg.sensors.max_detections);
}

TEST(SensorFaults, DepthDropoutZeroesAboutPOfThePixels) {
  EngineConfig cfg = with_frames(calm());
  cfg.faults.depth_dropout = 0.1;
  FacingPair s(cfg);
  s.boxes_at(5);
  const std::span<const float> depth = depth_of(s.m, std::as_const(s.d), 0);
  const int zeros = static_cast<int>(std::ranges::count(depth, 0.0f));
  expect_binomial(zeros, static_cast<int>(depth.size()), 0.1);
}

// Frames of agent 0 per tick while the swarm flies: a hash of gray, depth and boxes.
std::vector<std::string> frame_hashes(const EngineConfig& cfg, int ticks) {
  const Model m = compile(cfg, line_scene(3), true);
  Batch b(m, 11, 1);
  std::vector<std::string> out;
  for (int t = 0; t < ticks; ++t) {
    tick(m, b, fly_north(2.0));
    Digest h;
    h.update(gray_of(m, std::as_const(b[0]), 0));
    h.update(depth_of(m, std::as_const(b[0]), 0));
    h.update(detections_of(m, b[0], 0));
    out.push_back(h.hex());
  }
  return out;
}

TEST(SensorFaults, FrameLatencyShowsTheFrameOfKTicksAgo) {
  const EngineConfig cfg = with_frames(calm());
  EngineConfig late = cfg;
  late.faults.frame_latency = 3;
  const auto now = frame_hashes(cfg, 12), seen = frame_hashes(late, 12);
  for (int t = 0; t < 12; ++t) EXPECT_EQ(seen[t], now[std::max(t - 3, 0)]) << "tick " << t;
  EXPECT_NE(now[0], now[11]);  // the frames do change
}

TEST(SensorFaults, FrameDropRepeatsTheLastFrameAboutPNTimes) {
  EngineConfig cfg = with_frames(calm());
  cfg.faults.frame_drop = 0.25;
  const Model m = compile(cfg, line_scene(3), true);
  Data d = make_data(m, 5);
  constexpr int kTicks = 800;
  int drops = 0;
  for (int t = 1; t <= kTicks; ++t) {
    d.step = t;
    drops += frame_dropped(m, d, 0);
  }
  expect_binomial(drops, kTicks, 0.25);
  d.step = 0;
  EXPECT_FALSE(frame_dropped(m, d, 0));  // the first frame always arrives
  cfg.faults.frame_drop = 1.0;  // every frame after the first is lost
  const auto frozen = frame_hashes(cfg, 6);
  for (const auto& h : frozen) EXPECT_EQ(h, frozen[0]);
  cfg.faults.frame_latency = 2;  // and late: still the first frame
  EXPECT_EQ(frame_hashes(cfg, 6), frozen);
}

// --- command latency ---

TEST(CommandLatency, DelaysTheCommandByExactlyKTicks) {
  constexpr int kLag = 4;
  // A command that changes every tick.
  const auto command = [](int t) { return Vec3(std::sin(0.3 * t), 1.0 + 0.1 * t, 0.05 * std::cos(t)); };
  const auto run = [&](int latency, int shift) {
    EngineConfig cfg = calm();
    cfg.faults.command_latency = latency;
    const Model m = compile(cfg, line_scene(2), false);
    Data d = make_data(m, 1);
    std::vector<Vec3> pos;
    for (int t = 0; t < 40; ++t) {
      observe(m, d);
      for (int i = 0; i < d.n; ++i) d.action[i] = t >= shift ? command(t - shift) : Vec3::Zero();
      advance(m, d);
      pos.push_back(d.pos[1]);
    }
    return std::pair{pos, d.digest.hex()};
  };
  const auto late = run(kLag, 0), shifted = run(0, kLag), prompt = run(0, 0);
  EXPECT_EQ(late.second, shifted.second);  // bit for bit the same flight
  EXPECT_EQ(late.first, shifted.first);
  EXPECT_NE(late.second, prompt.second);
}

// --- wind ---

TEST(Wind, ConstantWindGivesAHoveringDroneTheDriftOfTheDragLaw) {
  // The velocity loop (gain kv) fights the drag force drag (w - v): at rest in the loop
  // m kv v = drag (w - v) + drag v, i.e. v = drag w / (m kv) (the loop compensates drag on v only).
  EngineConfig cfg = calm();
  cfg.wind.mean = {6.0, -3.0, 0.0};
  cfg.sim.t_max = 20;
  const Model m = compile(cfg, line_scene(1), false);
  Batch b(m, 0, 1);
  rollout(m, b, [](std::span<Data* const> live) {
    for (Data* d : live) d->action[0] = Vec3::Zero();
  });
  const auto& q = m.cfg.quad;
  const Vec3 drift = q.drag / (q.mass * q.kv) * Vec3(6.0, -3.0, 0.0);
  EXPECT_NEAR(b[0].vel[0].x(), drift.x(), 0.02 * std::abs(drift.x()));
  EXPECT_NEAR(b[0].vel[0].y(), drift.y(), 0.02 * std::abs(drift.y()));
  EXPECT_NEAR(b[0].vel[0].z(), 0.0, 1e-3);
  EXPECT_GT(b[0].pos[0].x(), 2.5);  // it drifted downwind (0.2 m/s for most of 20 s)
}

TEST(Wind, GustsHaveTheirSigmaAndCorrelationTime) {
  EngineConfig cfg = calm();
  cfg.wind.gust_sigma = {1.0, 2.0, 0.5};
  cfg.wind.gust_length = 1.0;  // with no mean wind: a correlation time of 1 s = 100 inner ticks
  const Model m = compile(cfg, line_scene(1), false);
  Data d = make_data(m, 21);
  std::vector<Vec3> g;
  for (int t = 0; t < 20000; ++t, ++d.step) {
    step_wind(m, d);
    g.insert(g.end(), d.wind.begin(), d.wind.end());
  }
  const int n = static_cast<int>(g.size()), lag = 100;
  for (int a = 0; a < 3; ++a) {
    double var = 0, cov = 0;
    for (int k = 0; k < n; ++k) var += g[k][a] * g[k][a];
    for (int k = 0; k + lag < n; ++k) cov += g[k][a] * g[k + lag][a];
    var /= n, cov /= n - lag;
    EXPECT_NEAR(std::sqrt(var), to_vec(cfg.wind.gust_sigma)[a], 0.1 * to_vec(cfg.wind.gust_sigma)[a]) << a;
    EXPECT_NEAR(cov / var, std::exp(-1.0), 0.08) << a;  // e^{-lag dt / tau}
  }
  cfg.wind = WindConfig{};
  EXPECT_TRUE(make_data(compile(cfg, line_scene(1), false), 21).wind.empty());
}

// --- everything at once ---

TEST(Perturbations, DigestsDoNotDependOnThreadCount) {
  EngineConfig cfg = with_frames(EngineConfig{});
  cfg.sim.t_max = 3;
  cfg.failure = {.count = 2, .t_min = 0.5, .t_max = 2.0, .mode = FailureMode::kFall};
  cfg.sensors.detection_dropout = 0.2;
  cfg.sensors.box_jitter = 0.01;
  cfg.sensors.depth_noise = 0.02;
  cfg.sensors.exposure = 0.03;
  cfg.sensors.blur_samples = 4;
  cfg.faults = {.false_positives = 0.5, .depth_dropout = 0.05, .frame_drop = 0.2, .frame_latency = 2,
                .command_latency = 1};
  cfg.wind = {.mean = {2.0, 1.0, 0.0}, .gust_sigma = {1.0, 1.0, 0.3}, .gust_length = 10.0};
  const Model m = compile(cfg, line_scene(8), true);
  const auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Batch b(m, 30, 3);
    Digest frames;
    rollout(m, b, fly_north(2.0), [&](const Data& d) {
      frames.update(d.gray);
      frames.update(d.depth);
      frames.update(d.detections);
    });
    std::vector<std::string> out{frames.hex()};
    for (auto& d : b.episodes()) out.push_back(d.digest.hex());
    return out;
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);
}

TEST(Perturbations, OutOfRangeValuesNameTheirKey) {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      read_config<EngineConfig>(YAML::Load(text), "bad.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  for (const char* bad : {"faults: {frame_drop: 1.5}", "faults: {depth_dropout: -0.1}", "failure: {t_min: -1}",
                          "faults: {command_latency: -2}", "failure: {mode: explode}", "wind: {gust_sigma: [1, -1, 0]}"}) {
    const std::string msg = error_of(bad);
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find(key + "."), std::string::npos) << bad << ": " << msg;
  }
}

}  // namespace
}  // namespace swarmsim::engine
