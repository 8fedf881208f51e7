#pragma once
// Internal: the exact scans of make_delaunay (Algorithm 1's loop condition),
// fused with the face statistics, since both visit every face.

#include <cstdint>
#include <functional>
#include <vector>

#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/stats/angle_stats.h"

namespace delmesh::detail {

struct ScanResult {
  std::vector<std::uint32_t> nld;  ///< edges that need work, by increasing index
  SurfaceStats stats;              ///< of the whole mesh
};

/// Every edge that is not locally Delaunay by the exact predicate (boundary
/// edges only if `check_boundary`: obtuse opposite angle), and the face
/// statistics, in one pass over the faces: each edge is decided from the face
/// of its halfedge 0, or from its one face if that halfedge is a boundary.
/// Meshes with more than 20000 edges are split between two threads; `also`
/// (if set) runs on the first before its half. Exceptions from `also` are
/// rethrown after both halves finish.
ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, bool check_boundary,
                     const std::function<void()>& also = {});

/// The same over one thread, for a caller that runs other work beside it.
ScanResult scan_mesh_serial(const HalfedgeMesh& mesh, const Positions& pos, bool check_boundary);

}  // namespace delmesh::detail
