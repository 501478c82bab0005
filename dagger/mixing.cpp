#include "dagger/mixing.hpp"

#include <cmath>

#include "engine/dynamics.hpp"
#include "engine/failure.hpp"
#include "engine/rng.hpp"

namespace swarmsim::dagger {

namespace {
// The beta rule's coin flips, apart from every engine stream.
constexpr auto kBetaStream = static_cast<engine::Stream>(static_cast<std::uint32_t>(engine::Stream::kUser) + 16);
}  // namespace

bool predicts_collision(const MixConfig& mix, const engine::Model& m, const engine::Data& d, int i,
                        const engine::Vec3& command) {
  const double dt = m.cfg.sim.dt_control;
  const double r = m.cfg.quad.r_body;
  const int steps = static_cast<int>(std::ceil(mix.horizon / dt - 1e-9));
  const engine::World& w = *d.world;
  engine::Vec3 p = d.pos[i], v = d.vel[i];
  for (int k = 1; k <= steps; ++k) {
    v = engine::limit_command(m.cfg.limits, command, v, dt);
    p += v * dt;
    if (w.scene.ground && p.z() < r + mix.margin) return true;
    if (w.obstacles.distance(w.scene, p, r + mix.margin) < r + mix.margin) return true;
    const double t = k * dt;
    for (int j = 0; j < d.n; ++j) {
      if (j == i || d.crashed[j] || engine::gone(d, j)) continue;
      if ((d.pos[j] + d.vel[j] * t - p).norm() < 2 * r + mix.margin) return true;
    }
  }
  return false;
}

bool expert_executes(const MixConfig& mix, double beta, int iteration, const engine::Model& m,
                     const engine::Data& d, int i, const engine::Vec3& a_student,
                     const engine::Vec3& a_expert) {
  if (iteration == 0) return true;
  if (mix.rule == MixRule::kBeta) {
    const engine::RngKey key{d.seed, std::uint64_t(i), std::uint64_t(d.step), kBetaStream};
    return engine::uniform(key, std::uint64_t(iteration)) < beta;
  }
  return (a_student - a_expert).norm() >= mix.xi || predicts_collision(mix, m, d, i, a_student);
}

}  // namespace swarmsim::dagger
