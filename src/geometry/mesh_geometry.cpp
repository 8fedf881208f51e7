#include "delmesh/geometry/mesh_geometry.h"

#include <cmath>
#include <numbers>

namespace delmesh {
namespace {

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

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

bool is_locally_delaunay(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  const Vec3& p = pos[mesh.tail(h)];
  const Vec3& q = pos[mesh.tip(h)];
  if (mesh.is_boundary(h)) return cot_sign(p, q, pos[mesh.tip(mesh.next(t))]) != Sign::negative;
  if (mesh.is_boundary(t)) return cot_sign(p, q, pos[mesh.tip(mesh.next(h))]) != Sign::negative;
  return delaunay_sign(p, q, pos[mesh.tip(mesh.next(h))], pos[mesh.tip(mesh.next(t))]) !=
         Sign::negative;
}

double face_area(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  const auto v = mesh.face_vertices(f);
  return 0.5 * (pos[v[1]] - pos[v[0]]).cross(pos[v[2]] - pos[v[0]]).norm();
}

double surface_area(const HalfedgeMesh& mesh, const Positions& pos) {
  // Pairwise-free Kahan-style compensation keeps the sum stable on 10^6 faces.
  double sum = 0.0, comp = 0.0;
  for (std::size_t i = 0; i < mesh.num_faces(); ++i) {
    const double y = face_area(mesh, pos, Face(static_cast<std::uint32_t>(i))) - comp;
    const double t = sum + y;
    comp = (t - sum) - y;
    sum = t;
  }
  return sum;
}

Vec3 face_normal(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  const auto v = mesh.face_vertices(f);
  const Vec3 n = (pos[v[1]] - pos[v[0]]).cross(pos[v[2]] - pos[v[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double edge_length(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  return (pos[mesh.tip(h)] - pos[mesh.tail(h)]).norm();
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
  const Vec3 d = pos[mesh.tip(h)] - p;
  const double len2 = d.squaredNorm();
  if (!(len2 > 0)) return 0.5;
  const double len = std::sqrt(len2);
  // Unfold: each opposite vertex keeps its foot (s) on the line pq and its
  // distance (hgt) from it, on opposite sides.
  const Vec3 pu = pos[mesh.tip(mesh.next(h))] - p;
  const Vec3 pv = pos[mesh.tip(mesh.next(t))] - p;
  const double su = pu.dot(d) / len, sv = pv.dot(d) / len;
  const double hu = d.cross(pu).norm() / len, hv = d.cross(pv).norm() / len;
  if (!(hu > 0) || !(hv > 0)) return 0.5;  // a degenerate (collinear) face
  const double denom = hu + hv;
  const double tpar = (su * hv + sv * hu) / (denom * len);
  if (!(tpar > 0.0 && tpar < 1.0) || !std::isfinite(tpar)) return 0.5;
  return tpar;
}

}  // namespace delmesh
