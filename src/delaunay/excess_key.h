#pragma once
// Internal: the priority of an NLD edge in the queues of both runners.

#include <cmath>

#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::detail {

/// Orders like the excess (angle sum - pi, or apex angle - pi/2 on the
/// boundary) over (0, pi), where an NLD edge's excess lies: -cot(excess),
/// from dot and cross products. No atan2: the two of delaunay_excess were a
/// sixth of a swap on torus-knot meshes. Rounded; for ordering only (every
/// decision is the exact predicate's).
inline double excess_key(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  auto cot_at = [&](Halfedge g) {
    const Vec3& c = pos[m.tip(m.next(g))];
    const Vec3 a = pos[m.tail(g)] - c, b = pos[m.tip(g)] - c;
    return a.dot(b) / a.cross(b).norm();
  };
  // Only NLD edges are keyed, whose exact cot sum (or cot gamma) is negative;
  // one that rounds to zero or above has an excess within rounding of 0, so
  // it goes last (its key would otherwise jump to +inf or flip sign).
  double key;
  bool rounded_away = false;
  if (m.is_boundary(h) || m.is_boundary(t)) {
    const double c = cot_at(m.is_boundary(h) ? t : h);
    rounded_away = std::isfinite(c) && !(c < 0);
    key = 1.0 / c;  // -cot(gamma - pi/2) = tan(gamma)
  } else {
    const double ca = cot_at(h), cb = cot_at(t);
    rounded_away = std::isfinite(ca) && std::isfinite(cb) && !(ca + cb < 0);
    key = -(ca * cb - 1) / (ca + cb);
  }
  if (rounded_away) return -1e300;
  if (std::isfinite(key)) return key;
  return delaunay_excess(m, pos, e) > 0 ? 1e300 : -1e300;  // a degenerate face
}

}  // namespace delmesh::detail
