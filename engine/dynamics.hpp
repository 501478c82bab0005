// Quadrotor rigid body integrated by SUNDIALS CVODE, one integrator per agent, and the
// velocity-mode inner controller that flies it at 100 Hz.
#pragma once

#include <memory>

#include "engine/config.hpp"
#include "engine/types.hpp"

namespace swarmsim::engine {

// The continuous state: 14 numbers.
struct QuadState {
  Vec3 p = Vec3::Zero();              // m, world position
  Vec3 v = Vec3::Zero();              // m/s, world velocity
  Quat q = Quat::Identity();          // body -> world attitude (unit)
  Vec3 w = Vec3::Zero();              // rad/s, body rates
  double thrust = 0.0;                // N, actual collective thrust (lags thrust_cmd)
};

// Held constant over one inner tick.
struct QuadInput {
  double thrust_cmd = 0.0;            // N, collective
  Vec3 torque = Vec3::Zero();         // N m, body frame
  Vec3 wind = Vec3::Zero();           // m/s, air velocity (world frame): drag acts on v - wind
};

// Time derivative of the state (the right-hand side CVODE integrates); acc is dv/dt.
struct QuadRates {
  Vec3 dp, dv;
  Eigen::Vector4d dq;                 // (w, x, y, z) of dq/dt
  Vec3 dw;
  double dthrust;
};
QuadRates quad_rates(const QuadConfig& cfg, const QuadState& s, const QuadInput& u);

// One CVODE instance (own SUNContext, so agents integrate independently and in any thread).
// A workspace only: the state it integrates is the caller's (engine::Data holds the agents').
class QuadrotorIntegrator {
 public:
  explicit QuadrotorIntegrator(const QuadConfig& cfg);
  ~QuadrotorIntegrator();
  QuadrotorIntegrator(QuadrotorIntegrator&&) noexcept;
  QuadrotorIntegrator& operator=(QuadrotorIntegrator&&) noexcept;
  QuadrotorIntegrator(const QuadrotorIntegrator&) = delete;
  QuadrotorIntegrator& operator=(const QuadrotorIntegrator&) = delete;

  // Integrates s over dt with u held (re-initialises CVODE: u is discontinuous at ticks);
  // s.q comes back unit.
  void advance(QuadState& s, const QuadInput& u, double dt);
  long steps_taken() const;            // internal CVODE steps since construction

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One quadrotor outside an episode (tests, benchmarks): a state and its integrator.
class Quadrotor {
 public:
  explicit Quadrotor(const QuadConfig& cfg) : integrator_(cfg) {}
  void reset(const QuadState& s) {
    state_ = s;
    state_.q.normalize();
  }
  void advance(const QuadInput& u, double dt) { integrator_.advance(state_, u, dt); }
  const QuadState& state() const { return state_; }
  long steps_taken() const { return integrator_.steps_taken(); }

 private:
  QuadrotorIntegrator integrator_;
  QuadState state_;
};

// Velocity mode: desired world velocity and heading -> collective thrust and body torques.
QuadInput inner_control(const QuadConfig& cfg, const QuadState& s, const Vec3& v_des,
                        double yaw_des);

// Paper 2.1: the command's speed is capped at v_max and its implied acceleration
// ((cmd - v) / dt) at a_max, keeping the direction.
Vec3 limit_command(const LimitsConfig& cfg, const Vec3& raw, const Vec3& v_now, double dt);

}  // namespace swarmsim::engine
