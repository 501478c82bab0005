// Faults and perturbations of an experiment (issue 29): drone failures, sensing faults and
// latencies, wind. Every one is off by default, and off leaves every digest as it was; each draws
// from its own counter-RNG stream (engine/rng.hpp). The detector's miss rate, box jitter and
// depth noise are the older sensors.detection_dropout, box_jitter and depth_noise.
#pragma once

#include <array>

#include "engine/config_io.hpp"
#include "engine/types.hpp"

namespace swarmsim::engine {

// What a failed drone does: drops with its motors off (then lies where it lands), holds its
// position in the air (an obstacle the others see and must avoid), or leaves the world.
enum class FailureMode { kFall, kHover, kVanish };
constexpr std::array<const char*, 3> enum_names(FailureMode) { return {"fall", "hover", "vanish"}; }

// `count` drones, drawn per episode, fail at times drawn per episode and drone, uniform in
// [t_min, t_max]. Failed drones are left out of the survivors' success and metrics.
struct FailureConfig {
  int count = 0;         // drones that fail per episode (0 = off), < the swarm size
  double t_min = 10.0;   // s, earliest failure
  double t_max = 10.0;   // s, latest failure (= t_min: all at t_min)
  FailureMode mode = FailureMode::kHover;
  template <class V>
  void visit(V& v) {
    v("count", count, Range{0, 1e6});
    v("t_min", t_min, Range{0, 1e5});
    v("t_max", t_max, Range{0, 1e5});
    v("mode", mode);
  }
};

// Sensing and actuation faults beyond sensors.detection_dropout / box_jitter / depth_noise.
struct FaultConfig {
  double false_positives = 0.0;  // mean spurious boxes per frame (Poisson), after the real ones
  double depth_dropout = 0.0;    // probability a depth pixel reads 0 (no return)
  double frame_drop = 0.0;       // probability per agent and tick that no new frame arrives (the last one stays)
  int frame_latency = 0;         // ticks: the policy sees the frames (gray, depth, boxes) of this many ticks ago
  int command_latency = 0;       // ticks: a command is executed this many ticks after the policy gave it
  template <class V>
  void visit(V& v) {
    v("false_positives", false_positives, Range{0, 256});
    v("depth_dropout", depth_dropout, Range{0, 1});
    v("frame_drop", frame_drop, Range{0, 1});
    v("frame_latency", frame_latency, Range{0, 100});
    v("command_latency", command_latency, Range{0, 100});
  }
};

// Wind acting through the linear drag: the drag force is -quad.drag (v - wind). Gusts follow the
// Dryden longitudinal spectrum on each world axis (a first-order Gauss-Markov process with
// correlation time gust_length / max(|mean|, 1 m/s); Dryden's second-order lateral and vertical
// forms are not modelled), one gust field for the whole swarm (drones a few metres apart are far
// closer than gust_length), stepped at the inner rate.
struct WindConfig {
  Triple mean{0.0, 0.0, 0.0};        // m/s, world frame
  Triple gust_sigma{0.0, 0.0, 0.0};  // m/s, standard deviation of the gusts per axis
  double gust_length = 30.0;         // m, Dryden turbulence scale length L
  bool on() const {
    for (int k = 0; k < 3; ++k)
      if (mean[k] != 0.0 || gust_sigma[k] != 0.0) return true;
    return false;
  }
  template <class V>
  void visit(V& v) {
    v("mean", mean, Range{-100, 100});
    v("gust_sigma", gust_sigma, Range{0, 100});
    v("gust_length", gust_length, Range{0.1, 1e5});
  }
};

}  // namespace swarmsim::engine
