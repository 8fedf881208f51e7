#pragma once
/// \file
/// Vector type for positions: Eigen's fixed-size 3-vector of doubles.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace delmesh {

/// A point or vector in R^3, double precision.
using Vec3 = Eigen::Vector3d;

}  // namespace delmesh
