#pragma once
// Basic numeric types shared by every part of the solver.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace gouge {

using Vec3 = Eigen::Vector3d;
using Mat3X = Eigen::Matrix3Xd;
using VecX = Eigen::VectorXd;
using Index = std::int32_t;  // array position of a particle; may change when re-sorted
using Id = std::int64_t;     // stable particle id, never changes

}  // namespace gouge
