// Many episodes in lockstep: every live episode observes, one call chooses the actions of all
// of them (so a network can run one batch), every live episode advances.
#pragma once

#include <functional>
#include <span>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Writes d.action for every agent of every live episode given.
using ActFn = std::function<void(std::span<Data* const> live)>;
// Called after every tick of every live episode, serially and in episode order.
using TickFn = std::function<void(const Data& d, int episode)>;

// Runs until every episode is done. Episode k gets d.slot-independent work only: results are
// the same for any OpenMP thread count.
void rollout(const Model& m, std::span<Data> episodes, const ActFn& act,
             const TickFn& after_tick = {});

// One tick of the given live episodes (the body of rollout(), for callers that drive the loop).
void tick(const Model& m, std::span<Data* const> live, const ActFn& act);

}  // namespace swarmsim::engine
