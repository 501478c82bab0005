// Sensing and actuation faults (faults: in the experiment), applied to one agent inside the
// per-agent stages: spurious boxes and depth dropout on a fresh frame, dropped and late frames,
// late commands. Every draw is keyed by (seed, agent, tick) on its own stream.
#pragma once

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// No new frame reaches agent i this tick (faults.frame_drop; never on the first tick).
bool frame_dropped(const Model& m, const Data& d, int i);
// On a frame just rendered and detected: faults.false_positives boxes appended after the real
// ones (while slots are free), faults.depth_dropout pixels set to 0.
void corrupt_frame(const Model& m, Data& d, int i);
// faults.frame_latency: swaps agent i's frames for those captured that many ticks ago (the first
// frame until there are any); a dropped capture repeats the one before it.
void delay_frames(const Model& m, Data& d, int i, bool dropped);
// The action agent i executes this tick: d.action[i], or with faults.command_latency k the one
// given k ticks ago (zero velocity for the first k ticks); queues d.action[i].
Vec3 delayed_action(const Model& m, Data& d, int i);

}  // namespace swarmsim::engine
