// Bare-CVODE reference (the dynamics ceiling): the quadrotor's right-hand side integrated
// between inner ticks with a constant hover input, no controller and nothing around it.
// Shared by bench_dynamics.cpp and bench_step.cpp.
#pragma once

#include <vector>

#include "engine/dynamics.hpp"

namespace swarmsim::bench {

// n hovering quadrotors 2 m apart at 5 m altitude.
inline std::vector<engine::Quadrotor> make_swarm(const engine::QuadConfig& cfg, int n) {
  std::vector<engine::Quadrotor> swarm;
  for (int i = 0; i < n; ++i) {
    swarm.emplace_back(cfg);
    engine::QuadState s;
    s.p = engine::Vec3(2.0 * i, 0.0, 5.0);
    s.thrust = cfg.mass * engine::kGravity;
    swarm.back().reset(s);
  }
  return swarm;
}

inline engine::QuadInput hover_input(const engine::QuadConfig& cfg) {
  engine::QuadInput hover;
  hover.thrust_cmd = cfg.mass * engine::kGravity;
  return hover;
}

// One agent-step: `ticks` re-initialised integrations of dt each, as the engine's inner loop.
inline void bare_cvode_step(engine::Quadrotor& q, const engine::QuadInput& u, double dt, int ticks) {
  for (int k = 0; k < ticks; ++k) q.advance(u, dt);
}

}  // namespace swarmsim::bench
