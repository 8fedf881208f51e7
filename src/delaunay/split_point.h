#pragma once
// Internal: whether a split point computed in floating point can be used.

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh::detail {

/// A split of `e` at `x` makes faces of positive area only if `x` is finite,
/// differs from both endpoints and lies on no line through an endpoint and
/// an apex (exact test); what breaks first, none if nothing does. The
/// rounded point can fall on an endpoint on an edge a few ulps long (or
/// whose length underflows), but also on a long edge where the point is
/// within rounding of one end (a 2-exposed crossing near it); it can fall
/// on the line to an apex where a face beside the edge is nearly flat, or on
/// a mesh whose coordinates span too many orders of magnitude (1 and
/// 1e308). Then no split is possible and the runners stop with
/// split_not_representable rather than build a degenerate face.
inline UnsplittableReason split_point_problem(const HalfedgeMesh& m, const Positions& pos, Edge e,
                                              const Vec3& x) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vec3& p = pos[m.tail(h)];
  const Vec3& q = pos[m.tip(h)];
  if (!x.allFinite()) return UnsplittableReason::not_finite;
  if (x == p || x == q) return UnsplittableReason::on_endpoint;
  for (const Halfedge g : {h, HalfedgeMesh::twin(h)}) {
    if (m.is_boundary(g)) continue;
    const Vec3& apex = pos[m.tip(m.next(g))];
    if (collinear(x, p, apex) || collinear(x, q, apex)) return UnsplittableReason::zero_area_face;
  }
  return UnsplittableReason::none;
}

}  // namespace delmesh::detail
