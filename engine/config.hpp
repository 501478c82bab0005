// The engine's part of an experiment file: timing, airframe, limits, sensors.
// Every default is here and nowhere else; the resolved values are written next to results.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "engine/config_io.hpp"
#include "engine/perturb_config.hpp"
#include "engine/types.hpp"

namespace swarmsim::engine {

struct SimConfig {
  double dt_control = 0.1;     // s, policy and camera period (10 Hz)
  int inner_steps = 10;        // inner-controller ticks per control tick (100 Hz)
  double t_max = 120.0;        // s, an episode that has not finished by then fails
  bool stop_on_crash = true;   // end the episode at the first crash
  double start_jitter = 0.2;   // m, uniform per-axis jitter of start positions (x, y)
  template <class V>
  void visit(V& v) {
    v("dt_control", dt_control, Range{1e-3, 1.0});
    v("inner_steps", inner_steps, Range{1, 1000});
    v("t_max", t_max, Range{0.1, 1e5});
    v("stop_on_crash", stop_on_crash);
    v("start_jitter", start_jitter, Range{0, 10});
  }
};

// CVODE's linear multistep family.
enum class Integration { kAdams, kBdf };
constexpr std::array<const char*, 2> enum_names(Integration) { return {"adams", "bdf"}; }

// Rigid-body quadrotor and its velocity-mode inner controller (a PX4 / Betaflight stand-in).
struct QuadConfig {
  double mass = 1.0;                       // kg
  Triple inertia{0.0082, 0.0082, 0.0149};  // kg m^2, body-frame diagonal
  double drag = 0.1;                       // N s/m, linear translational drag
  double thrust_tau = 0.02;                // s, first-order motor/thrust lag
  double thrust_max = 30.0;                // N, collective
  double torque_max = 1.0;                 // N m, per axis
  double r_body = 0.25;                    // m, collision sphere
  double kv = 3.0;                         // 1/s, velocity-loop gain (horizontal)
  double kv_z = 4.0;                       // 1/s, velocity-loop gain (vertical)
  double tilt_max_deg = 35.0;              // deg, attitude limit of the velocity mode
  double k_att = 900.0;                    // 1/s^2, attitude gain per unit inertia (30 rad/s loop)
  double k_rate = 48.0;                    // 1/s, rate damping per unit inertia (damping 0.8)
  double rtol = 1e-6;                      // CVODE relative tolerance
  double atol = 1e-8;                      // CVODE absolute tolerance
  Integration method = Integration::kAdams;  // adams (non-stiff, functional iteration) | bdf
  template <class V>
  void visit(V& v) {
    v("mass", mass, Range{0.01, 100});
    v("inertia", inertia, Range{1e-6, 100});
    v("drag", drag, Range{0, 100});
    v("thrust_tau", thrust_tau, Range{1e-4, 1});
    v("thrust_max", thrust_max, Range{0.1, 1e4});
    v("torque_max", torque_max, Range{1e-4, 1e3});
    v("r_body", r_body, Range{0.01, 5});
    v("kv", kv, Range{0.01, 100});
    v("kv_z", kv_z, Range{0.01, 100});
    v("tilt_max_deg", tilt_max_deg, Range{1, 80});
    v("k_att", k_att, Range{0.1, 1e4});
    v("k_rate", k_rate, Range{0.1, 1e3});
    v("rtol", rtol, Range{1e-12, 1e-2});
    v("atol", atol, Range{1e-14, 1e-2});
    v("method", method);
  }
};

// Section 2.1 of the paper: tanh speed limit and acceleration limit of the command.
struct LimitsConfig {
  double v_max = 3.0;  // m/s
  double a_max = 4.0;  // m/s^2
  template <class V>
  void visit(V& v) {
    v("v_max", v_max, Range{0.01, 100});
    v("a_max", a_max, Range{0.01, 100});
  }
};

// Eq. (2): heading follows the direction of motion plus Gaussian jitter.
struct LosConfig {
  double mu_deg = 0.0;     // deg
  double sigma_deg = 8.0;  // deg, standard deviation of the jitter
  // Beyond the paper: yaw glances, a sinusoid of this amplitude and period added to the heading
  // (phase random per agent), so a forward camera sweeps the drones beside it (0 = eq. (2)).
  double glance_deg = 0.0;     // deg, amplitude
  double glance_period = 2.0;  // s
  template <class V>
  void visit(V& v) {
    v("mu_deg", mu_deg, Range{-180, 180});
    v("sigma_deg", sigma_deg, Range{0, 180});
    v("glance_deg", glance_deg, Range{0, 180});
    v("glance_period", glance_period, Range{0.1, 1000});
  }
};

// Eq. (1): the sector a drone can see other drones in.
struct FovConfig {
  double omega_deg = 120.0;  // deg, full angular width
  double range = 10.0;       // m, R
  // s, a drone stays in N_i(t) this long after it left the sector or went behind an obstacle,
  // while within R (a tracker's memory of what the camera saw; 0 = eq. (1) as written)
  double memory = 0.0;
  template <class V>
  void visit(V& v) {
    v("omega_deg", omega_deg, Range{1, 360});
    v("range", range, Range{0.1, 1000});
    v("memory", memory, Range{0, 1000});
  }
};

// pinhole | cylindrical (columns at equal azimuth steps: wide views up to 360 deg) |
// equirectangular (rows at equal elevation steps too: 360 x 180 deg sees straight up and down)
enum class Projection { kPinhole, kCylindrical, kEquirectangular };
constexpr std::array<const char*, 3> enum_names(Projection) { return {"pinhole", "cylindrical", "equirectangular"}; }

struct CameraConfig {
  int width = 224;          // px
  int height = 224;         // px
  double hfov_deg = 90.0;   // deg, horizontal field of view (pinhole: at most 170)
  Projection projection = Projection::kPinhole;
  // A full panorama: its first and last columns look in neighbouring directions.
  bool wraps() const { return projection != Projection::kPinhole && hfov_deg == 360.0; }
  // Half-width of the image in u: tan(hfov / 2) for a pinhole, else hfov / 2 in rad (azimuth).
  double half_width() const {
    const double half = 0.5 * hfov_deg * M_PI / 180.0;
    return projection == Projection::kPinhole ? std::tan(half) : half;
  }
  double half_height() const { return half_width() * height / width; }  // square pixels
  template <class V>
  void visit(V& v) {
    v("width", width, Range{1, 8192});
    v("height", height, Range{1, 8192});
    v("hfov_deg", hfov_deg, Range{1, 360});
    v("projection", projection);
  }
};

// auto: render frames only when the policy reads them; always or never force it.
enum class RenderMode { kAuto, kAlways, kNever };
constexpr std::array<const char*, 3> enum_names(RenderMode) { return {"auto", "always", "never"}; }

// auto: the gray camera casts every pixel only when something reads the gray pixels themselves,
// else only where a drone can appear (the detections are the same); full forces every pixel.
enum class GrayFrame { kAuto, kFull };
constexpr std::array<const char*, 2> enum_names(GrayFrame) { return {"auto", "full"}; }

// The Embree ISA pinned for determinism (auto: the widest the CPU has).
enum class Isa { kAuto, kSse42, kAvx2, kAvx512 };
constexpr std::array<const char*, 4> enum_names(Isa) { return {"auto", "sse4.2", "avx2", "avx512"}; }

struct SensorConfig {
  RenderMode render = RenderMode::kAuto;
  GrayFrame gray_frame = GrayFrame::kAuto;
  // The paper's resolutions (section 3); the shipped experiments detect drones on a panorama.
  CameraConfig gray{.width = 720, .height = 540, .hfov_deg = 90.0};
  CameraConfig depth{.width = 224, .height = 224, .hfov_deg = 90.0};
  double max_range = 20.0;        // m, depth clip
  Triple mount{0.1, 0.0, 0.0};    // m, camera offset in the body frame (forward, left, up)
  double mount_pitch_deg = 0.0;   // deg, positive looks down
  double sky = 0.8;               // gray value of a ray that hits nothing
  Triple light{0.3, 0.2, 0.93};   // direction towards the light, world frame
  double ambient = 0.3;           // share of shading that ignores the light
  int max_detections = 8;         // K, boxes per frame
  int min_box_pixels = 4;         // px, smaller components are ignored
  Isa isa = Isa::kAuto;           // Embree ISA: auto | sse4.2 | avx2 | avx512
  // Noise models (off by default).
  double depth_noise = 0.0;         // depth sigma per metre of range (sigma = depth_noise * d)
  double detection_dropout = 0.0;   // probability a detection is dropped
  double box_jitter = 0.0;          // sigma of box jitter, in normalised image units
  // Motion blur of the gray camera (engine/render.cpp): rays cast at blur_samples instants over
  // an exposure ending at the tick, drones moved back along their velocities (0 = no blur).
  double exposure = 0.0;            // s
  int blur_samples = 8;             // sub-frame instants when exposure > 0
  template <class V>
  void visit(V& v) {
    v("render", render);
    v("gray_frame", gray_frame);
    v("gray", gray);
    v("depth", depth);
    v("max_range", max_range, Range{0.1, 1e4});
    v("mount", mount, Range{-10, 10});
    v("mount_pitch_deg", mount_pitch_deg, Range{-90, 90});
    v("sky", sky, Range{0, 1});
    v("light", light, Range{-1, 1});
    v("ambient", ambient, Range{0, 1});
    v("max_detections", max_detections, Range{0, 256});
    v("min_box_pixels", min_box_pixels, Range{1, 1e6});
    v("isa", isa);
    v("depth_noise", depth_noise, Range{0, 1});
    v("detection_dropout", detection_dropout, Range{0, 1});
    v("box_jitter", box_jitter, Range{0, 1});
    v("exposure", exposure, Range{0, 1});
    v("blur_samples", blur_samples, Range{1, 256});
  }
};

// Rewards for learners (engine/reward.hpp): the NMPC's cost terms with the expert's defaults,
// its constraint penalties (off by default), a crash penalty and a waypoint bonus. Only the
// Python VecEnv reads them.
struct RewardConfig {
  double w_sep = 0.02;          // 1/m^4, eq. (4), divided by |N_i(t)|
  double d_ref = 2.5;           // m, preferred neighbour distance of eq. (4)
  double w_mig = 1.0;           // s^2/m^2, eq. (5)
  double v_ref = 2.05;          // m/s, migration speed of eq. (6)
  double goal_smoothing = 1.0;  // m, v* = v_ref r / sqrt(|r|^2 + s^2)
  double w_u = 0.1;             // s^4/m^2, eq. (7)
  double w_agent = 0.0;         // 1/m^2, eq. (8) as a penalty: per drone closer than d_agent
  double d_agent = 1.4;         // m, centre to centre (the expert's d_agent_safety)
  double w_obstacle = 0.0;      // 1/m^2, eq. (9) as a penalty: an obstacle surface closer than d_obstacle
  double d_obstacle = 1.8;      // m, centre to surface (the expert's d_obs_safety)
  double z_min = 1.0;           // m, the ground counts with w_obstacle below this altitude (the expert's z_min)
  double crash_penalty = 10.0;  // on the tick an agent crashes
  double waypoint_bonus = 1.0;  // per migration point passed
  template <class V>
  void visit(V& v) {
    v("w_sep", w_sep, Range{0, 1e6});
    v("d_ref", d_ref, Range{0, 100});
    v("w_mig", w_mig, Range{0, 1e6});
    v("v_ref", v_ref, Range{0, 100});
    v("goal_smoothing", goal_smoothing, Range{0, 100});
    v("w_u", w_u, Range{0, 1e6});
    v("w_agent", w_agent, Range{0, 1e9});
    v("d_agent", d_agent, Range{0, 100});
    v("w_obstacle", w_obstacle, Range{0, 1e9});
    v("d_obstacle", d_obstacle, Range{0, 100});
    v("z_min", z_min, Range{0, 100});
    v("crash_penalty", crash_penalty, Range{0, 1e9});
    v("waypoint_bonus", waypoint_bonus, Range{0, 1e9});
  }
};

struct EngineConfig {
  SimConfig sim;
  QuadConfig quad;
  LimitsConfig limits;
  LosConfig los;
  FovConfig fov;
  SensorConfig sensors;
  RewardConfig reward;
  FailureConfig failure;  // drone failures (off)
  FaultConfig faults;     // sensing faults and latencies (off)
  WindConfig wind;        // mean wind and gusts (off)
  template <class V>
  void visit(V& v) {
    v("sim", sim);
    v("quad", quad);
    v("limits", limits);
    v("los", los);
    v("fov", fov);
    v("sensors", sensors);
    v("reward", reward);
    v("failure", failure);
    v("faults", faults);
    v("wind", wind);
  }
};

}  // namespace swarmsim::engine
