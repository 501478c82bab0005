#include "engine/perception.hpp"

#include <algorithm>
#include <cmath>

#include "engine/failure.hpp"

namespace swarmsim::engine {

const Triple& current_waypoint(const Model& m, const Data& d, int i) {
  const auto& points = d.world->scene.waypoints;
  return points[std::min(d.waypoint[i], static_cast<int>(points.size()) - 1)];
}

bool in_fov(const Model& m, const Data& d, int i, int j) {
  if (i == j || d.crashed[j] || gone(d, j)) return false;
  const Vec3 pij = d.pos[j] - d.pos[i];
  const double dist = pij.norm();
  if (dist > m.cfg.fov.range || dist <= 0) return false;
  const Vec3 los(std::cos(d.heading[i]), std::sin(d.heading[i]), 0.0);
  if (pij.dot(los) < m.cos_half_fov * dist) return false;
  return !d.world->obstacles.blocked(d.world->scene, d.pos[i], d.pos[j]);
}

namespace {

// fov.memory: j left i's sector (or went behind an obstacle) at most memory ticks ago and is
// still within R.
bool remembered(const Model& m, const Data& d, int i, int j) {
  if (i == j || d.crashed[j] || gone(d, j)) return false;
  return d.step - d.seen_step[static_cast<std::size_t>(i) * d.n + j] <= m.fov_memory_ticks &&
         (d.pos[j] - d.pos[i]).norm() <= m.cfg.fov.range;
}

void append_csr(std::vector<int>& offset, std::vector<int>& index, int i, std::vector<int>& ids) {
  std::sort(ids.begin(), ids.end());
  index.insert(index.end(), ids.begin(), ids.end());
  offset[i + 1] = static_cast<int>(index.size());
}

}  // namespace

void neighbour_set(const Model& m, Data& d) {
  // Drones are binned on a grid of cell R, so the cost per agent does not grow with the swarm.
  const double cell = m.cfg.fov.range;
  const bool memory = m.fov_memory_ticks > 0;
  thread_local std::vector<std::pair<long long, int>> bins;
  bins.clear();
  auto key = [&](int cx, int cy) { return (static_cast<long long>(cx) << 32) ^ (cy & 0xffffffffll); };
  auto cell_of = [&](double v) { return static_cast<int>(std::floor(v / cell)); };
  for (int j = 0; j < d.n; ++j) bins.emplace_back(key(cell_of(d.pos[j].x()), cell_of(d.pos[j].y())), j);
  std::sort(bins.begin(), bins.end());
  d.nb_offset.assign(d.n + 1, 0);
  d.nb_index.clear();
  d.known_index.clear();
  thread_local std::vector<int> found, known;
  for (int i = 0; i < d.n; ++i) {
    found.clear();
    known.clear();
    if (!d.crashed[i] && !failed(d, i)) {
      const int cx = cell_of(d.pos[i].x()), cy = cell_of(d.pos[i].y());
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const long long k = key(cx + dx, cy + dy);
          auto it = std::lower_bound(bins.begin(), bins.end(), std::make_pair(k, -1));
          for (; it != bins.end() && it->first == k; ++it) {
            const int j = it->second;
            if (in_fov(m, d, i, j)) {
              found.push_back(j);
              if (memory) d.seen_step[static_cast<std::size_t>(i) * d.n + j] = d.step;
            }
            if (memory && remembered(m, d, i, j)) known.push_back(j);
          }
        }
    }
    append_csr(d.nb_offset, d.nb_index, i, found);
    if (memory) append_csr(d.known_offset, d.known_index, i, known);
  }
}

std::span<const int> fov_neighbours(const Data& d, int i) {
  return {d.nb_index.data() + d.nb_offset[i], d.nb_index.data() + d.nb_offset[i + 1]};
}

std::span<const int> known_neighbours(const Model& m, const Data& d, int i) {
  if (m.fov_memory_ticks == 0) return fov_neighbours(d, i);
  return {d.known_index.data() + d.known_offset[i], d.known_index.data() + d.known_offset[i + 1]};
}

Vec3 reference_direction(const Model& m, const Data& d, int i) {
  const Vec3 to_goal = to_vec(current_waypoint(m, d, i)) - d.pos[i];
  const double len = to_goal.norm();
  return len > 1e-9 ? Vec3(to_goal / len) : Vec3::Zero();
}

void imu_sample(const Model& m, Data& d, int i) {
  d.ref_dir[i] = reference_direction(m, d, i);
  float* out = imu_of(d, i).data();
  const Mat3 r = d.att[i].toRotationMatrix();
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(d.vel[i][k]);
  for (int k = 0; k < 3; ++k) out[3 + k] = static_cast<float>(d.acc[i][k]);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) out[6 + 3 * row + col] = static_cast<float>(r(row, col));
  for (int k = 0; k < 3; ++k) out[15 + k] = static_cast<float>(d.ref_dir[i][k]);
}

}  // namespace swarmsim::engine
