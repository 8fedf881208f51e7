#include "delmesh/geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "delmesh/core/errors.h"
#include "geometry/compensated_sum.h"
#include "geometry/power_scale.h"

namespace delmesh {
namespace {

double angle_between(const Vec3& a, const Vec3& b) {
  const double sq = a.cross(b).squaredNorm(), d = a.dot(b);
  if (sq > 1e-290 && sq < 1e290 && std::abs(d) < 1e290) return std::atan2(std::sqrt(sq), d);
  // Sides beyond about 1e145 or below 1e-145, or nearly parallel: each side
  // scaled on its own (angles do not depend on lengths), so that neither a
  // ratio of sides beyond 1e150 nor a square of the cross product loses the
  // angle to under- or overflow.
  if (!(a.cwiseAbs().maxCoeff() > 0) || !(b.cwiseAbs().maxCoeff() > 0)) return 0.0;  // atan2(0, 0)
  const Vec3 u = detail::unit_scaled(a), v = detail::unit_scaled(b);
  return std::atan2(detail::robust_norm(u.cross(v)), u.dot(v));
}

}  // namespace

void validate_position_count(const HalfedgeMesh& mesh, const Positions& pos) {
  if (pos.size() != mesh.num_vertices())
    throw InputError(fmt::format("{} positions for {} vertices", pos.size(), mesh.num_vertices()));
}

void validate_positions(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_position_count(mesh, pos);
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (!pos.raw()[i].allFinite())
      throw InputError(fmt::format("vertex {} (counting from 0) has a non-finite coordinate", i));
}

void validate_face(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  const auto v = mesh.face_vertices(f);
  const Vec3 &a = pos[v[0]], &b = pos[v[1]], &c = pos[v[2]];
  const bool coincident = a == b || b == c || a == c;
  if (!coincident && !collinear(a, b, c)) return;
  throw InputError(fmt::format(
      "face {} (vertices {}, {}, {}; counting from 0) is degenerate (zero area): {}", f.idx(),
      v[0].idx(), v[1].idx(), v[2].idx(),
      coincident ? "two of its vertices have the same position" : "its vertices lie on one line"));
}

void validate_input(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_positions(mesh, pos);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    validate_face(mesh, pos, Face(static_cast<std::uint32_t>(f)));
}

double opposite_angle(const HalfedgeMesh& mesh, const Positions& pos, Halfedge h) {
  DELMESH_ASSERT(!mesh.is_boundary(h));
  const Vec3& c = pos[mesh.tip(mesh.next(h))];
  return angle_between(pos[mesh.tail(h)] - c, pos[mesh.tip(h)] - c);
}

double delaunay_excess(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  if (mesh.is_boundary(h)) return opposite_angle(mesh, pos, t) - std::numbers::pi / 2;
  if (mesh.is_boundary(t)) return opposite_angle(mesh, pos, h) - std::numbers::pi / 2;
  return opposite_angle(mesh, pos, h) + opposite_angle(mesh, pos, t) - std::numbers::pi;
}

Sign delaunay_edge_sign(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  const Vec3& p = pos[mesh.tail(h)];
  const Vec3& q = pos[mesh.tip(h)];
  if (mesh.is_boundary(h)) return cot_sign(p, q, pos[mesh.tip(mesh.next(t))]);
  if (mesh.is_boundary(t)) return cot_sign(p, q, pos[mesh.tip(mesh.next(h))]);
  return delaunay_sign(p, q, pos[mesh.tip(mesh.next(h))], pos[mesh.tip(mesh.next(t))]);
}

bool is_locally_delaunay(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  return delaunay_edge_sign(mesh, pos, e) != Sign::negative;
}

namespace {

// (b - a) x (c - a) / s^2 with s the largest |coordinate| of the two sides,
// so that no product overflows or underflows; s = 0 for coincident points.
Vec3 scaled_cross(const Vec3& a, const Vec3& b, const Vec3& c, double& s) {
  const Vec3 u = b - a, v = c - a;
  s = std::max(u.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff());
  if (!(s > 0)) return Vec3::Zero();
  return (u / s).cross(v / s);
}

}  // namespace

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double sq = (b - a).cross(c - a).squaredNorm();
  if (sq > 1e-290 && sq < 1e290) return 0.5 * std::sqrt(sq);  // the common case
  double s = 0;
  const Vec3 n = scaled_cross(a, b, c, s);
  return 0.5 * detail::robust_norm(n) * s * s;  // n is tiny on slivers
}

double face_area(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  const auto v = mesh.face_vertices(f);
  return triangle_area(pos[v[0]], pos[v[1]], pos[v[2]]);
}

double surface_area(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_position_count(mesh, pos);
  // Compensated, so that the sum stays stable on 10^6 faces.
  detail::CompensatedSum sum;
  for (std::size_t i = 0; i < mesh.num_faces(); ++i)
    sum.add(face_area(mesh, pos, Face(static_cast<std::uint32_t>(i))));
  return sum.sum;
}

Vec3 face_normal(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  const auto v = mesh.face_vertices(f);
  double s = 0;
  const Vec3 n = scaled_cross(pos[v[0]], pos[v[1]], pos[v[2]], s);
  const double len = detail::robust_norm(n);
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double edge_length(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vec3 d = pos[mesh.tip(h)] - pos[mesh.tail(h)];
  return detail::robust_norm(d);
}

Halfedge split_edge(HalfedgeMesh& mesh, Positions& pos, Edge e, const Vec3& point) {
  DELMESH_ASSERT(pos.size() == mesh.num_vertices());
  pos.push_back(point);
  return mesh.split(e);
}

double unfolded_crossing_parameter(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  DELMESH_ASSERT(!mesh.is_boundary(h) && !mesh.is_boundary(t));
  const Vec3& p = pos[mesh.tail(h)];
  Vec3 d = pos[mesh.tip(h)] - p;
  Vec3 pu = pos[mesh.tip(mesh.next(h))] - p;
  Vec3 pv = pos[mesh.tip(mesh.next(t))] - p;
  // The parameter is scale-free: in units where the largest difference is in
  // [1/2, 1) (exact), so that the products below do not underflow on a
  // quad a few ulps wide, nor overflow on a huge one.
  const int k = detail::scale_exponent(
      {d.x(), d.y(), d.z(), pu.x(), pu.y(), pu.z(), pv.x(), pv.y(), pv.z()});
  for (Vec3* w : {&d, &pu, &pv}) *w = detail::scaled(*w, -k);
  const double len2 = d.squaredNorm();
  if (!(len2 > 0)) return 0.5;
  const double len = std::sqrt(len2);
  // Unfold: each opposite vertex keeps its foot (s) on the line pq and its
  // distance (hgt) from it, on opposite sides.
  const double su = pu.dot(d) / len, sv = pv.dot(d) / len;
  const double hu = d.cross(pu).norm() / len, hv = d.cross(pv).norm() / len;
  if (!(hu > 0) || !(hv > 0)) return 0.5;  // a degenerate (collinear) face
  const double denom = hu + hv;
  const double tpar = (su * hv + sv * hu) / (denom * len);
  if (!(tpar > 0.0 && tpar < 1.0) || !std::isfinite(tpar)) return 0.5;
  return tpar;
}

}  // namespace delmesh
