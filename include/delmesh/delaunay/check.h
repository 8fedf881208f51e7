#pragma once
/// \file
/// check_delaunay: an independent full scan of every edge by the exact
/// predicates. It shares no state with make_delaunay's queues.

#include <cstddef>

#include "delmesh/delaunay/make_delaunay.h"

namespace delmesh {

/// Result of check_delaunay.
struct CheckReport {
  std::size_t interior_edges = 0;
  std::size_t boundary_edges = 0;
  std::size_t nld_interior_edges = 0;     ///< opposite angles sum to more than pi (exact)
  std::size_t obtuse_boundary_edges = 0;  ///< opposite angle above pi/2 (exact)
  std::size_t ties = 0;  ///< edges exactly at the limit (sum pi, or right angle): Delaunay
  /// Largest rounded excess over all edges that fail, in radians: angle sum
  /// minus pi (interior) or angle minus pi/2 (boundary); 0 when none fails.
  double max_excess_rad = 0.0;
  Edge worst_edge;  ///< the edge with max_excess_rad (invalid when none fails)
  /// True if no interior edge is NLD and, when boundary edges were checked, no
  /// boundary edge is obtuse.
  bool is_delaunay = true;
};

/// Checks every edge. With `boundary == BoundaryMode::keep` obtuse boundary
/// edges are counted but do not make the mesh fail.
/// \throws InputError as validate_position_count.
CheckReport check_delaunay(const HalfedgeMesh& mesh, const Positions& positions,
                           BoundaryMode boundary = BoundaryMode::split);

}  // namespace delmesh
