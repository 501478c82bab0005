// What each drone may know each tick: the FOV neighbour set N_i(t) of eq. (1), the IMU sample
// and the reference direction (the student's third input).
#pragma once

#include <span>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Eq. (1): j is a neighbour of i when ||p_j - p_i|| <= R, the angle between p_ij and the
// line of sight is <= omega/2, and no obstacle blocks the segment p_i -> p_j.
bool in_fov(const Model& m, const Data& d, int i, int j);
// N_i(t) into d.nb_offset / d.nb_index. With fov.memory > 0 also d.known_*: N_i(t) plus the
// drones that were in it at most that long ago and are still within R.
void neighbour_set(const Model& m, Data& d);
// N_i(t), eq. (1): what the metrics and rewards average over.
std::span<const int> fov_neighbours(const Data& d, int i);
// What agent i knows of: N_i(t) with the drones fov.memory still holds (N_i(t) without it).
std::span<const int> known_neighbours(const Model& m, const Data& d, int i);

// Unit vector from the agent to its current migration point (zero when on top of it).
Vec3 reference_direction(const Model& m, const Data& d, int i);
// Fills d.imu for agent i: v, a, R (row-major), reference direction.
void imu_sample(const Model& m, Data& d, int i);
// What a barometer on agent i reads: its height above the ground plane z = 0 (m).
inline float altitude(const Data& d, int i) { return static_cast<float>(d.pos[i].z()); }

// The migration point agent i flies to (the last one once every point is passed).
const Triple& current_waypoint(const Model& m, const Data& d, int i);

}  // namespace swarmsim::engine
