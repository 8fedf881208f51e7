#pragma once
/// \file
/// Face-angle statistics in the columns of Table 1.

#include <cstddef>

#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh {

/// Statistics over all face corners, angles in degrees.
struct AngleStats {
  double min_deg = 0.0;           ///< smallest face angle
  double max_deg = 0.0;           ///< largest face angle
  double pct_below_30 = 0.0;      ///< % of corners with angle < 30 degrees
  double pct_above_120 = 0.0;     ///< % of corners with angle > 120 degrees
  std::size_t corners = 0;        ///< 3 * faces
};

/// Angle statistics of every face of the mesh. An empty mesh gives zeros.
AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos);

}  // namespace delmesh
