// One drone's optimal control problem of paper eq. (10), solved by Ipopt with exact sparse
// derivatives. A solve is a pure function of (ExpertConfig, Problem): no hidden state.
//
// Separation (eq. 4) averages over the `seen` neighbours (N_i(t), or all of them with
// separation_neighbours: range); safety rows cover them all.
// Variables, stage by stage for a banded KKT matrix: for l = 0 .. P-1, u_l (3) then
// x_{l+1} = [p_{l+1} (3), v_{l+1} (3)]; x_0 is the measured state (a constant). After the
// stages, one slack per safety row, stored scaled as t_k = penalty_k s_k >= 0 with cost t_k
// (an L1 exact penalty: a state the real drone reached inside a safety distance never makes
// the problem infeasible). Constraints: the double-integrator dynamics (6 rows per stage), then
// one row g_k(p_l) + t_k / penalty_k >= lower_k per kept safety pair (neighbour or obstacle, step l):
//   neighbour j (eq. 8):  |p_l - q_j(l)|^2 >= d_agent_safety^2, q_j(l) = p_j + l dt v_j
//   cylinder (eq. 9):     (p_x - c_x)^2 + (p_y - c_y)^2 >= (radius + d_obs_safety)^2
//                         (trees are taller than the flight altitude: horizontal distance)
//   box (eq. 9):          sum_k max(0, lo_k - p_k, p_k - hi_k)^2 >= d_obs_safety^2
//                         (squared distance to the box: C1, piecewise-constant Hessian)
// Rows sit at every safety_stride-th step; rows that no admissible control (acceleration and
// velocity bounds) can make active are pruned.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/types.hpp"
#include "expert/expert_config.hpp"

namespace swarmsim::expert {

using engine::Vec3;

struct NeighbourState {
  Vec3 p;            // m, privileged current position
  Vec3 v;            // m/s, privileged current velocity (predicted constant)
  bool seen = true;  // enters the separation cost of eq. (4); every neighbour gets eq. (8) rows
};

struct ObstacleShape {
  enum Kind : std::int32_t { kCylinder = 0, kBox = 1 } kind = kCylinder;
  Vec3 a;  // cylinder: (x, y, radius) m; box: min corner m
  Vec3 b;  // cylinder: unused (zero); box: max corner m
};

// Ipopt's multipliers of the stage part of the problem (bounds of u, p, v and the dynamics rows);
// the safety rows and their slacks change from tick to tick and are not kept.
struct Duals {
  std::vector<double> z_l;     // (9P) lower-bound multipliers in the variable layout, cost / bound unit
  std::vector<double> z_u;     // (9P) upper-bound multipliers, cost / bound unit
  std::vector<double> lambda;  // (6P) dynamics-row multipliers, stage by stage, cost / row unit
};

// Everything a solve depends on.
struct Problem {
  Vec3 p0;                                  // m, own position x(t|t)
  Vec3 v0;                                  // m/s, own velocity
  Vec3 goal;                                // m, current migration point
  std::vector<NeighbourState> neighbours;   // nearest neighbours kept in the problem
  std::vector<ObstacleShape> obstacles;     // nearest obstacles kept in the problem
  std::vector<double> warm_u;               // (3P) initial controls, empty = all zero
  Duals warm_duals;                         // initial multipliers, empty = Ipopt's cold start
};

struct Solution {
  int status = -100;       // Ipopt ApplicationReturnStatus; kCrashed when the worker died
  int iterations = 0;
  double objective = 0;
  std::vector<double> x;   // (9P) the optimal trajectory in the layout above, empty on crash
  double max_slack = 0;    // m^2, largest safety-row violation the optimum accepts
  Duals duals;             // the optimum's multipliers (the next tick's warm start), empty on crash
  bool ok() const;         // solved (to tolerance or acceptable level) and finite
  Vec3 u(int l) const;     // m/s^2, l = 0 .. P-1
  Vec3 p(int l) const;     // m, l = 1 .. P
  Vec3 v(int l) const;     // m/s, l = 1 .. P
  static constexpr int kCrashed = -1000;
};

// Whether a solve of `p` starts from its warm multipliers (enabled and shaped for the horizon).
bool warm_starts_duals(const ExpertConfig& cfg, const Problem& p);

// Rolls controls out through the prediction model from (p0, v0) into the variable layout.
std::vector<double> rollout(const ExpertConfig& cfg, const Vec3& p0, const Vec3& v0,
                            const std::vector<double>& u);

// Owns one configured Ipopt application. Not thread-safe (Ipopt 3.11 + MUMPS is not):
// one per process, used by one thread.
class NmpcSolver {
 public:
  // `extra_options` are (name, value) Ipopt string options applied after the config's
  // (tests use them for the derivative checker and output files).
  explicit NmpcSolver(const ExpertConfig& cfg,
                      std::vector<std::pair<std::string, std::string>> extra_options = {});
  ~NmpcSolver();
  NmpcSolver(const NmpcSolver&) = delete;
  NmpcSolver& operator=(const NmpcSolver&) = delete;

  Solution solve(const Problem& problem);
  const ExpertConfig& config() const { return cfg_; }

 private:
  struct App;
  ExpertConfig cfg_;
  std::unique_ptr<App> app_;
};

// Compact binary form of requests and responses for the worker pipes.
void serialize(const Problem& p, std::vector<char>& out);
bool deserialize(const char* data, std::size_t size, Problem& p);
void serialize(const Solution& s, std::vector<char>& out);
bool deserialize(const char* data, std::size_t size, Solution& s);

}  // namespace swarmsim::expert
