#pragma once
// Internal: whether a split point computed in floating point can be used.

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::detail {

/// A split of `e` at `x` makes two edges of positive length only if `x` is
/// finite and differs from both endpoints. On an edge a few ulps long (or
/// whose length underflows) the rounded point can fall on an endpoint: then
/// no split is possible and the runners stop with split_not_representable
/// rather than build a face with two vertices at one point.
inline bool split_point_ok(const HalfedgeMesh& m, const Positions& pos, Edge e, const Vec3& x) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  return x.allFinite() && x != pos[m.tail(h)] && x != pos[m.tip(h)];
}

}  // namespace delmesh::detail
