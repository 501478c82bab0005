// The lockstep control tick, split like MuJoCo's mj_step1 / mj_step2:
//   observe(m, d)   perception for all agents (neighbour set, IMU, frames, detections)
//   ...             the policy (or expert, or DAgger's switch) writes d.action
//   advance(m, d)   limits, heading, inner control + CVODE, contacts, waypoints, metrics, digest
// The per-agent parts are separate so that engine::tick() can spread (episode, agent) pairs over
// threads; an agent's result never depends on which thread ran it. Given a clock, the observe
// halves book each of their stages on it (engine/timers.hpp).
#pragma once

#include <stdexcept>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "engine/timers.hpp"

namespace swarmsim::engine {

// A policy command or a drone state that is not a number (NaN, infinite, diverged) or an
// integrator failure; the message names the episode (seed), the agent and the tick.
struct NumericFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void begin_observe(const Model& m, Data& d, ItemClock* clock = nullptr);  // episode: N_i(t), metrics, drones
void observe_agent(const Model& m, Data& d, int i, ItemClock* clock = nullptr);  // IMU, frames, detections
void advance_agent(const Model& m, Data& d, int i);      // limits, heading, 100 Hz loop + CVODE
void end_advance(const Model& m, Data& d);               // contacts, waypoints, metrics, digest
// Throws NumericFault for the first agent advance_agent found broken (none: returns).
void raise_faults(const Data& d);

void observe(const Model& m, Data& d);
void advance(const Model& m, Data& d);

}  // namespace swarmsim::engine
