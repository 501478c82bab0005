// The expert's part of an experiment file (the `expert:` section): the NMPC problem of
// paper eq. (10), the Ipopt options and the worker pool. Every default is here and nowhere else.
#pragma once

#include <array>
#include <string>

#include "engine/config_io.hpp"

namespace swarmsim::expert {

using engine::Range;

enum class MuStrategy { kMonotone, kAdaptive };  // Ipopt's barrier parameter update
constexpr std::array<const char*, 2> enum_names(MuStrategy) { return {"monotone", "adaptive"}; }
// fov: N_i(t) of eq. (1), the paper's; range: every drone within fov.range (privileged).
enum class NeighbourSet { kFov, kRange };
constexpr std::array<const char*, 2> enum_names(NeighbourSet) { return {"fov", "range"}; }

// Options handed to Ipopt verbatim (names follow Ipopt's option names).
struct IpoptConfig {
  double tol = 1e-3;                  // desired convergence tolerance (scaled NLP error)
  double acceptable_tol = 1e-2;       // a solve stuck at this level still counts as solved
  int acceptable_iter = 5;            // iterations at the acceptable level before accepting
  double constr_viol_tol = 1e-4;      // absolute constraint violation tolerance (m^2 rows)
  double compl_inf_tol = 1e-3;        // absolute complementarity tolerance (1e-3: ~1 iteration less)
  int max_iter = 60;                  // iterations; hitting it is a failure (fallback)
  // s per solve, a guard only: a limit that binds makes results depend on the machine load.
  double max_cpu_time = 5.0;          // hitting it is a failure (fallback)
  // Initial barrier parameter, small for warm starts: 2e-4 starts near the final mu (tol / 11)
  // and saves the 1e-3 stage (forest flight: 5.42 -> 4.52 iterations, commands within 0.004
  // m/s; 5e-4 and 3e-4 put a start-up solve in another local optimum, 1e-4 takes 4.63).
  double mu_init = 2e-4;
  double bound_push = 1e-6;           // keep the warm start close to its bounds
  double bound_frac = 1e-6;
  MuStrategy mu_strategy = MuStrategy::kMonotone;  // monotone | adaptive
  // Start from the previous plan's multipliers shifted by a stage (Ipopt's warm_start_init_point,
  // with bound_push / bound_frac also for the warm start's slacks): fewer iterations.
  bool warm_start_duals = true;
  // Smallest initial bound multiplier of a warm start; 1e-2: fewest iterations without moving
  // the commands (1e-3 and 1e-1 land farther from the optimum in some forest problems).
  double warm_start_mult_bound_push = 1e-2;
  // A failed solve is retried once with unscaled slack variables (see nmpc.cpp) and
  // mu_strategy adaptive: slower, but it converges where the first attempt stalls (drones
  // crossing head-on at a turn-around waypoint).
  bool retry = true;
  int mumps_pivot_order = 0;          // 0 AMD, 2 AMF, 4 PORD, 6 QAMD: fixed, deterministic ordering
  // % of extra MUMPS workspace; Ipopt's 1000 costs 20 % of a solve in page faults here, and a
  // factorisation that runs short is redone with more (same result).
  int mumps_mem_percent = 5;
  int print_level = 0;                // Ipopt console output, 0 = silent
  // Iterative refinement steps of every KKT solve even when the first solve's residual is
  // already small: Ipopt's 1 costs a MUMPS solve per iteration (18 % of a solve here) and
  // changes the commands by 1e-13 m/s. Refinement still runs when the residual is large.
  int min_refinement_steps = 0;
  template <class V>
  void visit(V& v) {
    v("tol", tol, Range{1e-12, 1});
    v("acceptable_tol", acceptable_tol, Range{1e-12, 1e3});
    v("acceptable_iter", acceptable_iter, Range{0, 1000});
    v("constr_viol_tol", constr_viol_tol, Range{1e-12, 1});
    v("compl_inf_tol", compl_inf_tol, Range{1e-12, 1});
    v("max_iter", max_iter, Range{0, 100000});
    v("max_cpu_time", max_cpu_time, Range{1e-3, 1e4});
    v("mu_init", mu_init, Range{1e-12, 1e3});
    v("bound_push", bound_push, Range{1e-12, 1});
    v("bound_frac", bound_frac, Range{1e-12, 0.5});
    v("mu_strategy", mu_strategy);
    v("warm_start_duals", warm_start_duals);
    v("warm_start_mult_bound_push", warm_start_mult_bound_push, Range{1e-12, 1});
    v("retry", retry);
    v("mumps_pivot_order", mumps_pivot_order, Range{0, 7});
    v("mumps_mem_percent", mumps_mem_percent, Range{0, 100000});
    v("print_level", print_level, Range{0, 12});
    v("min_refinement_steps", min_refinement_steps, Range{0, 100});
  }
};

struct ExpertConfig {
  // Prediction model, eq. (3): double integrator x = [p, v], u = a.
  int horizon = 20;               // P, steps
  double dt = 0.1;                // s, prediction step (= the control period)
  // The executed command is v(t + command_step | t), counting the predicted sequence
  // X(t) = x(t+1|t) ... x(t+P|t) from 1 as the paper does (2 = its "second velocity"). The
  // inner velocity loop lags by 1/quad.kv = 0.33 s: tracking v(t+0.2|t) brakes at 60 % of the
  // planned rate and fast drones reached trees; v(t+0.3|t) gives 90 %.
  int command_step = 3;
  // Cost, eqs. (4)-(7).
  double d_ref = 2.5;             // m, preferred neighbour distance of eq. (4) (2.3 with "fov" separation)
  double w_sep = 0.02;            // 1/m^4 weight of eq. (4), divided by the separation set's size
  double w_mig = 1.0;             // s^2/m^2 weight of eq. (5)
  // Weight of (z - z_goal)^2 at every step, beyond the paper: eq. (6) pulls a drone 1 m off the
  // route's altitude back at v_ref / |r| (0.1 m/s 20 m out), so vertical dodges persist and the
  // swarm flies stacked out of its forward cameras. 0 = the paper's cost.
  double w_alt = 0.0;             // 1/m^2
  double w_u = 0.1;               // s^4/m^2 weight of eq. (7)
  double v_ref = 2.05;            // m/s, migration speed of eq. (6)
  double goal_smoothing = 1.0;    // m, v* = v_ref r / sqrt(|r|^2 + s^2): smooth near the goal
  // Bounds of eq. (10), per axis (a measured state outside them is brought back at u_max / 2).
  double v_max = 2.5;             // m/s, |v_x|, |v_y| <= v_max (3: a drone chasing the drones ahead reaches a tree too fast to stop)
  double vz_max = 1.0;            // m/s, |v_z| <= vz_max
  double u_max = 2.0;             // m/s^2, |u_k| <= u_max per axis
  double z_min = 1.0;             // m, lowest predicted altitude (keeps plans off the ground)
  // Safety constraints, eqs. (8)-(9).
  double d_agent_safety = 1.4;    // m, centre-to-centre distance to every neighbour
  double d_obs_safety = 1.8;      // m, distance from the centre to an obstacle surface
  // Safety rows are soft: a violation s (m^2) costs penalty * s. Above the rows' multipliers
  // the penalty is exact (feasible problems keep their hard-constraint optimum). Where rows
  // conflict, drones squeeze each other (both yield) rather than a tree (which never does).
  double agent_penalty = 1e3;     // 1/m^2, eq. (8) rows
  double obstacle_penalty = 1e5;  // 1/m^2, eq. (9) rows
  // Drones that get eq. (8) rows: "fov" = N_i(t) only (the paper); "range" = every drone within
  // fov.range, privileged. With a camera-sized sector, drones side by side never see each other
  // and only privileged safety keeps the teacher from flying into them.
  NeighbourSet safety_neighbours = NeighbourSet::kRange;
  // Drones in the separation cost (eq. 4): "fov" = N_i(t) (the paper); "range" = every drone of the
  // safety set. With "fov" a neighbour beside or behind was kept off only by its safety rows,
  // which switch on at d_agent_safety: labels students could not imitate (they see all around).
  NeighbourSet separation_neighbours = NeighbourSet::kRange;
  // Separate only from drones flying towards this drone's migration point (v_j . (goal - p_i) > 0):
  // where a group turned back at a point, eq. (4)'s pull took a drone still short of it home with
  // them (forward cameras, forest). Drones flying the other way keep their safety rows.
  bool separation_same_way = false;
  // "The other way" means v_j . (goal - p_i) / |goal - p_i| <= -separation_away_speed. At 0 a
  // hovering or crossing drone left eq. (4) too, and with nothing but its safety rows left a
  // neighbour sliding sideways through a tree gap was flown into (ten-drone forest).
  double separation_away_speed = 0.0;  // m/s
  double obstacle_range = 8.0;    // m, obstacles whose surface is this close are considered
  int max_neighbours = 6;         // nearest neighbours (of the safety_neighbours set) in the problem
  int max_obstacles = 6;          // nearest obstacles in the problem
  // A constraint row at step l is dropped when no admissible control (u and v bounds) can bring
  // the pair within its safety distance plus this margin by then (fewer rows, same solution).
  double prune_margin = 0.5;      // m
  // Safety rows at prediction steps 1, 1 + stride, 1 + 2 stride, ...: every row costs the KKT
  // factorisations (2: -24 % instructions per warm solve), and in between a plan cuts a corner by
  // at most the sagitta (stride dt v_rel / 2)^2 / (2 d): 6 cm at 2 for two drones closing at 4 m/s.
  int safety_stride = 2;
  IpoptConfig ipopt;
  // Ipopt 3.11 with sequential MUMPS is not thread-safe: solves run in this many forked worker
  // processes; 0 solves in-process, one at a time.
  int workers = 2;
  template <class V>
  void visit(V& v) {
    v("horizon", horizon, Range{2, 200});
    v("dt", dt, Range{1e-3, 1});
    v("command_step", command_step, Range{1, 200});
    v("d_ref", d_ref, Range{0, 100});
    v("w_sep", w_sep, Range{0, 1e6});
    v("w_mig", w_mig, Range{0, 1e6});
    v("w_alt", w_alt, Range{0, 1e3});
    v("w_u", w_u, Range{0, 1e6});
    v("v_ref", v_ref, Range{0, 100});
    v("goal_smoothing", goal_smoothing, Range{1e-3, 100});
    v("v_max", v_max, Range{0.01, 100});
    v("vz_max", vz_max, Range{0.01, 100});
    v("u_max", u_max, Range{0.01, 100});
    v("z_min", z_min, Range{-1e3, 1e3});
    v("d_agent_safety", d_agent_safety, Range{0, 100});
    v("d_obs_safety", d_obs_safety, Range{0, 100});
    v("agent_penalty", agent_penalty, Range{0, 1e9});
    v("obstacle_penalty", obstacle_penalty, Range{0, 1e9});
    v("safety_neighbours", safety_neighbours);
    v("separation_neighbours", separation_neighbours);
    v("separation_same_way", separation_same_way);
    v("separation_away_speed", separation_away_speed, Range{0, 100});
    v("obstacle_range", obstacle_range, Range{0, 1000});
    v("max_neighbours", max_neighbours, Range{0, 256});
    v("max_obstacles", max_obstacles, Range{0, 256});
    v("prune_margin", prune_margin, Range{0, 100});
    v("safety_stride", safety_stride, Range{1, 100});
    v("ipopt", ipopt);
    v("workers", workers, Range{0, 256});
  }
};

}  // namespace swarmsim::expert
