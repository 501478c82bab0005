// Drone failures (failure: in the experiment): which drones fail and when is drawn per episode
// from the counter RNG; from then on a failed drone falls, hovers in place or is gone, and is
// left out of the survivors' success and metrics.
#pragma once

#include <cstdint>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Data::failed of one agent.
enum FailState : std::uint8_t {
  kFlying = 0,   // not failed
  kFalling = 1,  // motors off, integrated until it meets the ground or an obstacle
  kDown = 2,     // fell and lies where it landed
  kHovering = 3, // holds its position: an obstacle the others see and can hit
  kGone = 4,     // left the world: not seen, not rendered, not hit
};

inline bool failed(const Data& d, int i) { return d.failed[i] != kFlying; }
inline bool gone(const Data& d, int i) { return d.failed[i] == kGone; }
// The drone does not move any more (hovering, down or gone).
inline bool holds_still(const Data& d, int i) { return d.failed[i] >= kDown; }

// Draws d.fail_time at reset: failure.count agents (chosen by their draws), each at a time
// uniform in [t_min, t_max]; the others never fail.
void draw_failures(const Model& m, Data& d);
// Episode stage at the start of a tick: agents whose time has come fail (mode of failure.mode).
void apply_failures(const Model& m, Data& d);

}  // namespace swarmsim::engine
