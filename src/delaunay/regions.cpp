// Regions: the faces joined by edges whose four vertices are exactly coplanar
// and whose two faces are not folded onto each other.

#include "regions.h"

namespace delmesh::detail {

bool Regions::planar_flip(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const std::uint32_t l0 = label(h), l1 = label(t);
  if (l0 != kWild && l1 != kWild) return l0 == l1;
  if (l0 == kWild && l1 == kWild) return false;
  // A collinear face next to a region: flipping its straight-angle edge gives
  // two faces whose union is the region's face (the apex lies on the edge).
  const Halfedge w = l0 == kWild ? h : t;
  return cot_sign(pos_[m_.tail(w)], pos_[m_.tip(w)], pos_[m_.tip(m_.next(w))]) == Sign::negative;
}

// The quad is strictly convex, so both new faces turn as the old ones do,
// seen from a point off the plane (exact signs).
bool Regions::flip_keeps_region(Edge e) const {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3& a = pos_[m_.tail(h)];
  const Vec3& b = pos_[m_.tip(h)];
  const Vec3& c = pos_[m_.tip(m_.next(h))];
  const Vec3& d = pos_[m_.tip(m_.next(t))];
  const PlaneTurn turn(a, b, c);
  return turn.same(b, a, d) && turn.same(c, d, b) && turn.same(d, c, a);
}

bool Regions::joins_region(Edge e) const {
  if (m_.is_boundary(e)) return false;
  // Both faces are untouched input faces here, so e is the input's edge e.
  if (e.idx() < fixed_.size() && fixed_[e.idx()]) return false;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3& p = pos_[m_.tail(h)];
  const Vec3& q = pos_[m_.tip(h)];
  const Vec3& u = pos_[m_.tip(m_.next(h))];
  const Vec3& v = pos_[m_.tip(m_.next(t))];
  if (orient3d(p, q, u, v) != Sign::zero) return false;
  // Collinear faces join no region: every interior edge of one is coplanar.
  if (collinear(p, q, u) || collinear(q, p, v)) return false;
  // Not folded: (p, q, u) and (q, p, v) turn the same way seen from a point
  // off their common plane.
  return PlaneTurn(p, q, u).same(q, p, v);
}

std::uint32_t Regions::resolve_region(std::uint32_t f) {
  const auto fv = m_.face_vertices(Face(f));
  if (collinear(pos_[fv[0]], pos_[fv[1]], pos_[fv[2]])) return label_[f] = kWild;
  const std::uint32_t id = next_label_++;
  label_[f] = id;
  stack_.assign(1, f);
  while (!stack_.empty()) {
    const Face g(stack_.back());
    stack_.pop_back();
    Halfedge h = m_.halfedge(g);
    for (int k = 0; k < 3; ++k, h = m_.next(h)) {
      const Halfedge t = HalfedgeMesh::twin(h);
      if (m_.is_boundary(t)) continue;
      const std::uint32_t n = m_.face(t).idx();
      if (label_[n] != kUnknown || !joins_region(HalfedgeMesh::edge(h))) continue;
      label_[n] = id;
      stack_.push_back(n);
    }
  }
  return id;
}

}  // namespace delmesh::detail
