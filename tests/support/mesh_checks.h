#pragma once
// Independent checks used by the property tests. They share no code with the
// library's predicates: the Delaunay test here works from exact squared edge
// lengths (law of cosines, Heron) in GMP rationals.

#include <cstddef>
#include <functional>
#include <string>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::test {

/// The API edge's position-count rule: calls `run` on `indexed` with one
/// position too few and with one too many, and expects an InputError whose
/// message is "N positions for M vertices" (with a prefix at most) each time.
void expect_position_count_errors(const IndexedMesh& indexed,
                                  const std::function<void(HalfedgeMesh&, Positions&)>& run);

/// Exact sign of cot(alpha) + cot(beta) for interior edge e (or of cot(gamma)
/// for a boundary edge), from squared lengths: -1, 0, +1.
int independent_delaunay_sign(const HalfedgeMesh& m, const Positions& pos, Edge e);

/// Number of interior edges with negative sign, and of boundary edges with
/// negative sign.
struct IndependentCheck {
  std::size_t nld_interior = 0;
  std::size_t obtuse_boundary = 0;
};
IndependentCheck independent_check(const HalfedgeMesh& m, const Positions& pos);

/// The NLD interior edges (by independent_delaunay_sign) by what blocks their
/// swap, from the face list alone (Section 4.2.4): swappable (the opposing
/// edge [u, v] does not exist), or 2-, 3- or 4-exposed (how many faces of the
/// swap tet (p, q, u, v) are faces of the mesh).
struct NldClassification {
  std::size_t swappable = 0;
  std::size_t exposed2 = 0;
  std::size_t exposed3 = 0;
  std::size_t exposed4 = 0;
  [[nodiscard]] std::size_t total() const { return swappable + exposed2 + exposed3 + exposed4; }
};
NldClassification classify_nld_edges(const HalfedgeMesh& m, const Positions& pos);

/// Topological invariants.
struct Topology {
  long long euler = 0;           ///< V - E + F over non-isolated vertices
  std::size_t components = 0;    ///< face-connected components
  std::size_t boundary_loops = 0;
  bool operator==(const Topology&) const = default;
};
Topology topology(const HalfedgeMesh& m);

/// Empty string if every invariant holds, otherwise the validate() report.
std::string validation_problems(const HalfedgeMesh& m);

}  // namespace delmesh::test
