#pragma once
// Internal: the exact scans of make_delaunay (Algorithm 1's loop condition),
// fused with the face statistics, since both visit every face.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/workers.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/stats/angle_stats.h"

namespace delmesh::detail {

struct ScanResult {
  std::vector<std::uint32_t> nld;  ///< edges that need work, by increasing index
  SurfaceStats stats;              ///< of the whole mesh (ScanOptions::statistics)
  /// With ScanOptions::part_mult: the faces with vertices in two parts, a
  /// bit per face (face f: bit f & 63 of word f >> 6).
  std::vector<std::uint64_t> mixed;
};

/// A check of face f; `surely_proper` is true when the scan's filter has
/// certified that f's vertices are three distinct points not on a line (never
/// for a degenerate face), so that only an uncertified face needs exact tests.
using FaceCheck = std::function<void(Face f, bool surely_proper)>;

/// Below this many edges a scan runs on the calling thread only: handing
/// out its chunks would cost more than it saves.
inline constexpr std::size_t kScanParallelMinEdges = 20000;

struct ScanOptions {
  bool check_boundary = true;  ///< boundary edges with an obtuse corner are NLD
  /// Called for every face with a corner that is not certainly acute: a
  /// superset of the degenerate faces (two vertices at one point, or three on
  /// a line). Called from any of the workers, in increasing order within a
  /// chunk of faces. An exception ends its chunk; once every chunk is done, the
  /// lowest chunk's is rethrown.
  FaceCheck check_face;
  /// If not 0: list the faces whose vertices are not all in one part, where
  /// vertex v's part is (v * part_mult) >> 32 (the borders of the parallel
  /// swap pass's parts).
  std::uint64_t part_mult = 0;
  /// The threads the scan may use; null: the calling thread only.
  Workers* workers = nullptr;
  /// Compute ScanResult::stats; false: they stay zero, and a face costs only
  /// the classification of its corners.
  bool statistics = true;
};

/// Every edge that is not locally Delaunay by the exact predicate (boundary
/// edges only if `check_boundary`: obtuse opposite angle), and the face
/// statistics, in one pass over the faces. On meshes with
/// kScanParallelMinEdges edges or more the workers take chunks of faces as
/// they go; the result does not depend on which took which, or on how many
/// workers there are.
ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options);

}  // namespace delmesh::detail
