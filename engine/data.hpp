// The mutable per-episode data (MuJoCo habit): struct-of-arrays sized by agent count.
// Every stage is a function of (const Model&, Data&); nothing else holds episode state.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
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
// Floats per detection box: [x, y, size_x, size_y], centre and size normalised to the image.
inline constexpr int kBoxSize = 4;
// Data::seen_step before a drone was first seen (far enough back for any fov.memory).
inline constexpr int kNeverSeen = -(1 << 30);

// Data::crash_hit of one agent: what it touched first (a failed drone counts as a drone).
enum class CrashHit : std::uint8_t { kNothing, kGround, kObstacle, kDrone };
constexpr std::array<const char*, 4> enum_names(CrashHit) { return {"nothing", "ground", "obstacle", "drone"}; }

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

// Where observe() writes one episode's IMU vectors and frames: the episode's own storage, or
// slices of a Batch's (which lays every episode's out end to end, so that a driver can hand all
// of them over as one array without a copy).
struct Observed {
  std::span<float> imu;                 // (n * kImuSize)
  std::span<std::uint8_t> gray;         // (n * gray.height * gray.width)
  std::span<float> depth;               // (n * depth.height * depth.width)
  std::span<float> detections;          // (n * K * kBoxSize)
  std::span<int> detection_count;       // (n)
};
// Elements of each span of Observed for one episode of m (frames only when m renders).
struct ObservedSizes {
  std::size_t imu = 0, gray = 0, depth = 0, detections = 0, detection_count = 0;
};
ObservedSizes observed_sizes(const Model& m);

// Frames captured but not yet seen (faults.frame_latency L): slot s = step % L holds every
// agent's capture of L ticks ago, laid out like Data's own frame buffers.
struct LateFrames {
  std::vector<std::uint8_t> gray;  // (L * n * gray px)
  std::vector<float> depth;        // (L * n * depth px) m
  std::vector<float> boxes;        // (L * n * K * kBoxSize)
  std::vector<int> count;          // (L * n)
};

struct Data {
  // With `into`, observations go to those slices (sized by observed_sizes); else to own storage.
  explicit Data(const Model& m, const Observed* into = nullptr);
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
  std::shared_ptr<const World> world;  // what this episode flies through: m.world, or its own draw

  // Agent state, one entry per agent (world frame unless noted). These arrays are the state:
  // advance() integrates them in place (the integrators below keep nothing between ticks).
  std::vector<Vec3> pos;       // (n) m
  std::vector<Vec3> vel;       // (n) m/s
  std::vector<Vec3> acc;       // (n) m/s^2, dv/dt at the end of the last inner tick (gravity
                               //     included, so not the specific force an accelerometer reads)
  std::vector<Quat> att;       // (n) body -> world, unit
  std::vector<Vec3> rate;      // (n) rad/s, body frame
  std::vector<double> thrust;  // (n) N, collective thrust (lags the inner controller's command)
  std::vector<double> heading; // (n) rad, line of sight L_i of eq. (2)
  std::vector<int> waypoint;   // (n) index of the current migration point; == count when done
  std::vector<std::uint8_t> crashed;  // (n) 1 once the agent hit something
  std::vector<CrashHit> crash_hit;      // (n) what it hit; kNothing while it has not
  std::vector<double> crash_time;       // (n) s, the inner tick of the contact
  std::vector<QuadrotorIntegrator> integrators;  // (n) CVODE workspace per agent, no state
  // (n) why agent i's state can no longer be trusted ("" while it can): set by advance_agent
  // inside the parallel loop (which must not throw), raised as a NumericFault after it.
  std::vector<std::string> fault;
  std::vector<std::uint8_t> failed;  // (n) FailState (engine/failure.hpp), 0 while flying
  std::vector<double> fail_time;     // (n) s, when the agent fails; infinity if it never does

  // The action gap between observe() and advance().
  std::vector<Vec3> action;    // (n) m/s, desired velocity written by the policy
  std::vector<Vec3> cmd;       // (n) m/s, action after the v_max / a_max limits
  std::vector<Vec3> queued;    // (faults.command_latency * n) m/s, actions waiting, [(step % latency) * n + i]

  // Wind (engine/wind.hpp), the same for every agent.
  Vec3 gust = Vec3::Zero();    // m/s, gust at the end of the last tick
  std::vector<Vec3> wind;      // (inner_steps) m/s, mean + gust at each inner tick of this tick; empty when off

  // Perception, refreshed by observe().
  std::vector<int> nb_offset;  // (n + 1) CSR offsets of N_i(t), eq. (1)
  std::vector<int> nb_index;   // (sum |N_i|) neighbour ids, ascending per agent
  std::vector<int> known_offset;  // (n + 1) CSR offsets of N_i(t) plus the drones fov.memory holds; empty without it
  std::vector<int> known_index;   // (sum) their ids, ascending per agent
  std::vector<int> seen_step;     // (n * n) [i * n + j]: tick j was last in N_i(t); kNeverSeen before
  std::vector<Vec3> ref_dir;   // (n) unit vector to the current migration point
  std::span<float> imu;             // (n * kImuSize) student input, see kImuSize
  std::span<std::uint8_t> gray;     // (n * gray.height * gray.width) 0..255
  std::span<float> depth;           // (n * depth.height * depth.width) m, clipped at max_range
  std::span<float> detections;      // (n * K * kBoxSize) boxes, the first detection_count valid
  std::span<int> detection_count;   // (n) boxes found, <= K
  std::unique_ptr<RenderState, RenderStateDeleter> render;
  LateFrames late;                  // empty without faults.frame_latency

  // Inner-tick positions of the last advance, for drone-drone contact at 100 Hz.
  std::vector<Vec3> inner_pos;  // (n * inner_steps) m

  MetricSums metrics;
  int policy_failures = 0;      // e.g. expert solves that fell back; reported in metrics.json
  Digest digest;

 private:
  std::vector<float> own_floats_;        // imu, depth, detections when not given slices
  std::vector<std::uint8_t> own_gray_;
  std::vector<int> own_counts_;
};

// Per-agent views of what observe() wrote (the buffers above are flat over agents).
inline std::span<const std::uint8_t> gray_of(const Model& m, const Data& d, int i) {  // (H * W)
  const std::size_t px = std::size_t(m.cfg.sensors.gray.width) * m.cfg.sensors.gray.height;
  return {d.gray.data() + std::size_t(i) * px, px};
}
inline std::span<std::uint8_t> gray_of(const Model& m, Data& d, int i) {
  const std::size_t px = std::size_t(m.cfg.sensors.gray.width) * m.cfg.sensors.gray.height;
  return {d.gray.data() + std::size_t(i) * px, px};
}
inline std::span<const float> depth_of(const Model& m, const Data& d, int i) {  // (H * W) m
  const std::size_t px = std::size_t(m.cfg.sensors.depth.width) * m.cfg.sensors.depth.height;
  return {d.depth.data() + std::size_t(i) * px, px};
}
inline std::span<float> depth_of(const Model& m, Data& d, int i) {
  const std::size_t px = std::size_t(m.cfg.sensors.depth.width) * m.cfg.sensors.depth.height;
  return {d.depth.data() + std::size_t(i) * px, px};
}
// The valid boxes of agent i: (detection_count[i] * kBoxSize).
inline std::span<const float> detections_of(const Model& m, const Data& d, int i) {
  return {d.detections.data() + std::size_t(i) * m.cfg.sensors.max_detections * kBoxSize,
          std::size_t(d.detection_count[i]) * kBoxSize};
}
// All K box slots of agent i, for the detector to fill: (K * kBoxSize).
inline std::span<float> detection_slots(const Model& m, Data& d, int i) {
  const std::size_t n = std::size_t(m.cfg.sensors.max_detections) * kBoxSize;
  return {d.detections.data() + std::size_t(i) * n, n};
}
inline std::span<const float> imu_of(const Data& d, int i) {  // (kImuSize), see kImuSize
  return {d.imu.data() + std::size_t(i) * kImuSize, std::size_t(kImuSize)};
}
inline std::span<float> imu_of(Data& d, int i) {
  return {d.imu.data() + std::size_t(i) * kImuSize, std::size_t(kImuSize)};
}

// Allocates and resets an episode: its world (m.world, or with m.draw the scene drawn for seed,
// folded into the digest), start positions (+ jitter keyed by seed), hover thrust, heading
// towards the first migration point.
Data make_data(const Model& m, std::uint64_t seed);
void reset(const Model& m, Data& d, std::uint64_t seed);

}  // namespace swarmsim::engine
