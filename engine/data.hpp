// The mutable per-episode data (MuJoCo habit): struct-of-arrays sized by agent count.
// Every stage is a function of (const Model&, Data&); nothing else holds episode state.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "engine/digest.hpp"
#include "engine/dynamics.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

struct RenderState;  // per-episode Embree scene with the moving drones (engine/render.cpp)
struct RenderStateDeleter {
  void operator()(RenderState* r) const;  // defined with RenderState in engine/render.cpp
};

// Size of one agent's IMU + reference vector: v (3), a (3), R row-major (9), unit direction to
// the current waypoint (3).
inline constexpr int kImuSize = 18;

// Running sums of paper 3.3.1 (eqs. 12-18), updated every control tick.
struct MetricSums {
  double d_min_obs = std::numeric_limits<double>::infinity();  // m, eq. (12)
  double d_min_uav = std::numeric_limits<double>::infinity();  // m, eq. (14)
  double group_sum = 0;     // sum over ticks of the eq. (16) per-tick mean
  double order_sum = 0;     // sum over ticks of the eq. (17) per-tick mean
  int group_ticks = 0;      // ticks in which at least one agent had neighbours
  double speed_sum = 0;     // sum over ticks of the mean speed, eq. (18)
  int ticks = 0;
  int crashes = 0;
};

struct Data {
  explicit Data(const Model& m);
  Data(Data&&) noexcept;
  Data& operator=(Data&&) noexcept;
  ~Data();

  std::uint64_t seed = 0;      // episode seed: keys every random draw of the episode
  int slot = 0;                // position in the batch of episodes (policies key their state by it)
  int n = 0;                   // agents
  int step = 0;                // control ticks completed
  double t = 0;                // s, simulated time
  bool done = false;           // finished, crashed (with stop_on_crash) or timed out
  bool success = false;        // every agent passed every waypoint, nobody crashed, in time

  // Agent state, one entry per agent (world frame unless noted).
  std::vector<Vec3> pos;       // (n) m
  std::vector<Vec3> vel;       // (n) m/s
  std::vector<Vec3> acc;       // (n) m/s^2, specific acceleration seen by the IMU
  std::vector<Quat> att;       // (n) body -> world
  std::vector<Vec3> rate;      // (n) rad/s, body frame
  std::vector<double> thrust;  // (n) N
  std::vector<double> heading; // (n) rad, line of sight L_i of eq. (2)
  std::vector<int> waypoint;   // (n) index of the current migration point; == count when done
  std::vector<std::uint8_t> crashed;  // (n) 1 once the agent hit something
  std::vector<QuadrotorIntegrator> quads;  // (n) one CVODE integrator each

  // The action gap between observe() and advance().
  std::vector<Vec3> action;    // (n) m/s, desired velocity written by the policy
  std::vector<Vec3> cmd;       // (n) m/s, action after the v_max / a_max limits
  std::vector<std::uint8_t> action_from_expert;  // (n) DAgger bookkeeping, 1 = expert executed

  // Perception, refreshed by observe().
  std::vector<int> nb_offset;  // (n + 1) CSR offsets of N_i(t), eq. (1)
  std::vector<int> nb_index;   // (sum |N_i|) neighbour ids, ascending per agent
  std::vector<Vec3> ref_dir;   // (n) unit vector to the current migration point
  std::vector<float> imu;      // (n * kImuSize) student input, see kImuSize
  std::vector<std::uint8_t> gray;   // (n * gray.height * gray.width) 0..255
  std::vector<float> depth;         // (n * depth.height * depth.width) m, clipped at max_range
  std::vector<float> detections;    // (n * K * 4) [x, y, size_x, size_y] in [0, 1]
  std::vector<int> detection_count; // (n) boxes found, <= K
  std::unique_ptr<RenderState, RenderStateDeleter> render;

  // Inner-tick positions of the last advance, for drone-drone contact at 100 Hz.
  std::vector<Vec3> inner_pos;  // (n * inner_steps) m

  MetricSums metrics;
  int policy_failures = 0;      // e.g. expert solves that fell back; reported in metrics.json
  Digest digest;
};

// Allocates and resets an episode: start positions (+ jitter keyed by seed), hover thrust,
// heading towards the first migration point.
Data make_data(const Model& m, std::uint64_t seed);
void reset(const Model& m, Data& d, std::uint64_t seed);

}  // namespace swarmsim::engine
