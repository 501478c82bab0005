// Per-agent, per-tick rewards for learners (the `reward:` section): the NMPC's own cost terms,
// eqs. (4)-(7), and its constraint penalties, eqs. (8)-(9), negated and weighted, plus a crash
// penalty and a waypoint bonus, so that every learner is scored by one definition. A function of
// the state before and after one tick.
#pragma once

#include <array>
#include <cstdint>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

enum RewardTerm : int { kSeparation, kMigration, kControl, kClearance, kCrash, kWaypoint, kRewardTerms };
inline constexpr std::array<const char*, kRewardTerms> kRewardTermNames{"separation", "migration", "control",
                                                                        "clearance", "crash", "waypoint"};

// What an agent was before the tick (end_tick overwrites it).
struct AgentBefore {
  Vec3 vel = Vec3::Zero();  // m/s
  int waypoint = 0;
  std::uint8_t crashed = 0;
};
AgentBefore agent_before(const Data& d, int i);

// The terms of agent i after the tick, each already weighted (their sum is the reward):
//   separation -w_sep / |N_i| sum_{j in N_i(t)} (|p_i - p_j|^2 - d_ref^2)^2    eq. (4)
//   migration  -w_mig |v_i - v_ref r / sqrt(|r|^2 + s^2)|^2, r to the waypoint  eqs. (5)-(6)
//   control    -w_u |u_i|^2, u_i = (cmd_i - v_i before) / dt_control              eq. (7)
//   clearance  the NMPC's soft-constraint penalties, eqs. (8)-(9), on the state:
//              -w_agent sum_j max(0, d_agent - |p_i - p_j|)^2 over every other drone not gone
//              -w_obstacle max(0, d_obstacle - d_obs)^2 - w_obstacle max(0, z_min - z)^2
//   crash      -crash_penalty on the tick the agent crashes
//   waypoint   +waypoint_bonus per migration point passed on the tick
// A crashed agent earns nothing after its crash tick.
std::array<double, kRewardTerms> reward_terms(const Model& m, const Data& d, int i, const AgentBefore& before);

}  // namespace swarmsim::engine
