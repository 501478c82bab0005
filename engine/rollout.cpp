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

}  // namespace

std::span<Data* const> tick(const Model& m, Batch& batch, const ActFn& act, TickTimer* timer) {
  std::span<Data* const> live;
  const auto gather = [&] { live = batch.live(); };
  if (timer) timer->serial(kBookkeeping, true, gather);
  else gather();
  const std::span<const std::pair<int, int>> pairs = batch.live_agents();
  if (live.empty()) return live;
  const int n_live = static_cast<int>(live.size());
  const int n_pairs = static_cast<int>(pairs.size());
  // A fork-join costs more than a few agents' work when nothing is rendered.
  constexpr int kMinPairs = 16;
  const bool wide = m.render_frames || n_pairs >= kMinPairs;
  // No more threads than items: a thread without work still holds up the join, for a whole
  // time slice when the machine is busy (one episode's begin_observe ran 20 ms instead of 0.1).
  const int threads = omp_get_max_threads();
  const int ep_threads = std::max(1, std::min(threads, n_live));
  const int pair_threads = std::max(1, std::min(threads, n_pairs));
  region(timer, wide, n_live, ep_threads, [&](int e, ItemClock* c) { begin_observe(m, *live[e], c); });
  region(timer, wide, n_pairs, pair_threads,
         [&](int k, ItemClock* c) { observe_agent(m, *live[pairs[k].first], pairs[k].second, c); });
  if (timer) timer->serial(kAct, true, [&] { act(live); });
  else act(live);
  region(timer, wide, n_pairs, pair_threads,
         [&](int k, ItemClock* c) { timed(c, kDynamics, [&] { advance_agent(m, *live[pairs[k].first], pairs[k].second); }); });
  region(timer, wide, n_live, ep_threads,
         [&](int e, ItemClock* c) { timed(c, kBookkeeping, [&] { end_advance(m, *live[e]); }); });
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
