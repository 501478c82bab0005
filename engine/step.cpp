#include "engine/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <numeric>

#include "engine/detector.hpp"
#include "engine/failure.hpp"
#include "engine/metrics.hpp"
#include "engine/perception.hpp"
#include "engine/render.hpp"
#include "engine/rng.hpp"
#include "engine/sensor_faults.hpp"
#include "engine/wind.hpp"

namespace swarmsim::engine {

namespace {

std::string text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x(), v.y(), v.z());
  return buf;
}

// Beyond any flight: the integrator has left the physics (v_max is at most 100 m/s).
constexpr double kDivergedSpeed = 1e3;      // m/s
constexpr double kDivergedDistance = 1e7;   // m from the origin

// "" for a state that can still be flown, else what is wrong with it.
std::string diverged(const QuadState& s) {
  const bool finite = s.p.allFinite() && s.v.allFinite() && s.q.coeffs().allFinite() && s.w.allFinite() &&
                      std::isfinite(s.thrust);
  if (!finite) return "not a number, p " + text(s.p) + ", v " + text(s.v);
  if (s.v.norm() > kDivergedSpeed || s.p.norm() > kDivergedDistance)
    return "p " + text(s.p) + ", v " + text(s.v);
  return "";
}

constexpr double kDeg = M_PI / 180.0;

// Eq. (2): heading along the direction of motion plus N(mu, sigma^2) jitter (and the glances of
// los.glance_deg); below walking speed the commanded direction (then the previous heading)
// stands in for the velocity.
double line_of_sight(const Model& m, const Data& d, int i) {
  constexpr double kMinSpeed = 0.1;  // m/s
  double base = d.heading[i];
  if (std::hypot(d.vel[i].x(), d.vel[i].y()) > kMinSpeed)
    base = std::atan2(d.vel[i].y(), d.vel[i].x());
  else if (std::hypot(d.cmd[i].x(), d.cmd[i].y()) > kMinSpeed)
    base = std::atan2(d.cmd[i].y(), d.cmd[i].x());
  const RngKey key{d.seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(d.step),
                   Stream::kLos};
  double eps = (m.cfg.los.mu_deg + m.cfg.los.sigma_deg * normal(key)) * kDeg;
  if (m.cfg.los.glance_deg > 0) {
    const double phase = 2 * M_PI * uniform(RngKey{d.seed, static_cast<std::uint64_t>(i), 0, Stream::kGlance}, 0);
    eps += m.cfg.los.glance_deg * kDeg * std::sin(2 * M_PI * d.t / m.cfg.los.glance_period + phase);
  }
  return std::remainder(base + eps, 2 * M_PI);
}

void mark_crash(Data& d, int i, CrashHit hit, double t) {
  if (d.crashed[i]) return;
  d.crashed[i] = 1;
  d.crash_hit[i] = hit;
  d.crash_time[i] = t;
  ++d.metrics.crashes;
}

// Ground, obstacle and drone-drone contact at every inner tick of the last advance.
void contacts(const Model& m, Data& d) {
  const double r = m.cfg.quad.r_body;
  const int steps = m.cfg.sim.inner_steps;
  const World& w = *d.world;
  thread_local std::vector<int> order;
  for (int k = 0; k < steps; ++k) {
    auto p = [&](int i) -> const Vec3& { return d.inner_pos[static_cast<std::size_t>(i) * steps + k]; };
    const double t = d.t + (k + 1) * m.dt_inner;  // d.t is still the tick's start
    for (int i = 0; i < d.n; ++i) {
      if (d.crashed[i] || (failed(d, i) && d.failed[i] != kFalling)) continue;
      const bool ground = w.scene.ground && p(i).z() < r;
      if (ground || w.obstacles.distance(w.scene, p(i), r) < r) {
        if (!failed(d, i)) mark_crash(d, i, ground ? CrashHit::kGround : CrashHit::kObstacle, t);
        else d.failed[i] = kDown, d.pos[i] = p(i), d.vel[i] = d.acc[i] = Vec3::Zero();  // a failure is no crash
      }
    }
    // Sweep along x: only pairs closer than 2r in x can touch.
    order.resize(d.n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return p(a).x() != p(b).x() ? p(a).x() < p(b).x() : a < b;
    });
    for (int a = 0; a < d.n; ++a)
      for (int b = a + 1; b < d.n && p(order[b]).x() - p(order[a]).x() < 2 * r; ++b) {
        const int i = order[a], j = order[b];
        // A survivor that hits a failed drone crashes; failed drones do not crash.
        if (gone(d, i) || gone(d, j) || (failed(d, i) && failed(d, j))) continue;
        if ((p(i) - p(j)).squaredNorm() < 4 * r * r) {
          if (!failed(d, i)) mark_crash(d, i, CrashHit::kDrone, t);
          if (!failed(d, j)) mark_crash(d, j, CrashHit::kDrone, t);
        }
      }
  }
}

void fold_digest(const Model& m, Data& d) {
  d.digest.update(&d.step, sizeof d.step);
  d.digest.update(d.pos);
  d.digest.update(d.vel);
  d.digest.update(d.att);
  d.digest.update(d.rate);
  d.digest.update(d.thrust);
  d.digest.update(d.heading);
  d.digest.update(d.waypoint);
  d.digest.update(d.crashed);
  if (m.cfg.failure.count > 0) d.digest.update(d.failed);
}

}  // namespace

void begin_observe(const Model& m, Data& d, ItemClock* clock) {
  timed(clock, kBookkeeping, [&] { apply_failures(m, d); });
  timed(clock, kDynamics, [&] { step_wind(m, d); });
  timed(clock, kPerception, [&] { neighbour_set(m, d); });
  timed(clock, kBookkeeping, [&] { accumulate_metrics(m, d); });
  if (m.render_frames) timed(clock, kRender, [&] { move_drones(m, d); });
}

void observe_agent(const Model& m, Data& d, int i, ItemClock* clock) {
  timed(clock, kPerception, [&] { imu_sample(m, d, i); });
  if (m.render_frames && !failed(d, i)) {  // a failed drone's cameras are off: its frames keep the last ones
    const bool dropped = frame_dropped(m, d, i);
    if (!dropped) {
      timed(clock, kRender, [&] { render_agent(m, d, i); });
      timed(clock, kPerception, [&] {
        detect_agent(m, d, i);
        corrupt_frame(m, d, i);
      });
    }
    timed(clock, kPerception, [&] { delay_frames(m, d, i, dropped); });
  }
}

void advance_agent(const Model& m, Data& d, int i) {
  const int steps = m.cfg.sim.inner_steps;
  Vec3* trace = d.inner_pos.data() + static_cast<std::size_t>(i) * steps;
  if (d.crashed[i] || holds_still(d, i)) {  // a crashed drone lies where it hit, a failed one holds
    std::fill(trace, trace + steps, d.pos[i]);
    d.vel[i] = d.acc[i] = Vec3::Zero();
    return;
  }
  // A broken agent stays where it is; raise_faults stops the run after this parallel loop.
  const auto broken = [&](std::string why) {
    d.fault[i] = std::move(why);
    std::fill(trace, trace + steps, d.pos[i]);
  };
  if (!d.action[i].allFinite()) return broken("the policy commanded a non-finite velocity " + text(d.action[i]));
  const bool falling = d.failed[i] == kFalling;  // motors off: no command, no thrust, no torque
  if (!falling) {
    d.cmd[i] = limit_command(m.cfg.limits, delayed_action(m, d, i), d.vel[i], m.cfg.sim.dt_control);
    d.heading[i] = line_of_sight(m, d, i);
  }
  QuadState s{d.pos[i], d.vel[i], d.att[i], d.rate[i], d.thrust[i]};
  QuadInput u;
  try {
    for (int k = 0; k < steps; ++k) {
      if (!falling) u = inner_control(m.cfg.quad, s, d.cmd[i], d.heading[i]);
      if (!d.wind.empty()) u.wind = d.wind[k];
      d.integrators[i].advance(s, u, m.dt_inner);
      trace[k] = s.p;
    }
  } catch (const std::exception& e) {
    return broken(std::string("the integrator failed: ") + e.what());
  }
  if (const std::string why = diverged(s); !why.empty()) return broken("the state diverged: " + why);
  d.pos[i] = s.p, d.vel[i] = s.v, d.att[i] = s.q, d.rate[i] = s.w, d.thrust[i] = s.thrust;
  d.acc[i] = quad_rates(m.cfg.quad, s, u).dv;
}

void raise_faults(const Data& d) {
  for (int i = 0; i < d.n; ++i)
    if (!d.fault[i].empty()) {
      char where[96];
      std::snprintf(where, sizeof where, "episode seed %llu, agent %d, tick %d (t = %.1f s): ",
                    static_cast<unsigned long long>(d.seed), i, d.step, d.t);
      throw NumericFault(where + d.fault[i]);
    }
}

void end_advance(const Model& m, Data& d) {
  contacts(m, d);
  const Scene& scene = d.world->scene;
  const int points = static_cast<int>(scene.waypoints.size());
  const double r_acc = scene.acceptance_radius;
  bool all_arrived = true;
  for (int i = 0; i < d.n; ++i) {
    if (failed(d, i)) continue;  // only the survivors have to arrive
    if (!d.crashed[i] && d.waypoint[i] < points &&
        (to_vec(scene.waypoints[d.waypoint[i]]) - d.pos[i]).norm() < r_acc)
      ++d.waypoint[i];
    all_arrived = all_arrived && !d.crashed[i] && d.waypoint[i] == points;
  }
  ++d.step;
  d.t = d.step * m.cfg.sim.dt_control;
  fold_digest(m, d);
  const bool crashed = d.metrics.crashes > 0;
  d.success = all_arrived && !crashed;
  d.done = all_arrived || (crashed && m.cfg.sim.stop_on_crash) ||
           d.t >= m.cfg.sim.t_max - 1e-9;
}

void observe(const Model& m, Data& d) {
  begin_observe(m, d);
  for (int i = 0; i < d.n; ++i) observe_agent(m, d, i);
}

void advance(const Model& m, Data& d) {
  for (int i = 0; i < d.n; ++i) advance_agent(m, d, i);
  raise_faults(d);
  end_advance(m, d);
}

}  // namespace swarmsim::engine
