// Reactive baselines that fly before any learning exists: straight to the goal, and a
// Reynolds / Vasarhelyi-style flock. Both read privileged positions: the flock of every drone within
// fov.range by default, of N_i(t) only with flocking.omnidirectional false.
#pragma once

#include "engine/config_io.hpp"
#include "policies/policy.hpp"

namespace swarmsim::policies {

struct GoalConfig {
  double v_ref = 2.0;  // m/s, cruise speed towards the current migration point
  template <class V>
  void visit(V& v) {
    v("v_ref", v_ref, engine::Range{0.01, 50});
  }
};

struct FlockingConfig {
  double v_ref = 2.0;        // m/s, migration speed
  double d_ref = 2.4;        // m, preferred spacing
  double k_rep = 3.0;        // 1/s, repulsion gain below d_ref
  double k_att = 0.3;        // 1/s, attraction gain above d_ref
  double k_align = 0.4;      // alignment (velocity friction) gain
  double k_obs = 3.0;        // 1/s, obstacle repulsion gain
  double obs_range = 2.0;    // m, obstacles closer than this push
  double lookahead = 0.8;    // s, obstacles are judged from where the drone will be
  double slip = 1.0;         // share of the migration pushed around an obstacle instead of into it
  bool omnidirectional = true;  // privileged: react to every drone within fov.range, not only N_i
  template <class V>
  void visit(V& v) {
    v("v_ref", v_ref, engine::Range{0.01, 50});
    v("d_ref", d_ref, engine::Range{0.1, 100});
    v("k_rep", k_rep, engine::Range{0, 100});
    v("k_att", k_att, engine::Range{0, 100});
    v("k_align", k_align, engine::Range{0, 10});
    v("k_obs", k_obs, engine::Range{0, 100});
    v("obs_range", obs_range, engine::Range{0, 100});
    v("lookahead", lookahead, engine::Range{0, 10});
    v("slip", slip, engine::Range{0, 1});
    v("omnidirectional", omnidirectional);
  }
};

class GoalPolicy final : public Policy {
 public:
  explicit GoalPolicy(GoalConfig cfg) : cfg_(cfg) {}
  std::string name() const override { return "goal"; }
  void act(const engine::Model& m, std::span<engine::Data* const> live) override;

 private:
  GoalConfig cfg_;
};

class FlockingPolicy final : public Policy {
 public:
  explicit FlockingPolicy(FlockingConfig cfg) : cfg_(cfg) {}
  std::string name() const override { return "flocking"; }
  void act(const engine::Model& m, std::span<engine::Data* const> live) override;
  engine::Vec3 command(const engine::Model& m, const engine::Data& d, int i) const;

 private:
  FlockingConfig cfg_;
};

}  // namespace swarmsim::policies
