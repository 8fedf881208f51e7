#include "delmesh/delaunay/check.h"

namespace delmesh {

CheckReport check_delaunay(const HalfedgeMesh& mesh, const Positions& pos, BoundaryMode boundary) {
  validate_position_count(mesh, pos);
  CheckReport r;
  for (std::size_t i = 0; i < mesh.num_edges(); ++i) {
    const Edge e(static_cast<std::uint32_t>(i));
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    const Halfedge t = HalfedgeMesh::twin(h);
    const Vec3& p = pos[mesh.tail(h)];
    const Vec3& q = pos[mesh.tip(h)];
    Sign s;
    const bool on_boundary = mesh.is_boundary(e);
    if (on_boundary) {
      const Halfedge in = mesh.is_boundary(h) ? t : h;
      s = cot_sign(p, q, pos[mesh.tip(mesh.next(in))]);
      ++r.boundary_edges;
    } else {
      s = delaunay_sign(p, q, pos[mesh.tip(mesh.next(h))], pos[mesh.tip(mesh.next(t))]);
      ++r.interior_edges;
    }
    if (s == Sign::zero) ++r.ties;
    if (s != Sign::negative) continue;
    const bool counts = !on_boundary || boundary == BoundaryMode::split;
    if (on_boundary) {
      ++r.obtuse_boundary_edges;
    } else {
      ++r.nld_interior_edges;
    }
    if (!counts) continue;
    r.is_delaunay = false;
    const double excess = delaunay_excess(mesh, pos, e);
    if (!r.worst_edge.is_valid() || excess > r.max_excess_rad) {
      r.max_excess_rad = excess;
      r.worst_edge = e;
    }
  }
  return r;
}

}  // namespace delmesh
