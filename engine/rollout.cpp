#include "engine/rollout.hpp"

#include <omp.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "engine/step.hpp"

namespace swarmsim::engine {

namespace {
// Every (episode, agent) pair of the live episodes, so that threads share work evenly
// whether there is one large episode or many small ones.
std::vector<std::pair<int, int>> agent_pairs(std::span<Data* const> live) {
  std::vector<std::pair<int, int>> pairs;
  for (int e = 0; e < static_cast<int>(live.size()); ++e)
    for (int i = 0; i < live[e]->n; ++i) pairs.emplace_back(e, i);
  return pairs;
}
}  // namespace

void tick(const Model& m, std::span<Data* const> live, const ActFn& act) {
  const auto pairs = agent_pairs(live);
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
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(ep_threads)
  for (int e = 0; e < n_live; ++e) begin_observe(m, *live[e]);
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(pair_threads)
  for (int k = 0; k < n_pairs; ++k) observe_agent(m, *live[pairs[k].first], pairs[k].second);
  act(live);
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(pair_threads)
  for (int k = 0; k < n_pairs; ++k) advance_agent(m, *live[pairs[k].first], pairs[k].second);
#pragma omp parallel for schedule(dynamic, 1) if (wide) num_threads(ep_threads)
  for (int e = 0; e < n_live; ++e) end_advance(m, *live[e]);
}

void rollout(const Model& m, std::span<Data> episodes, const ActFn& act,
             const TickFn& after_tick) {
  std::vector<Data*> live;
  for (int e = 0; e < static_cast<int>(episodes.size()); ++e) episodes[e].slot = e;
  for (;;) {
    live.clear();
    for (auto& d : episodes)
      if (!d.done) live.push_back(&d);
    if (live.empty()) return;
    tick(m, live, act);
    if (after_tick)
      for (Data* d : live) after_tick(*d, d->slot);
  }
}

}  // namespace swarmsim::engine
