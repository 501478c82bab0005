// The lockstep control tick, split like MuJoCo's mj_step1 / mj_step2:
//   observe(m, d)   perception for all agents (neighbour set, IMU, frames, detections)
//   ...             the policy (or expert, or DAgger's switch) writes d.action
//   advance(m, d)   limits, heading, inner control + CVODE, contacts, waypoints, metrics, digest
// The per-agent parts are separate so that rollout() can spread (episode, agent) pairs over
// threads; an agent's result never depends on which thread ran it.
#pragma once

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

void begin_observe(const Model& m, Data& d);             // episode-level: N_i(t), drone geometry
void observe_agent(const Model& m, Data& d, int i);      // IMU, reference, frames, detections
void advance_agent(const Model& m, Data& d, int i);      // limits, heading, 100 Hz loop + CVODE
void end_advance(const Model& m, Data& d);               // contacts, waypoints, metrics, digest

void observe(const Model& m, Data& d);
void advance(const Model& m, Data& d);

}  // namespace swarmsim::engine
