#include "engine/rollout.hpp"

#include <omp.h>

#include <algorithm>
#include <utility>

#include "engine/step.hpp"

namespace swarmsim::engine {

namespace {

// One parallel region of `items` work items: f(k, clock) for each, clock null when untimed.
template <class F>
void region(TickTimer* timer, bool wide, int items, int threads, F&& f) {
  if (!timer) {
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(threads)
    for (int k = 0; k < items; ++k) f(k, nullptr);
    return;
  }
  timer->begin_region(items);
  const double t0 = wall_s();
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(threads)
  for (int k = 0; k < items; ++k) {
    ItemClock clock = timer->item(k);
    f(k, &clock);
  }
  timer->end_region(wall_s() - t0, wide ? threads : 1);
}

// How the regions of a tick spread over threads.
struct Lanes {
  bool wide;         // fork at all: a fork-join costs more than a few agents' work without frames
  int ep_threads;    // for the per-episode regions
  int pair_threads;  // for the per-agent regions
};

Lanes lanes(const Model& m, std::span<Data* const> live, std::span<const std::pair<int, int>> pairs) {
  constexpr int kMinPairs = 16;
  // No more threads than items: a thread without work still holds up the join, for a whole
  // time slice when the machine is busy (one episode's begin_observe ran 20 ms instead of 0.1).
  const int threads = omp_get_max_threads();
  return {m.render_frames || static_cast<int>(pairs.size()) >= kMinPairs,
          std::max(1, std::min(threads, static_cast<int>(live.size()))),
          std::max(1, std::min(threads, static_cast<int>(pairs.size())))};
}

}  // namespace

std::span<Data* const> begin_tick(const Model& m, Batch& batch, TickTimer* timer) {
  std::span<Data* const> live;
  const auto gather = [&] { live = batch.live(); };
  if (timer) timer->serial(kBookkeeping, true, gather);
  else gather();
  if (live.empty()) return live;
  const auto pairs = batch.live_agents();
  const Lanes l = lanes(m, live, pairs);
  region(timer, l.wide, static_cast<int>(live.size()), l.ep_threads,
         [&](int e, ItemClock* c) { begin_observe(m, *live[e], c); });
  region(timer, l.wide, static_cast<int>(pairs.size()), l.pair_threads,
         [&](int k, ItemClock* c) { observe_agent(m, *live[pairs[k].first], pairs[k].second, c); });
  return live;
}

void end_tick(const Model& m, Batch& batch, TickTimer* timer) {
  const auto live = batch.ticking();
  const auto pairs = batch.live_agents();
  const Lanes l = lanes(m, live, pairs);
  region(timer, l.wide, static_cast<int>(pairs.size()), l.pair_threads, [&](int k, ItemClock* c) {
    timed(c, kDynamics, [&] { advance_agent(m, *live[pairs[k].first], pairs[k].second); });
  });
  const auto raise = [&] {
    for (const Data* d : live) raise_faults(*d);
  };
  if (timer) timer->serial(kBookkeeping, true, raise);
  else raise();
  region(timer, l.wide, static_cast<int>(live.size()), l.ep_threads,
         [&](int e, ItemClock* c) { timed(c, kBookkeeping, [&] { end_advance(m, *live[e]); }); });
}

std::span<Data* const> tick(const Model& m, Batch& batch, const ActFn& act, TickTimer* timer) {
  const auto live = begin_tick(m, batch, timer);
  if (live.empty()) return live;
  if (timer) timer->serial(kAct, true, [&] { act(live); });
  else act(live);
  end_tick(m, batch, timer);
  return live;
}

void rollout(const Model& m, Batch& batch, const ActFn& act, const TickFn& after_tick) {
  for (;;) {
    const auto ticked = tick(m, batch, act);
    if (ticked.empty()) return;
    if (after_tick)
      for (const Data* d : ticked) after_tick(*d);
  }
}

}  // namespace swarmsim::engine
