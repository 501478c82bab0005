// Algorithm 1's decision per agent-step: execute the student's action, or the expert's.
#pragma once

#include <cstdint>

#include "dagger/dagger_config.hpp"
#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::dagger {

// True when flying `command` from agent i's privileged state (position, velocity; the command
// approached at a_max as the engine's limit does) comes within r_body + margin of an obstacle or
// the ground, or within 2 r_body + margin of another drone predicted at constant velocity,
// within mix.horizon.
bool predicts_collision(const MixConfig& mix, const engine::Model& m, const engine::Data& d, int i,
                        const engine::Vec3& command);

// True when the expert's action is executed. `beta` is P(expert) of the iteration (beta rule);
// the beta draw is keyed by (episode seed, agent, tick, iteration).
bool expert_executes(const MixConfig& mix, double beta, int iteration, const engine::Model& m,
                     const engine::Data& d, int i, const engine::Vec3& a_student,
                     const engine::Vec3& a_expert);

}  // namespace swarmsim::dagger
