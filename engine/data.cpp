#include "engine/data.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "engine/failure.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/rng.hpp"
#include "engine/wind.hpp"

namespace swarmsim::engine {

ObservedSizes observed_sizes(const Model& m) {
  const auto n = static_cast<std::size_t>(m.n_agents);
  ObservedSizes z;
  z.imu = n * kImuSize;
  if (!m.render_frames) return z;
  const auto& s = m.cfg.sensors;
  z.gray = n * s.gray.width * s.gray.height;
  z.depth = n * s.depth.width * s.depth.height;
  z.detections = n * s.max_detections * kBoxSize;
  z.detection_count = n;
  return z;
}

Data::Data(const Model& m, const Observed* into) : n(m.n_agents), world(m.world) {
  const auto un = static_cast<std::size_t>(n);
  pos.resize(un), vel.resize(un), acc.resize(un), att.resize(un), rate.resize(un);
  thrust.resize(un), heading.resize(un), waypoint.resize(un), crashed.resize(un), crash_hit.resize(un), crash_time.resize(un);
  action.resize(un), cmd.resize(un);
  fault.resize(un), failed.resize(un), fail_time.resize(un);
  queued.resize(un * m.cfg.faults.command_latency);
  if (m.cfg.wind.on()) wind.resize(m.cfg.sim.inner_steps);
  integrators.reserve(un);
  for (int i = 0; i < n; ++i) integrators.emplace_back(m.cfg.quad);
  nb_offset.assign(un + 1, 0);
  if (m.fov_memory_ticks > 0) {
    seen_step.resize(un * un);
    known_offset.assign(un + 1, 0);
  }
  ref_dir.resize(un);
  inner_pos.resize(un * m.cfg.sim.inner_steps);
  if (into) {
    imu = into->imu, gray = into->gray, depth = into->depth, detections = into->detections;
    detection_count = into->detection_count;
  } else {
    const ObservedSizes z = observed_sizes(m);
    own_floats_.resize(z.imu + z.depth + z.detections);
    own_gray_.resize(z.gray);
    own_counts_.resize(z.detection_count);
    float* f = own_floats_.data();
    imu = {f, z.imu}, depth = {f + z.imu, z.depth}, detections = {f + z.imu + z.depth, z.detections};
    gray = own_gray_;
    detection_count = own_counts_;
  }
  if (m.render_frames) render = make_render_state(m, n);
  if (const std::size_t slots = m.render_frames ? m.cfg.faults.frame_latency : 0) {
    const ObservedSizes z = observed_sizes(m);
    late.gray.resize(slots * z.gray), late.depth.resize(slots * z.depth);
    late.boxes.resize(slots * z.detections), late.count.resize(slots * z.detection_count);
  }
}

Data::Data(Data&&) noexcept = default;
Data& Data::operator=(Data&&) noexcept = default;
Data::~Data() = default;

void reset(const Model& m, Data& d, std::uint64_t seed) {
  d.seed = seed;
  d.step = 0;
  d.t = 0;
  d.done = d.success = false;
  d.metrics = MetricSums{};
  d.policy_failures = 0;
  d.digest.reset();
  if (m.draw) {
    Scene drawn = m.draw(seed);
    if (static_cast<int>(drawn.starts.size()) != d.n)
      throw ConfigError("scene '" + m.scene.name + "': the scene drawn for seed " + std::to_string(seed) + " has " +
                        std::to_string(drawn.starts.size()) + " drones, the model " + std::to_string(d.n));
    const std::string text = write_config(drawn);  // the digest covers the whole drawn scene
    d.digest.update(text.data(), text.size());
    d.world = build_world(m.cfg, std::move(drawn), m.render_frames);
  } else {
    d.world = m.world;
  }
  const Scene& scene = d.world->scene;
  std::fill(d.seen_step.begin(), d.seen_step.end(), kNeverSeen);
  const double jitter = m.cfg.sim.start_jitter;
  for (int i = 0; i < d.n; ++i) {
    const RngKey key{seed, static_cast<std::uint64_t>(i), 0, Stream::kStart};
    QuadState s;
    s.p = to_vec(scene.starts[i]);
    s.p.x() += jitter * (2 * uniform(key, 0) - 1);
    s.p.y() += jitter * (2 * uniform(key, 1) - 1);
    s.thrust = m.cfg.quad.mass * kGravity;
    const Vec3 to_goal = to_vec(scene.waypoints.front()) - s.p;
    const double yaw = std::atan2(to_goal.y(), to_goal.x());
    s.q = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())).normalized();
    d.pos[i] = s.p, d.vel[i] = s.v, d.att[i] = s.q, d.rate[i] = s.w, d.thrust[i] = s.thrust;
    d.acc[i] = Vec3::Zero();
    d.heading[i] = yaw;
    d.waypoint[i] = 0;
    d.crashed[i] = 0;
    d.crash_hit[i] = CrashHit::kNothing;
    d.crash_time[i] = 0;
    d.fault[i].clear();
    d.action[i] = d.cmd[i] = Vec3::Zero();
  }
  std::fill(d.queued.begin(), d.queued.end(), Vec3::Zero());
  draw_failures(m, d);
  reset_wind(m, d);
}

Data make_data(const Model& m, std::uint64_t seed) {
  Data d(m);
  reset(m, d, seed);
  return d;
}

}  // namespace swarmsim::engine
