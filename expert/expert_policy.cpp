#include "expert/expert_policy.hpp"

#include <algorithm>
#include <numeric>
#include <span>

#include "engine/failure.hpp"
#include "engine/perception.hpp"

namespace swarmsim::expert {

namespace {

// Per-stage values (`stride` per stage) advanced by one tick. The last stage repeats its
// predecessor (multipliers change slowly along the horizon) or, for controls, holds zero.
std::vector<double> shifted(const std::vector<double>& v, std::size_t stride, bool repeat_last) {
  std::vector<double> s(v);
  if (v.size() > stride) std::copy(v.begin() + stride, v.end(), s.begin());
  if (!repeat_last) std::fill(s.end() - std::min(stride, s.size()), s.end(), 0.0);
  return s;
}

Duals shifted(const Duals& d) {
  return {shifted(d.z_l, 9, true), shifted(d.z_u, 9, true), shifted(d.lambda, 6, true)};
}

Plan plan_from(const ExpertConfig& cfg, const std::vector<double>& x, bool solved) {
  Solution view;
  view.x = x;
  Plan plan;
  plan.command = view.v(cfg.command_step);
  plan.positions.resize(cfg.horizon);
  for (int l = 1; l <= cfg.horizon; ++l) plan.positions[l - 1] = view.p(l);
  plan.solved = solved;
  return plan;
}

// Full deceleration per axis, then hover: the plan DAgger sees while the agent brakes.
Plan brake_plan(const ExpertConfig& cfg, const Problem& pr) {
  std::vector<double> u(3 * cfg.horizon, 0.0);
  Vec3 v = pr.v0;
  for (int l = 0; l < cfg.horizon; ++l)
    for (int c = 0; c < 3; ++c) {
      u[3 * l + c] = std::clamp(-v[c] / cfg.dt, -cfg.u_max, cfg.u_max);
      v[c] += cfg.dt * u[3 * l + c];
    }
  Plan plan = plan_from(cfg, rollout(cfg, pr.p0, pr.v0, u), false);
  plan.command = Vec3::Zero();
  return plan;
}

ObstacleShape shape_of(const engine::Scene& s, const engine::ObstacleRef& r) {
  ObstacleShape o;
  if (r.kind == engine::ObstacleRef::kCylinder) {
    const engine::Cylinder& c = s.cylinders[r.index];
    o.kind = ObstacleShape::kCylinder;
    o.a = {c.x, c.y, c.radius};
    o.b = Vec3::Zero();
  } else {
    const engine::Box& b = s.boxes[r.index];
    o.kind = ObstacleShape::kBox;
    o.a = engine::to_vec(b.min);
    o.b = engine::to_vec(b.max);
  }
  return o;
}

}  // namespace

Problem make_problem(const ExpertConfig& cfg, const engine::Model& m, const engine::Data& d, int i,
                     const WarmStart& warm) {
  Problem pr;
  pr.p0 = d.pos[i];
  pr.v0 = d.vel[i];
  pr.goal = engine::to_vec(engine::current_waypoint(m, d, i));
  // N_i(t) (with the drones fov.memory holds), or every flying drone within R; the nearest
  // first (ties by id: both lists ascend).
  const std::span<const int> known = engine::known_neighbours(m, d, i);
  std::vector<int> nb;
  if (cfg.safety_neighbours == NeighbourSet::kRange) {
    for (int j = 0; j < d.n; ++j)
      if (j != i && !d.crashed[j] && !engine::gone(d, j) && (d.pos[j] - pr.p0).norm() <= m.cfg.fov.range)
        nb.push_back(j);
  } else {
    nb.assign(known.begin(), known.end());
  }
  std::stable_sort(nb.begin(), nb.end(), [&](int a, int b) {
    return (d.pos[a] - pr.p0).squaredNorm() < (d.pos[b] - pr.p0).squaredNorm();
  });
  if (static_cast<int>(nb.size()) > cfg.max_neighbours) nb.resize(cfg.max_neighbours);
  const bool separate_all = cfg.separation_neighbours == NeighbourSet::kRange;
  const Vec3 to_goal = pr.goal - pr.p0;
  const double away = -cfg.separation_away_speed * to_goal.norm();  // bound on v_j . to_goal
  auto separates = [&](int j) {
    if (engine::failed(d, j)) return false;  // a failed drone is only avoided, never flocked with
    if (cfg.separation_same_way && d.vel[j].dot(to_goal) <= away) return false;
    return separate_all || std::binary_search(known.begin(), known.end(), j);
  };
  for (int j : nb) pr.neighbours.push_back({d.pos[j], d.vel[j], separates(j)});
  const engine::World& w = *d.world;
  if (!w.obstacles.empty() && cfg.max_obstacles > 0) {
    std::vector<engine::ObstacleRef> refs;
    w.obstacles.near(w.scene, pr.p0, cfg.obstacle_range, refs);
    if (static_cast<int>(refs.size()) > cfg.max_obstacles) refs.resize(cfg.max_obstacles);
    for (const engine::ObstacleRef& r : refs) pr.obstacles.push_back(shape_of(w.scene, r));
  }
  if (!warm.u.empty()) pr.warm_u = shifted(warm.u, 3, false);
  if (cfg.ipopt.warm_start_duals) pr.warm_duals = shifted(warm.duals);
  return pr;
}

Plan make_plan(const ExpertConfig& cfg, const Problem& pr, const Solution& s, WarmStart& warm) {
  if (s.ok()) {
    warm.u.resize(3 * cfg.horizon);
    for (int l = 0; l < cfg.horizon; ++l)
      for (int c = 0; c < 3; ++c) warm.u[3 * l + c] = s.u(l)[c];
    warm.duals = s.duals;
    warm.age = 0;
    return plan_from(cfg, s.x, true);
  }
  // The problem's warm start is the previous plan already shifted to this tick.
  if (!warm.u.empty() && warm.age + 1 + cfg.command_step < cfg.horizon) {
    warm.u = pr.warm_u;
    warm.duals = pr.warm_duals;
    ++warm.age;
    return plan_from(cfg, rollout(cfg, pr.p0, pr.v0, warm.u), false);
  }
  warm = WarmStart{};
  return brake_plan(cfg, pr);
}

ExpertPolicy::ExpertPolicy(const ExpertConfig& cfg)
    : cfg_(cfg), pool_(std::make_unique<SolverPool>(cfg)) {
  if (cfg.command_step > cfg.horizon)
    throw engine::ConfigError("expert.command_step: must not exceed expert.horizon");
}

void ExpertPolicy::begin(const engine::Model& m, std::span<engine::Data* const> episodes) {
  for (engine::Data* d : episodes) {
    if (d->slot >= static_cast<int>(warm_.size())) warm_.resize(d->slot + 1);
    warm_[d->slot].assign(d->n, WarmStart{});
  }
}

WarmStart& ExpertPolicy::warm(const engine::Data& d, int i) {
  if (d.slot >= static_cast<int>(warm_.size())) warm_.resize(d.slot + 1);
  std::vector<WarmStart>& w = warm_[d.slot];
  if (static_cast<int>(w.size()) < d.n) w.resize(d.n);
  return w[i];
}

std::vector<std::vector<Plan>> ExpertPolicy::plan(const engine::Model& m,
                                                  std::span<engine::Data* const> live) {
  problems_.clear();
  for (engine::Data* d : live)
    for (int i = 0; i < d->n; ++i)
      if (!d->crashed[i] && !engine::failed(*d, i)) problems_.push_back(make_problem(cfg_, m, *d, i, warm(*d, i)));
  solutions_.assign(problems_.size(), Solution{});
  pool_->solve(problems_, solutions_);
  std::vector<std::vector<Plan>> plans(live.size());
  std::size_t k = 0;
  for (std::size_t e = 0; e < live.size(); ++e) {
    engine::Data& d = *live[e];
    plans[e].resize(d.n);
    for (int i = 0; i < d.n; ++i) {
      if (d.crashed[i] || engine::failed(d, i)) continue;
      plans[e][i] = make_plan(cfg_, problems_[k], solutions_[k], warm(d, i));
      if (!plans[e][i].solved) ++d.policy_failures;
      ++k;
    }
  }
  return plans;
}

void ExpertPolicy::act(const engine::Model& m, std::span<engine::Data* const> live) {
  const std::vector<std::vector<Plan>> plans = plan(m, live);
  for (std::size_t e = 0; e < live.size(); ++e)
    for (int i = 0; i < live[e]->n; ++i) live[e]->action[i] = plans[e][i].command;
}

}  // namespace swarmsim::expert
