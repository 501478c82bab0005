// Small value types shared by every stage.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swarmsim::engine {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  // body -> world

// YAML-facing triple (Eigen types stay out of config structs so they serialise trivially).
using Triple = std::array<double, 3>;

inline Vec3 to_vec(const Triple& t) { return {t[0], t[1], t[2]}; }

inline constexpr double kGravity = 9.81;  // m/s^2

}  // namespace swarmsim::engine
