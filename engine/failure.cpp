#include "engine/failure.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

#include "engine/rng.hpp"

namespace swarmsim::engine {

void draw_failures(const Model& m, Data& d) {
  std::fill(d.failed.begin(), d.failed.end(), kFlying);
  std::fill(d.fail_time.begin(), d.fail_time.end(), std::numeric_limits<double>::infinity());
  const auto& f = m.cfg.failure;
  if (f.count == 0) return;
  // Draw 0 of each agent orders them (ties by index), draw 1 is its failure time.
  auto key = [&](int i) { return RngKey{d.seed, static_cast<std::uint64_t>(i), 0, Stream::kFailure}; };
  std::vector<int> order(d.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double ua = uniform(key(a), 0), ub = uniform(key(b), 0);
    return ua != ub ? ua < ub : a < b;
  });
  for (int k = 0; k < f.count; ++k) {
    const int i = order[k];
    d.fail_time[i] = f.t_min + (f.t_max - f.t_min) * uniform(key(i), 1);
  }
}

void apply_failures(const Model& m, Data& d) {
  if (m.cfg.failure.count == 0) return;
  constexpr FailState kInto[] = {kFalling, kHovering, kGone};  // by FailureMode
  for (int i = 0; i < d.n; ++i) {
    if (failed(d, i) || d.crashed[i] || d.t < d.fail_time[i] - 1e-9) continue;
    d.failed[i] = kInto[static_cast<int>(m.cfg.failure.mode)];
    if (holds_still(d, i)) d.vel[i] = d.acc[i] = Vec3::Zero();
  }
}

}  // namespace swarmsim::engine
