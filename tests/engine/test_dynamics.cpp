// Quadrotor dynamics against closed forms, the inner controller's closed loop, command limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/dynamics.hpp"

namespace swarmsim::engine {
namespace {

constexpr double kTick = 0.01;  // s, inner-controller period

QuadState hover_state(const QuadConfig& cfg, const Vec3& p) {
  QuadState s;
  s.p = p;
  s.thrust = cfg.mass * kGravity;
  return s;
}

// Open loop: the same input for n ticks; on_tick sees the time and state after each tick.
void drive(Quadrotor& q, const QuadInput& u, int n,
           const std::function<void(double, const QuadState&)>& on_tick = {}) {
  for (int k = 1; k <= n; ++k) {
    q.advance(u, kTick);
    if (on_tick) on_tick(k * kTick, q.state());
  }
}

// Closed loop at 100 Hz through the inner controller.
void fly(const QuadConfig& cfg, Quadrotor& q, const Vec3& v_des, double yaw_des,
         double seconds, const std::function<void(double, const QuadState&)>& on_tick = {}) {
  const int n = static_cast<int>(std::lround(seconds / kTick));
  for (int k = 1; k <= n; ++k) {
    q.advance(inner_control(cfg, q.state(), v_des, yaw_des), kTick);
    if (on_tick) on_tick(k * kTick, q.state());
  }
}

double yaw_of(const Quat& q) {
  const Vec3 x = q * Vec3::UnitX();
  return std::atan2(x.y(), x.x());
}

double tilt_of(const Quat& q) { return std::acos(std::clamp((q * Vec3::UnitZ()).z(), -1.0, 1.0)); }

TEST(QuadRates, HoverIsAnEquilibriumAndQuaternionRateIsHalfQTimesOmega) {
  QuadConfig cfg;
  QuadState s = hover_state(cfg, Vec3(1, 2, 3));
  QuadInput u;
  u.thrust_cmd = cfg.mass * kGravity;
  QuadRates r = quad_rates(cfg, s, u);
  EXPECT_NEAR(r.dv.norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.dthrust, 0.0, 1e-12);

  s.q = Quat(Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()));
  s.w = Vec3(0.3, -1.2, 2.0);
  r = quad_rates(cfg, s, u);
  const Quat half_qw = s.q * Quat(0.0, s.w.x(), s.w.y(), s.w.z());
  EXPECT_NEAR((r.dq - 0.5 * Eigen::Vector4d(half_qw.w(), half_qw.x(), half_qw.y(), half_qw.z()))
                  .norm(),
              0.0, 1e-12);
  // The thrust target is clamped to the airframe's range.
  u.thrust_cmd = 10 * cfg.thrust_max;
  EXPECT_NEAR(quad_rates(cfg, s, u).dthrust, (cfg.thrust_max - s.thrust) / cfg.thrust_tau, 1e-9);
}

// CVODE bounds the local error of each step, and every tick restarts it, so the global error of
// a component of size `scale` may grow by one WRMS allowance (up to sqrt(14) tolerances) per tick.
struct ErrorBudget {
  const QuadConfig& cfg;
  double worst = 0.0;  // largest error as a share of its budget
  void check(int ticks, double got, double want, double scale) {
    const double allowed = ticks * std::sqrt(14.0) * (cfg.rtol * scale + cfg.atol);
    worst = std::max(worst, std::abs(got - want) / allowed);
  }
};

int tick_of(double t) { return static_cast<int>(std::lround(t / kTick)); }

TEST(Integrator, FreeFallMatchesClosedForm) {
  for (Integration method : {Integration::kAdams, Integration::kBdf}) {
    QuadConfig cfg;
    cfg.drag = 0.0;
    cfg.method = method;
    Quadrotor q(cfg);
    QuadState s;
    s.p = Vec3(0, 0, 50);
    q.reset(s);
    ErrorBudget budget{cfg};
    drive(q, QuadInput{}, 200, [&](double t, const QuadState& x) {
      budget.check(tick_of(t), x.p.z(), 50 - 0.5 * kGravity * t * t, 50);
      budget.check(tick_of(t), x.v.z(), -kGravity * t, kGravity * t);
      budget.check(tick_of(t), x.p.head<2>().norm(), 0.0, 0.0);
    });
    EXPECT_LT(budget.worst, 1.0) << name_of(method);
  }
}

TEST(Integrator, HoverThrustStaysPut) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  const Vec3 p0(3, -4, 5);
  q.reset(hover_state(cfg, p0));
  QuadInput u;
  u.thrust_cmd = cfg.mass * kGravity;
  drive(q, u, 1000);
  EXPECT_NEAR((q.state().p - p0).norm(), 0.0, 1e-6);
  EXPECT_NEAR(q.state().v.norm(), 0.0, 1e-6);
}

TEST(Integrator, ThrustLagIsFirstOrder) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  q.reset(QuadState{});
  QuadInput u;
  u.thrust_cmd = 15.0;
  ErrorBudget budget{cfg};
  drive(q, u, 20, [&](double t, const QuadState& x) {
    budget.check(tick_of(t), x.thrust, 15.0 * (1 - std::exp(-t / cfg.thrust_tau)), 15.0);
  });
  EXPECT_LT(budget.worst, 1.0);
  EXPECT_NEAR(q.state().thrust, 15.0 * (1 - std::exp(-10.0)), 1e-3);
}

TEST(Integrator, DragDecaysVelocityExponentially) {
  QuadConfig cfg;
  cfg.drag = 0.5;
  Quadrotor q(cfg);
  QuadState s = hover_state(cfg, Vec3(0, 0, 10));
  s.v = Vec3(2.0, -1.0, 0.0);
  q.reset(s);
  QuadInput u;
  u.thrust_cmd = cfg.mass * kGravity;
  ErrorBudget budget{cfg};
  drive(q, u, 200, [&](double t, const QuadState& x) {
    const double decay = std::exp(-cfg.drag * t / cfg.mass);
    budget.check(tick_of(t), x.v.x(), 2.0 * decay, 2.0);
    budget.check(tick_of(t), x.v.y(), -1.0 * decay, 1.0);
    budget.check(tick_of(t), x.p.x(), 2.0 * cfg.mass / cfg.drag * (1 - decay), 4.0);
    budget.check(tick_of(t), x.v.z(), 0.0, 0.0);
  });
  EXPECT_LT(budget.worst, 1.0);
  EXPECT_NEAR(q.state().v.x(), 2.0 * std::exp(-1.0), 1e-3);
}

TEST(Integrator, SpinAboutPrincipalAxisMatchesClosedForm) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  QuadState s = hover_state(cfg, Vec3(0, 0, 5));
  s.w = Vec3(0, 0, 3.0);
  q.reset(s);
  QuadInput u;
  u.thrust_cmd = cfg.mass * kGravity;
  ErrorBudget budget{cfg};
  drive(q, u, 300, [&](double t, const QuadState& x) {
    const Quat expected(Eigen::AngleAxisd(3.0 * t, Vec3::UnitZ()));
    budget.check(tick_of(t), x.q.angularDistance(expected), 0.0, 1.0);
    budget.check(tick_of(t), (x.w - s.w).norm(), 0.0, 3.0);
  });
  EXPECT_LT(budget.worst, 1.0);
  EXPECT_NEAR(yaw_of(q.state().q), std::remainder(9.0, 2 * std::numbers::pi), 1e-3);
}

TEST(Integrator, TorqueFreeTumbleConservesMomentumAndEnergy) {
  QuadConfig cfg;
  cfg.inertia = {0.01, 0.02, 0.03};  // asymmetric, so the rates really tumble
  const Vec3 J = to_vec(cfg.inertia);
  Quadrotor q(cfg);
  QuadState s;
  s.w = Vec3(1.0, 4.0, 0.5);  // mostly about the unstable middle axis
  q.reset(s);
  const Vec3 L0 = s.q * J.cwiseProduct(s.w);
  const double E0 = 0.5 * s.w.dot(J.cwiseProduct(s.w));
  ErrorBudget budget{cfg};
  double w_spread = 0.0;
  drive(q, QuadInput{}, 500, [&](double t, const QuadState& x) {
    // Rates of size |w| carry relative error rtol, so L and E drift by about that share.
    budget.check(tick_of(t), (x.q * J.cwiseProduct(x.w) - L0).norm() / L0.norm(), 0.0, 1.0);
    budget.check(tick_of(t), 0.5 * x.w.dot(J.cwiseProduct(x.w)) / E0, 1.0, 2.0);
    EXPECT_NEAR(x.q.norm(), 1.0, 1e-12);
    w_spread = std::max(w_spread, (x.w - s.w).norm());
  });
  EXPECT_LT(budget.worst, 1.0);
  EXPECT_GT(w_spread, 1.0);  // the body rates changed a lot while L and E stayed
}

// Error vs the closed form of a spinning body's attitude: tighter tolerances, smaller error.
TEST(Integrator, TolerancesAreHonoured) {
  double previous = std::numeric_limits<double>::infinity();
  for (double rtol : {1e-3, 1e-5, 1e-7, 1e-9}) {
    QuadConfig cfg;
    cfg.rtol = rtol;
    cfg.atol = rtol * 1e-2;
    cfg.drag = 0.0;
    Quadrotor q(cfg);
    QuadState s;
    s.w = Vec3(0, 0, 5.0);
    q.reset(s);
    QuadInput u;
    u.thrust_cmd = 12.0;
    double err = 0.0;
    drive(q, u, 100, [&](double t, const QuadState& x) {
      const double thrust = 12.0 * (1 - std::exp(-t / cfg.thrust_tau));
      err = std::max(err, std::abs(x.thrust - thrust) / 12.0);
      err = std::max(err, x.q.angularDistance(Quat(Eigen::AngleAxisd(5.0 * t, Vec3::UnitZ()))));
    });
    EXPECT_LT(err, 200 * rtol) << "rtol=" << rtol;  // global error over 100 restarts
    EXPECT_LT(err, previous) << "rtol=" << rtol;
    previous = err;
  }
}

TEST(Integrator, FailureThrows) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  QuadState s;
  s.v.x() = std::numeric_limits<double>::quiet_NaN();
  q.reset(s);
  try {
    q.advance(QuadInput{}, kTick);
    FAIL() << "a NaN state must not integrate";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("flag"), std::string::npos) << e.what();
  }
}

TEST(Integrator, CountsStepsAndMoves) {
  QuadConfig cfg;
  Quadrotor a(cfg);
  a.reset(hover_state(cfg, Vec3(0, 0, 1)));
  drive(a, QuadInput{}, 3);
  EXPECT_GE(a.steps_taken(), 3);
  Quadrotor b = std::move(a);
  const long before = b.steps_taken();
  drive(b, QuadInput{}, 1);
  EXPECT_GT(b.steps_taken(), before);
  EXPECT_LT(b.state().v.z(), 0.0);
}

// Lee et al.: tau = J (-k_att e_R - k_rate w) + w x J w, e_R = sin(angle) * axis for a pure tilt.
TEST(InnerControl, AttitudeLawMatchesGeometricControl) {
  QuadConfig cfg;
  cfg.inertia = {0.01, 0.02, 0.03};
  cfg.torque_max = 100.0;  // out of the way
  const Vec3 J = to_vec(cfg.inertia);
  QuadState s = hover_state(cfg, Vec3(0, 0, 5));
  s.w = Vec3(1.0, -2.0, 3.0);
  QuadInput u = inner_control(cfg, s, Vec3::Zero(), 0.0);
  const Vec3 expected = J.cwiseProduct(-cfg.k_rate * s.w) + s.w.cross(J.cwiseProduct(s.w));
  EXPECT_NEAR((u.torque - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(u.thrust_cmd, cfg.mass * kGravity, 1e-12);

  s.w = Vec3::Zero();
  s.q = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));  // rolled while hover wants level
  u = inner_control(cfg, s, Vec3::Zero(), 0.0);
  EXPECT_NEAR((u.torque - Vec3(-J.x() * cfg.k_att * std::sin(0.2), 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(u.thrust_cmd, cfg.mass * kGravity * std::cos(0.2), 1e-12);
}

TEST(InnerControl, HoverHoldsAltitudeForTenSeconds) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  const Vec3 p0(0, 0, 5);
  QuadState s = hover_state(cfg, p0);
  // Start disturbed: tilted, spinning and with the motors spun down.
  s.q = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  s.w = Vec3(0.5, -0.5, 0.2);
  s.thrust = 0.5 * cfg.mass * kGravity;
  q.reset(s);
  double worst = 0.0;
  fly(cfg, q, Vec3::Zero(), 0.0, 10.0,
      [&](double, const QuadState& x) { worst = std::max(worst, std::abs(x.p.z() - p0.z())); });
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(q.state().v.norm(), 1e-3);
  EXPECT_LT(tilt_of(q.state().q), 1e-3);
  EXPECT_LT((q.state().p - p0).head<2>().norm(), 0.2);
}

// A velocity step follows v(t) = v_des (1 - exp(-(t - lag) / tau)), tau = 1 / gain, with a short
// attitude and motor lag.
void expect_first_order(const QuadConfig& cfg, const Vec3& v_des, double gain, int axis) {
  Quadrotor q(cfg);
  q.reset(hover_state(cfg, Vec3(0, 0, 20)));
  const double tau = 1.0 / gain, target = v_des[axis];
  std::vector<double> response;  // v / v_des after each tick
  double cross_talk = 0.0;
  fly(cfg, q, v_des, 0.0, 6 * tau, [&](double, const QuadState& x) {
    response.push_back(x.v[axis] / target);
    for (int other = 0; other < 3; ++other) {
      if (other != axis) cross_talk = std::max(cross_talk, std::abs(x.v[other] / target));
    }
  });
  const auto t_of = [](std::size_t k) { return (k + 1) * kTick; };
  std::size_t k63 = 0;
  while (k63 < response.size() && response[k63] < 1 - std::exp(-1.0)) ++k63;
  const double lag = t_of(k63) - tau;
  EXPECT_GE(lag, 0.0);
  EXPECT_LE(lag, 0.06);
  double peak = 0.0, late_err = 0.0;
  for (std::size_t k = 0; k < response.size(); ++k) {
    peak = std::max(peak, response[k]);
    if (t_of(k) >= 4 * tau) late_err = std::max(late_err, std::abs(response[k] - 1));
  }
  // Shape: the worst gap to the best-fitting delayed first-order curve.
  double fit_err = std::numeric_limits<double>::infinity();
  for (double delay = 0.0; delay <= 0.1; delay += 0.002) {
    double gap = 0.0;
    for (std::size_t k = 0; k < response.size(); ++k) {
      const double model = 1 - std::exp(-std::max(0.0, t_of(k) - delay) / tau);
      gap = std::max(gap, std::abs(response[k] - model));
    }
    fit_err = std::min(fit_err, gap);
  }
  EXPECT_LT(peak, 1.02);       // no overshoot to speak of
  EXPECT_LT(late_err, 0.05);   // settled within 5% after 4 time constants
  EXPECT_LT(fit_err, 0.05);    // a first-order response all along
  EXPECT_LT(cross_talk, 0.05);
}

TEST(InnerControl, HorizontalVelocityStepIsFirstOrder) {
  QuadConfig cfg;
  expect_first_order(cfg, Vec3(1.0, 0, 0), cfg.kv, 0);
  expect_first_order(cfg, Vec3(0, -1.5, 0), cfg.kv, 1);
}

TEST(InnerControl, VerticalVelocityStepIsFirstOrder) {
  QuadConfig cfg;
  expect_first_order(cfg, Vec3(0, 0, 1.0), cfg.kv_z, 2);
  expect_first_order(cfg, Vec3(0, 0, -1.0), cfg.kv_z, 2);
}

TEST(InnerControl, YawTracksHeading) {
  QuadConfig cfg;
  for (double yaw : {1.0, -2.5, 3.0}) {
    Quadrotor q(cfg);
    q.reset(hover_state(cfg, Vec3(0, 0, 5)));
    fly(cfg, q, Vec3(0.5, 0.5, 0), yaw, 3.0);
    EXPECT_NEAR(std::remainder(yaw_of(q.state().q) - yaw, 2 * std::numbers::pi), 0.0, 0.01) << yaw;
    EXPECT_NEAR(q.state().v.x(), 0.5, 0.01);
    EXPECT_NEAR(q.state().v.y(), 0.5, 0.01);
  }
}

TEST(InnerControl, TiltAndTorqueStayWithinLimits) {
  QuadConfig cfg;
  Quadrotor q(cfg);
  q.reset(hover_state(cfg, Vec3(0, 0, 50)));
  double max_tilt = 0.0;
  for (int k = 0; k < 300; ++k) {
    const QuadInput u = inner_control(cfg, q.state(), Vec3(15, -5, 0), 2.0);
    ASSERT_LE(u.torque.cwiseAbs().maxCoeff(), cfg.torque_max);
    ASSERT_GE(u.thrust_cmd, 0.0);
    ASSERT_LE(u.thrust_cmd, cfg.thrust_max);
    q.advance(u, kTick);
    max_tilt = std::max(max_tilt, tilt_of(q.state().q));
  }
  const double limit = cfg.tilt_max_deg * std::numbers::pi / 180.0;
  EXPECT_GT(max_tilt, 0.8 * limit);    // the command really asks for the limit
  EXPECT_LT(max_tilt, limit + 0.05);  // and the attitude loop respects it
}

TEST(LimitCommand, CapsSpeedAndAcceleration) {
  LimitsConfig lim;
  lim.v_max = 3.0;  // explicit: the cases below are built around these numbers
  lim.a_max = 2.0;
  const double dt = 0.1;
  // Within both limits: unchanged.
  const Vec3 small(0.1, -0.1, 0.05);
  EXPECT_NEAR((limit_command(lim, small, Vec3::Zero(), dt) - small).norm(), 0.0, 1e-12);
  // Speed cap keeps the direction.
  Vec3 c = limit_command(lim, Vec3(6, 8, 0), Vec3(1.75, 2.35, 0), dt);
  EXPECT_NEAR((c - Vec3(1.8, 2.4, 0)).norm(), 0.0, 1e-12);
  // Acceleration cap: the change is a_max dt along (cmd - v).
  for (double asked : {0.3, 3.0}) {
    c = limit_command(lim, Vec3(0, asked, 0), Vec3::Zero(), dt);
    EXPECT_NEAR((c - Vec3(0, lim.a_max * dt, 0)).norm(), 0.0, 1e-12) << asked;
  }
  const Vec3 v1(1, 1, 0), raw(-1, 2, 1);
  c = limit_command(lim, raw, v1, dt);
  EXPECT_NEAR((c - v1).norm(), lim.a_max * dt, 1e-12);
  EXPECT_NEAR((c - v1).normalized().dot((raw - v1).normalized()), 1.0, 1e-12);
  // A fast drone commanded to keep going faster is re-capped at v_max.
  c = limit_command(lim, Vec3(5, 0, 0), Vec3(3.5, 0, 0), dt);
  EXPECT_NEAR(c.norm(), lim.v_max, 1e-12);
}

}  // namespace
}  // namespace swarmsim::engine
