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

/// A check of face f; `surely_proper` is true when the scan's filter has
/// certified that f's vertices are three distinct points not on a line (never
/// for a degenerate face), so that only an uncertified face needs exact tests.
using FaceCheck = std::function<void(Face f, bool surely_proper)>;

struct ScanOptions {
  bool check_boundary = true;  ///< boundary edges with an obtuse corner are NLD
  /// Called for every face with a corner that is not certainly acute: a
  /// superset of the degenerate faces (two vertices at one point, or three on
  /// a line). Called from both threads, in increasing order within a chunk
  /// of faces. An exception ends its chunk; once every chunk is done, the
  /// lowest chunk's is rethrown.
  FaceCheck check_face;
};

/// Every edge that is not locally Delaunay by the exact predicate (boundary
/// edges only if `check_boundary`: obtuse opposite angle), and the face
/// statistics, in one pass over the faces. On meshes with 20000 edges or
/// more two threads take chunks of faces as they go; the result does not
/// depend on which took which.
ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options);

}  // namespace delmesh::detail
