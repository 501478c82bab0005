// "--policy goal|flocking|expert|student:WEIGHTS|rl:ACTOR" -> a policy built from the experiment's sections.
#pragma once

#include <memory>
#include <string>

#include "experiments/experiment.hpp"
#include "policies/policy.hpp"

namespace swarmsim::experiments {

std::unique_ptr<policies::Policy> make_policy(const Experiment& e, const std::string& spec);

}  // namespace swarmsim::experiments
