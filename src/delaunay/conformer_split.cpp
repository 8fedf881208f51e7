// The geometry-preserving runner's splits: a constraint edge that is not
// locally Delaunay is split on itself, at the lens rule's point (lens_rule.h)
// or the shell rule's; a blocked planar edge where the diagonals cross.
// split_at is the one place a vertex is added.

#include <algorithm>
#include <cmath>

#include "core/prefetch.h"
#include "conformer.h"
#include "geometry/power_scale.h"

namespace delmesh::detail {

void Conformer::split_at(Edge e, const Vec3& x) {
  const Halfedge h0 = HalfedgeMesh::halfedge(e, 0), h1 = HalfedgeMesh::twin(h0);
  const Vertex a = m_.tail(h0), b = m_.tip(h0);
  if (!may_grow(m_, 1) || !splittable(m_, pos_, e, x, rep_)) return;  // the run stops
  const bool side0 = !m_.is_boundary(h0), side1 = !m_.is_boundary(h1);
  const Vertex c = side0 ? m_.tip(m_.next(h0)) : Vertex();
  const std::uint32_t l0 = side0 ? label(h0) : kWild, l1 = side1 ? label(h1) : kWild;
  const std::uint32_t seg = constraints_.of(e);
  record_input_edges(a);
  record_input_edges(b);
  mark_lost_edge(a);
  mark_lost_edge(b);
  if (side0) record_input_edges(c);
  if (side1) record_input_edges(m_.tip(m_.next(h1)));
  const Vertex mid = m_.tip(split_edge(m_, pos_, e, x));
  if (prov_) {  // with the ends of the input (or constraint) edge e is a piece of
    const Segment s = seg == kNone ? Segment{} : constraints_.segments()[seg];
    prov_->on_split(m_, pos_, h0, {s.a, s.b});
  }
  ++ops_;
  grow();
  // The halves keep the segment and the faces their regions; every edge
  // whose opposite angles changed is considered.
  around_.clear();
  for_each_outgoing(m_, mid, [&](Halfedge g) {
    const Edge ge = HalfedgeMesh::edge(g);
    const Vertex tip = m_.tip(g);
    constraints_.set(ge, (tip == a || tip == b) ? seg : kNone);
    if (!m_.is_boundary(g)) {
      const auto fv = m_.face_vertices(m_.face(g));
      const bool has_c = side0 && (fv[0] == c || fv[1] == c || fv[2] == c);
      regions_.set(m_.face(g).idx(), has_c ? l0 : l1);
      around_.push_back(HalfedgeMesh::edge(m_.next(g)).idx());
    }
    around_.push_back(ge.idx());
  });
  for (std::uint32_t x2 : around_) changed(Edge(x2));
  for (std::uint32_t x2 : around_) consider(Edge(x2));
}

// A planar edge whose flip is blocked (its opposing edge exists: only in
// self-touching input): split where the diagonals cross, inside the region.
void Conformer::split_planar(Edge e) {
  const double tpar = unfolded_crossing_parameter(m_, pos_, e);
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vec3 x = pos_[m_.tail(h)] + tpar * (pos_[m_.tip(h)] - pos_[m_.tail(h)]);
  ++rep_.split_points.crossing;
  ++rep_.refined.exposed2;
  split_at(e, x);
}

bool Conformer::split(Edge e, bool may_force) {
  const RefinementCounts refined = rep_.refined;
  const SplitPointCounts points = rep_.split_points;
  bool made = true;
  if (m_.is_boundary(e)) {
    ++rep_.refined.boundary;
    made = split_constraint(e, may_force);
  } else if (planar_flip(e)) {
    split_planar(e);
  } else {
    ++rep_.refined.feature;
    made = split_constraint(e, may_force);
  }
  if (!made || stuck_ || grown_) {  // deferred, not representable or no room: not counted
    rep_.refined = refined;
    rep_.split_points = points;
  }
  return made;
}

Neighbour Conformer::neighbour_info(Halfedge side) const {
  const Halfedge out = HalfedgeMesh::twin(side);
  if (m_.is_boundary(out)) return {check_boundary(), 0.0};  // a right angle is the limit
  // An edge inside a region would be flipped rather than split, but a flip
  // changes the triangles of the region and with them the apexes of other
  // constraint edges: keeping it Delaunay too measured far better
  // (docs/design.md).
  const Vec3& o = pos_[m_.tip(m_.next(out))];
  const Vec3 e0 = rel(m_.tail(out), o), e1 = rel(m_.tip(out), o);
  const double cr = e0.cross(e1).norm();
  if (!(cr > 0)) return {};
  return {true, e0.dot(e1) / cr};
}

// The face of halfedge h (on [p, q] or [q, p]) in coordinates along [p, q]
// (origin p, direction u).
SideGeom Conformer::side_geom(Halfedge h, Vertex pv, const Vec3& p, const Vec3& u) const {
  SideGeom sd;
  if (m_.is_boundary(h)) return sd;
  const Halfedge a = m_.next(h), b = m_.next(a);
  const Vec3 w = rel(m_.tip(a), p);
  sd.present = true;
  sd.ax = w.dot(u);
  sd.ay = (w - sd.ax * u).norm();
  const bool a_at_p = m_.tip(a) == pv || m_.tail(a) == pv;
  sd.at_p = neighbour_info(a_at_p ? a : b);
  sd.at_q = neighbour_info(a_at_p ? b : a);
  return sd;
}

// The lens rule's AcrossFace for face fh of [pv, qv]: the face across its
// side at pv (at_p) or at qv, in that side's frame.
SideGeom Conformer::across_face(Halfedge fh, Vertex pv, Vertex qv, bool at_p) const {
  const Halfedge na = m_.next(fh), nb = m_.next(na);
  const bool na_at_p = m_.tip(na) == pv || m_.tail(na) == pv;
  const Halfedge side = (na_at_p == at_p) ? na : nb;
  const Vertex corner = at_p ? pv : qv;
  const Halfedge out = HalfedgeMesh::twin(side);
  if (m_.is_boundary(out)) return {};
  const Vertex cv = m_.tail(out) == corner ? m_.tip(out) : m_.tail(out);
  const Vec3& c = pos_[corner];
  return side_geom(out, corner, c, rel(cv, c) / rel(cv, c).norm());
}

// Subedge e of segment s, `len` long in the current frame, as the lens
// rule sees it.
LensProblem Conformer::lens_problem(Edge e, const Segment& s, double len, bool may_force) const {
  const Halfedge h0 = HalfedgeMesh::halfedge(e, 0), h1 = HalfedgeMesh::twin(h0);
  const Vertex pv = m_.tail(h0), qv = m_.tip(h0);
  const Vec3& p = pos_[pv];
  LensProblem pr;
  pr.len = len;
  const Vec3 u = rel(qv, p) / len;
  pr.faces = {side_geom(h0, pv, p, u), side_geom(h1, pv, p, u)};
  pr.p_end = pv == s.a || pv == s.b;
  pr.q_end = qv == s.a || qv == s.b;
  pr.rp = std::ldexp(pv == s.a ? s.ra : s.rb, -frame_);
  pr.rq = std::ldexp(qv == s.a ? s.ra : s.rb, -frame_);
  pr.may_force = may_force;
  pr.boundary_constraint = check_boundary();
  return pr;
}

bool Conformer::split_constraint(Edge e, bool may_force) {
  // The faces across the four other sides (side_geom, neighbour_info) are
  // scattered in the arrays: their links are asked for first, so that the
  // cache misses overlap rather than follow one another.
  for (const Halfedge g : {HalfedgeMesh::halfedge(e, 0), HalfedgeMesh::halfedge(e, 1)}) {
    if (m_.is_boundary(g)) continue;
    const Halfedge a = m_.next(g), b = m_.next(a);
    detail::prefetch(m_, m_.next(HalfedgeMesh::twin(a)));
    detail::prefetch(m_, m_.next(HalfedgeMesh::twin(b)));
  }
  const Segment s = constraints_.segment_of(e);
  const Halfedge h0 = HalfedgeMesh::halfedge(e, 0), h1 = HalfedgeMesh::twin(h0);
  const Vertex pv = m_.tail(h0), qv = m_.tip(h0);
  const Vec3& p = pos_[pv];
  const Vec3& q = pos_[qv];
  // The split's unit: the largest of the differences to q and to the apexes
  // in [1/2, 1) (rel()); every length below is in it, and a split point is
  // a fraction of [p, q], which does not depend on it.
  {
    const Vec3 pq = q - p;
    double big = pq.cwiseAbs().maxCoeff();
    for (const Halfedge g : {h0, h1}) {
      if (m_.is_boundary(g)) continue;
      big = std::max(big, (pos_[m_.tip(m_.next(g))] - p).cwiseAbs().maxCoeff());
    }
    set_frame(scale_exponent({big}));
  }
  const double len = rel(qv, p).norm();
  auto at = [&](double dist) { return Vec3(p + (dist / len) * (q - p)); };
  // Split at x, meant to be `dist` from p. The termination argument is for
  // exact points; where x is rounded by more than len / 1024 (a subedge a few
  // grid steps long, e.g. near subnormals) the rule's bounds no longer hold
  // for it and splits can cascade (docs/design.md), so the run stops there:
  // split_not_representable.
  auto split_to = [&](const Vec3& x, double dist) {
    const Vec3 want = (dist / len) * rel(qv, p), got = scaled(x - p, -frame_);
    if (!((got - want).norm() <= len / 1024)) {
      not_representable(m_, e, UnsplittableReason::rule_rounded, rep_);
      return;
    }
    split_at(e, x);
  };

  if (opt_.split_rule == SplitRule::shell) {
    const ShellChoice c = shell_rule_point(len, pv == s.a || pv == s.b, qv == s.a || qv == s.b);
    ++(c.midpoint ? rep_.split_points.midpoint : rep_.split_points.shell);
    split_to(c.midpoint ? Vec3(0.5 * (p + q)) : at(c.x), c.x);
    return true;
  }
  const SplitChoice c =
      choose_split_point(lens_problem(e, s, len, may_force), [&](int face, bool at_p) {
        return across_face(face == 0 ? h0 : h1, pv, qv, at_p);
      });
  switch (c.kind) {
    case SplitChoice::Kind::deferred:
      return false;
    case SplitChoice::Kind::lens:
      ++(c.on_shell ? rep_.split_points.lens_shell : rep_.split_points.lens_free);
      break;
    case SplitChoice::Kind::shell:
      ++rep_.split_points.shell;
      break;
  }
  split_to(at(c.x), c.x);
  return true;
}

}  // namespace delmesh::detail
