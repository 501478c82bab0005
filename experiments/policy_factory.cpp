#include "experiments/policy_factory.hpp"

#include "expert/expert_policy.hpp"
#include "policies/baselines.hpp"
#include "policies/rl_actor.hpp"
#include "policies/student.hpp"

namespace swarmsim::experiments {

namespace {
std::unique_ptr<policies::Policy> construct(const Experiment& e, const std::string& spec) {
  if (spec == "goal") return std::make_unique<policies::GoalPolicy>(e.goal);
  if (spec == "flocking") return std::make_unique<policies::FlockingPolicy>(e.flocking);
  if (spec == "expert") return std::make_unique<expert::ExpertPolicy>(e.expert);
  if (spec.rfind("student:", 0) == 0) return std::make_unique<policies::StudentPolicy>(spec.substr(8));
  if (spec.rfind("rl:", 0) == 0) return std::make_unique<policies::RlActorPolicy>(spec.substr(3));
  throw engine::ConfigError("--policy '" + spec +
                            "': expected goal, flocking, expert, student:WEIGHTS or rl:ACTOR");
}
}  // namespace

std::unique_ptr<policies::Policy> make_policy(const Experiment& e, const std::string& spec) {
  auto policy = construct(e, spec);
  policy->check(e.engine);  // before a caller writes anything
  return policy;
}

}  // namespace swarmsim::experiments
