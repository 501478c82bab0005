// An experiment file: which scene, which policy, how many episodes, and every section of
// every stage's config. It resolves to a self-contained config.yaml stored with each result.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/config.hpp"
#include "engine/scene.hpp"
#include "expert/expert_config.hpp"
#include "policies/baselines.hpp"
#include "policies/student_config.hpp"

namespace swarmsim::experiments {

struct Experiment {
  std::uint64_t seed = 0;      // episode k runs with seed + k
  int episodes = 1;            // episodes per run
  int parallel_episodes = 8;   // episodes stepped together in lockstep (one policy batch)
  std::string policy = "flocking";  // goal | flocking | expert | student:WEIGHTS
  bool trajectories = true;    // write traj_<seed>.csv per episode
  engine::EngineConfig engine; // sim, quad, limits, los, fov, sensors (top-level keys)
  policies::GoalConfig goal;
  policies::FlockingConfig flocking;
  expert::ExpertConfig expert;
  policies::StudentConfig student;

  engine::Scene scene;         // the `scene:` key: a file (relative to the experiment) or inline
  std::string file;            // where it was loaded from (messages only)

  template <class V>
  void visit(V& v) {
    v("seed", seed);
    v("episodes", episodes, engine::Range{1, 1e6});
    v("parallel_episodes", parallel_episodes, engine::Range{1, 4096});
    v("policy", policy);
    v("trajectories", trajectories);
    engine.visit(v);
    v("goal", goal);
    v("flocking", flocking);
    v("expert", expert);
    v("student", student);
  }
};

// Reads FILE, applies `--set key=value` overrides (dotted keys, later ones win; `scene=FILE`
// before the others, and `scene.KEY=V` reaches into a scene file too), validates.
Experiment load_experiment(const std::string& file, const std::vector<std::string>& overrides = {});
// The resolved config, scene inline, loadable again with load_experiment.
std::string resolved_yaml(const Experiment& e);

}  // namespace swarmsim::experiments
