// The lockstep tick loop, the one every caller steps through: each live episode of a batch
// observes, one call chooses the actions of all of them (so a network can run one batch), each
// live episode advances. Optionally timed stage by stage (engine/timers.hpp).
#pragma once

#include <functional>
#include <span>

#include "engine/batch.hpp"
#include "engine/data.hpp"
#include "engine/model.hpp"
#include "engine/timers.hpp"

namespace swarmsim::engine {

// Writes d.action for every agent of every live episode given.
using ActFn = std::function<void(std::span<Data* const> live)>;
// Called after every tick of every live episode, serially and in slot order.
using TickFn = std::function<void(const Data& d)>;

// One tick of the batch's live episodes; with a timer, each stage's time is added to it.
// Returns the episodes it ticked (none once all are done), valid until the next tick.
// Results are the same for any OpenMP thread count and with or without a timer.
std::span<Data* const> tick(const Model& m, Batch& batch, const ActFn& act, TickTimer* timer = nullptr);

// The two halves of tick(), for a driver that hands the act gap to someone else (the Python
// VecEnv): begin_tick observes the live episodes and returns them; once their actions are
// written, end_tick advances the same episodes. tick() is exactly begin_tick, act, end_tick.
std::span<Data* const> begin_tick(const Model& m, Batch& batch, TickTimer* timer = nullptr);
void end_tick(const Model& m, Batch& batch, TickTimer* timer = nullptr);

// Ticks until every episode of the batch is done.
void rollout(const Model& m, Batch& batch, const ActFn& act, const TickFn& after_tick = {});

}  // namespace swarmsim::engine
