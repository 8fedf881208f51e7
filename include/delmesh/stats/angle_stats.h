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
/// A corner counts as below 30 (above 120) degrees when its cosine is above
/// cos 30 (below cos 120); min and max are exact atan2 angles of the extreme
/// corners.
/// \throws InputError unless pos.size() == mesh.num_vertices()
///   (validate_position_count()).
AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos);

/// Angle statistics and total area in one pass over the faces.
struct SurfaceStats {
  AngleStats angles;
  double area = 0.0;  ///< sum of face areas (Kahan summation)
};
/// \throws as angle_stats().
SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos);

/// surface_stats() on up to `threads` threads, as MakeDelaunayOptions::threads:
/// 0 = every CPU the caller's TBB arena allows, 1 = the calling thread alone
/// (the overload above). The faces are taken in the same chunks and merged in
/// the same order for every count, so the result is the same to the bit.
/// \throws as angle_stats(), and InputError if threads < 0.
SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos, int threads);

}  // namespace delmesh
