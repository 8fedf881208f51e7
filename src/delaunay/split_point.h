#pragma once
// Internal: whether a split point computed in floating point can be used.

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh::detail {

/// A split of `e` at `x` makes faces of positive area only if `x` is finite,
/// differs from both endpoints and lies on no line through an endpoint and
/// an apex (exact test). On an edge a few ulps long (or whose length
/// underflows) the rounded point can fall on an endpoint; on a mesh whose
/// coordinates span too many orders of magnitude (1 and 1e308) it can fall
/// on a vertex of a neighbouring edge. Then no split is possible and the
/// runners stop with split_not_representable rather than build a degenerate
/// face.
inline bool split_point_ok(const HalfedgeMesh& m, const Positions& pos, Edge e, const Vec3& x) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vec3& p = pos[m.tail(h)];
  const Vec3& q = pos[m.tip(h)];
  if (!x.allFinite() || x == p || x == q) return false;
  for (const Halfedge g : {h, HalfedgeMesh::twin(h)}) {
    if (m.is_boundary(g)) continue;
    const Vec3& apex = pos[m.tip(m.next(g))];
    if (collinear(x, p, apex) || collinear(x, q, apex)) return false;
  }
  return true;
}

}  // namespace delmesh::detail
