// The privileged expert as a policy: one NMPC problem per live agent, solved in parallel by
// the worker pool, warm started from that agent's previous plan shifted by one step.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "expert/nmpc.hpp"
#include "expert/solver_pool.hpp"
#include "policies/policy.hpp"

namespace swarmsim::expert {

// What the expert wants an agent to do this tick.
struct Plan {
  Vec3 command = Vec3::Zero();   // m/s, desired velocity v(t + command_step | t)
  std::vector<Vec3> positions;   // (P) m, predicted p(t+1|t) .. p(t+P|t) (DAgger's collision check)
  bool solved = false;           // false: a fallback (shifted previous plan or brake)
};

// Per-(episode slot, agent) memory between ticks.
struct WarmStart {
  std::vector<double> u;  // (3P) m/s^2, controls of the last executed plan; empty = none
  Duals duals;            // that plan's multipliers; empty = none (or expert.ipopt.warm_start_duals off)
  int age = 0;            // ticks since that plan was last solved (fallbacks shift it)
};

// The problem of agent i from privileged ground truth: itself, its FOV neighbours N_i(t)
// (nearest max_neighbours, predicted at constant velocity), the nearest obstacles, the
// current migration point, and the warm start shifted by one step.
Problem make_problem(const ExpertConfig& cfg, const engine::Model& m, const engine::Data& d, int i,
                     const WarmStart& warm);

// Turns a solve into a plan and updates the warm start. A failed solve falls back to the
// previous plan shifted by one step (while it still reaches past command_step), else brakes
// (command zero: the engine's a_max limit decelerates); the caller counts the failure.
Plan make_plan(const ExpertConfig& cfg, const Problem& problem, const Solution& solution,
               WarmStart& warm);

class ExpertPolicy final : public policies::Policy {
 public:
  explicit ExpertPolicy(const ExpertConfig& cfg);
  std::string name() const override { return "expert"; }
  void begin(const engine::Model& m, std::span<engine::Data* const> episodes) override;
  void act(const engine::Model& m, std::span<engine::Data* const> live) override;

  // Plans of every agent of every live episode (plans[e][i]; crashed agents get a zero plan),
  // without writing d.action; failed solves are added to d.policy_failures.
  std::vector<std::vector<Plan>> plan(const engine::Model& m, std::span<engine::Data* const> live);

  const ExpertConfig& config() const { return cfg_; }
  const SolverPool& pool() const { return *pool_; }

 private:
  WarmStart& warm(const engine::Data& d, int i);

  ExpertConfig cfg_;
  std::unique_ptr<SolverPool> pool_;
  std::vector<std::vector<WarmStart>> warm_;  // [slot][agent]
  std::vector<Problem> problems_;             // scratch of one act()
  std::vector<Solution> solutions_;
};

}  // namespace swarmsim::expert
