// Shared fixtures of the dagger tests: a small rendering model, stub expert and stub student.
#pragma once

#include <vector>

#include "dagger/recorder.hpp"
#include "engine/model.hpp"
#include "policies/policy.hpp"

namespace swarmsim::dagger::testing {

// Three drones in a row at 5 m flying +x, small frames, short episodes.
inline engine::Model small_model(double t_max = 1.0, const std::vector<engine::Cylinder>& trees = {}) {
  engine::EngineConfig cfg;
  cfg.sensors.gray = {.width = 96, .height = 72, .hfov_deg = 90.0};
  cfg.sensors.depth = {.width = 32, .height = 32, .hfov_deg = 90.0};
  cfg.sim.t_max = t_max;
  cfg.sim.start_jitter = 0.0;
  engine::Scene s;
  s.name = "test";
  for (int j = 0; j < 3; ++j) s.starts.push_back({0.0, 3.0 * j, 5.0});
  s.waypoints.push_back({100.0, 3.0, 5.0});
  s.cylinders = trees;
  return engine::compile(cfg, s, /*policy_reads_frames=*/true);
}

// The expert flies +x at `speed`; its label carries agent and tick so tests can check them.
class StubExpert final : public Labeller {
 public:
  explicit StubExpert(double speed) : speed_(speed) {}
  void begin(const engine::Model&, std::span<engine::Data* const>) override {}
  std::vector<std::vector<expert::Plan>> plan(const engine::Model&,
                                              std::span<engine::Data* const> live) override {
    std::vector<std::vector<expert::Plan>> plans(live.size());
    for (std::size_t e = 0; e < live.size(); ++e)
      for (int i = 0; i < live[e]->n; ++i) {
        expert::Plan p;
        p.command = engine::Vec3(speed_, 0.01 * i, 0.001 * live[e]->step);
        p.solved = true;
        plans[e].push_back(p);
      }
    return plans;
  }

 private:
  double speed_;
};

// The student flies a fixed velocity.
class StubStudent final : public policies::Policy {
 public:
  explicit StubStudent(engine::Vec3 v) : v_(v) {}
  std::string name() const override { return "stub"; }
  bool reads_frames() const override { return true; }
  void act(const engine::Model&, std::span<engine::Data* const> live) override {
    for (engine::Data* d : live)
      for (int i = 0; i < d->n; ++i) d->action[i] = v_;
  }

 private:
  engine::Vec3 v_;
};

}  // namespace swarmsim::dagger::testing
