#include "engine/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace swarmsim::engine {

namespace {

constexpr int kStateSize = 14;  // p(3) v(3) q(4: w x y z) w(3) thrust(1)

Vec3 inertia_of(const QuadConfig& cfg) { return to_vec(cfg.inertia); }

void pack(const QuadState& s, double* y) {
  for (int i = 0; i < 3; ++i) {
    y[i] = s.p[i];
    y[3 + i] = s.v[i];
    y[10 + i] = s.w[i];
  }
  y[6] = s.q.w();
  y[7] = s.q.x();
  y[8] = s.q.y();
  y[9] = s.q.z();
  y[13] = s.thrust;
}

QuadState unpack(const double* y) {
  QuadState s;
  s.p = Vec3(y[0], y[1], y[2]);
  s.v = Vec3(y[3], y[4], y[5]);
  s.q = Quat(y[6], y[7], y[8], y[9]);
  s.w = Vec3(y[10], y[11], y[12]);
  s.thrust = y[13];
  return s;
}

// detail: CVODE's own message of the failure, if it sent one.
void check(int flag, const char* what, const std::string& detail = {}) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE ") + what + " failed with flag " +
                             std::to_string(flag) + (detail.empty() ? "" : ": " + detail));
  }
}

// Keeps CVODE's message for the exception instead of printing it from inside a worker thread.
void keep_message(int /*code*/, const char* /*module*/, const char* function, char* msg,
                  void* data) {
  *static_cast<std::string*>(data) = std::string(function) + ": " + msg;
}

template <class T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("SUNDIALS ") + what + " returned null");
  return p;
}

// The problem CVODE sees: the airframe and the input held over the current tick.
struct Problem {
  QuadConfig cfg;
  QuadInput u;
};

int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto& pb = *static_cast<const Problem*>(user_data);
  const QuadRates r = quad_rates(pb.cfg, unpack(N_VGetArrayPointer(y)), pb.u);
  double* d = N_VGetArrayPointer(ydot);
  for (int i = 0; i < 3; ++i) {
    d[i] = r.dp[i];
    d[3 + i] = r.dv[i];
    d[10 + i] = r.dw[i];
  }
  for (int i = 0; i < 4; ++i) d[6 + i] = r.dq[i];
  d[13] = r.dthrust;
  return 0;
}

Vec3 vee(const Mat3& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

}  // namespace

QuadRates quad_rates(const QuadConfig& cfg, const QuadState& s, const QuadInput& u) {
  const Vec3 J = inertia_of(cfg);
  // R e3 from the normalised quaternion: CVODE's iterates drift slightly off the unit sphere.
  const Vec3 body_z = s.q.normalized() * Vec3::UnitZ();
  const double thrust_target = std::clamp(u.thrust_cmd, 0.0, cfg.thrust_max);
  QuadRates r;
  r.dp = s.v;
  r.dv = (s.thrust / cfg.mass) * body_z - kGravity * Vec3::UnitZ() - (cfg.drag / cfg.mass) * (s.v - u.wind);
  // q' = 0.5 q (x) (0, w)
  const double qw = s.q.w(), qx = s.q.x(), qy = s.q.y(), qz = s.q.z();
  const double wx = s.w.x(), wy = s.w.y(), wz = s.w.z();
  r.dq = 0.5 * Eigen::Vector4d(-qx * wx - qy * wy - qz * wz, qw * wx + qy * wz - qz * wy,
                               qw * wy + qz * wx - qx * wz, qw * wz + qx * wy - qy * wx);
  r.dw = (u.torque - s.w.cross(J.cwiseProduct(s.w))).cwiseQuotient(J);
  r.dthrust = (thrust_target - s.thrust) / cfg.thrust_tau;
  return r;
}

struct QuadrotorIntegrator::Impl {
  Problem problem;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  long steps = 0;
  std::string message;  // CVODE's last error or warning text

  explicit Impl(const QuadConfig& cfg) : problem{cfg, {}} {
    try {
      create(cfg);
    } catch (...) {
      release();  // the destructor does not run for a half-built Impl
      throw;
    }
  }
  ~Impl() { release(); }

  void create(const QuadConfig& cfg) {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = check_ptr(N_VNew_Serial(kStateSize, ctx), "N_VNew_Serial");
    pack(QuadState{}, N_VGetArrayPointer(y));
    const bool bdf = cfg.method == Integration::kBdf;
    cvode = check_ptr(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx), "CVodeCreate");
    check(CVodeInit(cvode, rhs, 0.0, y), "CVodeInit");
    check(CVodeSStolerances(cvode, cfg.rtol, cfg.atol), "CVodeSStolerances");
    check(CVodeSetUserData(cvode, &problem), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(cvode, keep_message, &message), "CVodeSetErrHandlerFn");
    // One tick is 10 ms; the default 500 steps would only hide a broken configuration.
    check(CVodeSetMaxNumSteps(cvode, 5000), "CVodeSetMaxNumSteps");
    if (bdf) {
      A = check_ptr(SUNDenseMatrix(kStateSize, kStateSize, ctx), "SUNDenseMatrix");
      LS = check_ptr(SUNLinSol_Dense(y, A, ctx), "SUNLinSol_Dense");
      check(CVodeSetLinearSolver(cvode, LS, A), "CVodeSetLinearSolver");
    } else {
      // Adams on a non-stiff body: functional iteration, no Jacobian.
      NLS = check_ptr(SUNNonlinSol_FixedPoint(y, 0, ctx), "SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(cvode, NLS), "CVodeSetNonlinearSolver");
    }
  }

  void release() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

QuadrotorIntegrator::QuadrotorIntegrator(const QuadConfig& cfg)
    : impl_(std::make_unique<Impl>(cfg)) {}
QuadrotorIntegrator::~QuadrotorIntegrator() = default;
QuadrotorIntegrator::QuadrotorIntegrator(QuadrotorIntegrator&&) noexcept = default;
QuadrotorIntegrator& QuadrotorIntegrator::operator=(QuadrotorIntegrator&&) noexcept = default;

void QuadrotorIntegrator::advance(QuadState& s, const QuadInput& u, double dt) {
  Impl& m = *impl_;
  m.problem.u = u;
  pack(s, N_VGetArrayPointer(m.y));
  // CVODE's own initial-step estimate beat carrying the last step over (bench_dynamics).
  check(CVodeReInit(m.cvode, 0.0, m.y), "CVodeReInit");
  // The input jumps at every tick; the stop time keeps CVODE from stepping past it.
  check(CVodeSetStopTime(m.cvode, dt), "CVodeSetStopTime");
  sunrealtype t = 0.0;
  check(CVode(m.cvode, dt, m.y, &t, CV_NORMAL), "CVode", m.message);
  long nst = 0;
  check(CVodeGetNumSteps(m.cvode, &nst), "CVodeGetNumSteps");
  m.steps += nst;
  s = unpack(N_VGetArrayPointer(m.y));
  s.q.normalize();
}

long QuadrotorIntegrator::steps_taken() const { return impl_->steps; }

QuadInput inner_control(const QuadConfig& cfg, const QuadState& s, const Vec3& v_des,
                        double yaw_des) {
  const Vec3 J = inertia_of(cfg);
  const Vec3 a_des = Vec3(cfg.kv, cfg.kv, cfg.kv_z).cwiseProduct(v_des - s.v);
  // Desired force: feedback plus gravity and drag compensation.
  Vec3 f = cfg.mass * (a_des + kGravity * Vec3::UnitZ()) + cfg.drag * s.v;
  // Keep the thrust vector pointing up so the attitude stays defined, then limit tilt.
  f.z() = std::max(f.z(), 0.1 * cfg.mass * kGravity);
  const double h_max = f.z() * std::tan(cfg.tilt_max_deg * std::numbers::pi / 180.0);
  const double h = f.head<2>().norm();
  if (h > h_max) f.head<2>() *= h_max / h;

  const Mat3 R = s.q.toRotationMatrix();
  QuadInput u;
  u.thrust_cmd = std::clamp(f.dot(R.col(2)), 0.0, cfg.thrust_max);

  // Desired attitude: body z along f, body x as close to the heading as that allows.
  const Vec3 b3 = f.normalized();
  const Vec3 heading(std::cos(yaw_des), std::sin(yaw_des), 0.0);
  const Vec3 b2 = b3.cross(heading).normalized();
  Mat3 Rd;
  Rd.col(0) = b2.cross(b3);
  Rd.col(1) = b2;
  Rd.col(2) = b3;

  // Lee et al. geometric attitude control with a zero desired rate.
  const Vec3 e_R = 0.5 * vee(Rd.transpose() * R - R.transpose() * Rd);
  const Vec3 Jw = J.cwiseProduct(s.w);
  const Vec3 tau = J.cwiseProduct(-cfg.k_att * e_R - cfg.k_rate * s.w) + s.w.cross(Jw);
  u.torque = tau.cwiseMax(-cfg.torque_max).cwiseMin(cfg.torque_max);
  return u;
}

Vec3 limit_command(const LimitsConfig& cfg, const Vec3& raw, const Vec3& v_now, double dt) {
  const auto cap = [&](const Vec3& c) {
    const double n = c.norm();
    return n > cfg.v_max ? Vec3(c * (cfg.v_max / n)) : c;
  };
  Vec3 cmd = cap(raw);
  const Vec3 dv = cmd - v_now;
  const double dv_max = cfg.a_max * dt;
  if (dv.norm() > dv_max) cmd = v_now + dv * (dv_max / dv.norm());
  return cap(cmd);
}

}  // namespace swarmsim::engine
