#include "engine/wind.hpp"

#include <algorithm>
#include <cmath>

#include "engine/rng.hpp"

namespace swarmsim::engine {

namespace {

constexpr double kMinAdvection = 1.0;  // m/s: calm air still carries its eddies past a hovering drone

// One draw per axis: normal(key, 3 * draw + axis).
Vec3 normals(const RngKey& key, int draw) {
  return {normal(key, 3 * draw), normal(key, 3 * draw + 1), normal(key, 3 * draw + 2)};
}

}  // namespace

void reset_wind(const Model& m, Data& d) {
  d.gust = Vec3::Zero();
  if (!m.cfg.wind.on()) return;
  d.gust = to_vec(m.cfg.wind.gust_sigma).cwiseProduct(normals(RngKey{d.seed, 0, 0, Stream::kWind}, 0));
}

void step_wind(const Model& m, Data& d) {
  if (d.wind.empty()) return;
  const auto& w = m.cfg.wind;
  const Vec3 mean = to_vec(w.mean), sigma = to_vec(w.gust_sigma);
  // Dryden's longitudinal spectrum per axis, sampled exactly: g' = a g + sigma sqrt(1 - a^2) n.
  const double tau = w.gust_length / std::max(mean.norm(), kMinAdvection);
  const double a = std::exp(-m.dt_inner / tau), b = std::sqrt(1.0 - a * a);
  const RngKey key{d.seed, 0, static_cast<std::uint64_t>(d.step) + 1, Stream::kWind};
  for (std::size_t k = 0; k < d.wind.size(); ++k) {
    d.wind[k] = mean + d.gust;
    d.gust = a * d.gust + b * sigma.cwiseProduct(normals(key, static_cast<int>(k)));
  }
}

}  // namespace swarmsim::engine
