// Seams (edges where corner values or materials differ on the two sides),
// wedges (the runs of corners between seams at a vertex) and the texture
// kinks the geometry-preserving mode fixes besides the seams.

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "attributes/wedges.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/core/errors.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {
namespace attributes {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

bool same_value(const CornerAttribute& a, std::uint32_t i, std::uint32_t j) {
  if (i == j) return true;
  const std::size_t w = a.width();
  for (std::size_t c = 0; c < w; ++c)
    if (a.values[i * w + c] != a.values[j * w + c]) return false;
  return true;
}

// The attribute's value (channel c) at tail(h) on face(h).
double value_at(const HalfedgeMesh& mesh, const VertexAttribute& a, Halfedge h, std::size_t c) {
  return a.values[mesh.tail(h).idx() * a.width() + c];
}
double value_at(const HalfedgeMesh& mesh, const CornerAttribute& a, Halfedge h, std::size_t c) {
  const std::uint32_t entry = a.corners[mesh.face(h).idx()][corner_of(mesh, h)];
  return a.values[entry * a.width() + c];
}

// Whether attribute `a` is affine over the quad of h = [p, q] with faces
// (p, q, u) and (q, p, w), from the barycentric coordinates of w in (p, q, u).
template <class Attribute>
bool affine_across(const HalfedgeMesh& mesh, const Attribute& a, Halfedge h,
                   const std::array<double, 3>& lambda) {
  const Halfedge t = HalfedgeMesh::twin(h);
  const std::array<Halfedge, 3> corners{h, mesh.next(h), mesh.next(mesh.next(h))};
  const Halfedge w = mesh.next(mesh.next(t));
  for (std::size_t c = 0; c < a.width(); ++c) {
    double predicted = 0, scale = std::abs(value_at(mesh, a, w, c));
    for (int k = 0; k < 3; ++k) {
      const double x = value_at(mesh, a, corners[k], c);
      predicted += lambda[k] * x;
      scale = std::max(scale, std::abs(x));
    }
    if (!(std::abs(predicted - value_at(mesh, a, w, c)) <= 1e-12 * (1 + scale))) return false;
  }
  return true;
}

}  // namespace

void check_attribute_sizes(const HalfedgeMesh& mesh, const MeshAttributes& attributes) {
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  for (const VertexAttribute& a : attributes.vertex) {
    if (a.width() == 0) throw InputError(fmt::format("vertex attribute '{}' has no channel", a.name));
    if (a.values.size() != nv * a.width())
      throw InputError(fmt::format("vertex attribute '{}': {} values for {} vertices of {} channels",
                                   a.name, a.values.size(), nv, a.width()));
  }
  for (const CornerAttribute& a : attributes.corner) {
    if (a.width() == 0) throw InputError(fmt::format("corner attribute '{}' has no channel", a.name));
    if (a.values.size() % a.width() != 0)
      throw InputError(fmt::format("corner attribute '{}': {} values is not a multiple of {} channels",
                                   a.name, a.values.size(), a.width()));
    if (a.corners.size() != nf)
      throw InputError(fmt::format("corner attribute '{}': corners of {} faces for {} faces", a.name,
                                   a.corners.size(), nf));
    const std::size_t entries = a.entries();
    for (std::size_t f = 0; f < nf; ++f)
      for (const std::uint32_t e : a.corners[f])
        if (e >= entries)
          throw InputError(fmt::format("corner attribute '{}': face {} uses entry {} of {}", a.name,
                                       f, e, entries));
  }
  const auto& fm = attributes.face_material;
  if (!fm.empty()) {
    if (fm.size() != nf)
      throw InputError(fmt::format("materials of {} faces for {} faces", fm.size(), nf));
    for (std::size_t f = 0; f < nf; ++f)
      if (fm[f] != kNoMaterial && fm[f] >= attributes.materials.size())
        throw InputError(fmt::format("face {} uses material {} of {}", f, fm[f],
                                     attributes.materials.size()));
  }
}

std::vector<bool> seam_flags(const HalfedgeMesh& mesh, const MeshAttributes& attributes) {
  check_attribute_sizes(mesh, attributes);
  std::vector<bool> seam(mesh.num_edges(), false);
  if (attributes.corner.empty() && attributes.face_material.empty()) return seam;
  for (std::uint32_t e = 0; e < mesh.num_edges(); ++e) {
    const Halfedge h0 = HalfedgeMesh::halfedge(Edge(e)), h1 = HalfedgeMesh::twin(h0);
    if (mesh.is_boundary(h0) || mesh.is_boundary(h1)) continue;
    const Face f0 = mesh.face(h0), f1 = mesh.face(h1);
    bool s = !attributes.face_material.empty() &&
             attributes.face_material[f0.idx()] != attributes.face_material[f1.idx()];
    // tail(h0) is tail(next(h1)) and tip(h0) is tail(h1).
    const int a0 = corner_of(mesh, h0), b0 = corner_of(mesh, mesh.next(h0));
    const int b1 = corner_of(mesh, h1), a1 = corner_of(mesh, mesh.next(h1));
    for (std::size_t k = 0; !s && k < attributes.corner.size(); ++k) {
      const CornerAttribute& a = attributes.corner[k];
      const auto& c0 = a.corners[f0.idx()];
      const auto& c1 = a.corners[f1.idx()];
      s = !same_value(a, c0[a0], c1[a1]) || !same_value(a, c0[b0], c1[b1]);
    }
    seam[e] = s;
  }
  return seam;
}

Wedges find_wedges(const HalfedgeMesh& mesh, const std::vector<bool>& seam) {
  Wedges w;
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  // A vertex on no seam has one wedge: its corners are found face by face,
  // which reads the mesh in order; only seam vertices are walked around.
  std::vector<bool> on_seam(nv, false);
  for (std::uint32_t e = 0; e < seam.size(); ++e) {
    if (!seam[e]) continue;
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e));
    on_seam[mesh.tail(h).idx()] = on_seam[mesh.tip(h).idx()] = true;
  }
  w.begin.assign(nv + 1, 0);
  w.of_corner.assign(3 * nf, kNone);
  w.start.reserve(nv + nv / 8);
  w.first_face.reserve(nv + nv / 8);
  auto open = [&](Halfedge start) {
    w.start.push_back(start);
    w.first_face.emplace_back();
    return static_cast<std::uint32_t>(w.start.size() - 1);
  };
  for (std::uint32_t vi = 0; vi < nv; ++vi) {
    w.begin[vi] = static_cast<std::uint32_t>(w.start.size());
    const Halfedge h0 = mesh.halfedge(Vertex(vi));
    if (!h0.is_valid()) continue;
    if (!on_seam[vi]) {
      open(mesh.is_boundary(h0) ? h0 : Halfedge());
      continue;
    }
    Halfedge start = h0;
    if (!mesh.is_boundary(h0)) {
      start = Halfedge();
      Halfedge g = h0;
      do {
        if (seam[HalfedgeMesh::edge(g).idx()]) {
          start = g;
          break;
        }
        g = mesh.rotate_cw(g);
      } while (g != h0);
    }
    const Halfedge first = start.is_valid() ? start : h0;
    std::uint32_t wedge = open(start);
    for (Halfedge g = first;;) {
      const Halfedge in = HalfedgeMesh::twin(g);
      const Face f = mesh.face(in);
      const Halfedge out = mesh.next(in);  // rotate_cw(g): leaves the vertex in f
      if (!w.first_face[wedge].is_valid()) w.first_face[wedge] = f;
      w.of_corner[corner_id(f, corner_of(mesh, out))] = wedge;
      g = out;
      if (g == first || mesh.is_boundary(HalfedgeMesh::twin(g))) break;
      if (seam[HalfedgeMesh::edge(g).idx()]) wedge = open(g);
    }
  }
  w.begin[nv] = static_cast<std::uint32_t>(w.start.size());
  for (std::uint32_t fi = 0; fi < nf; ++fi) {
    const auto fv = mesh.face_vertices(Face(fi));
    for (int c = 0; c < 3; ++c) {
      if (on_seam[fv[c].idx()]) continue;
      const std::uint32_t wedge = w.begin[fv[c].idx()];
      w.of_corner[corner_id(Face(fi), c)] = wedge;
      if (!w.first_face[wedge].is_valid()) w.first_face[wedge] = Face(fi);
    }
  }
  return w;
}

std::vector<Edge> texture_kinks(const HalfedgeMesh& mesh, const Positions& pos,
                                const MeshAttributes& attributes, const std::vector<bool>& seam) {
  std::vector<Edge> kinks;
  const auto is_uv = [](const auto& a) { return a.kind == AttributeKind::texcoord; };
  if (std::none_of(attributes.vertex.begin(), attributes.vertex.end(), is_uv) &&
      std::none_of(attributes.corner.begin(), attributes.corner.end(), is_uv))
    return kinks;
  for (std::uint32_t e = 0; e < mesh.num_edges(); ++e) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e)), t = HalfedgeMesh::twin(h);
    if (seam[e] || mesh.is_boundary(h) || mesh.is_boundary(t)) continue;
    const Vec3& p = pos[mesh.tail(h)];
    const Vec3& q = pos[mesh.tip(h)];
    const Vec3& u = pos[mesh.tip(mesh.next(h))];
    const Vec3& w = pos[mesh.tip(mesh.next(t))];
    // The preserving runner's planar-flip rule: coplanar and not folded.
    if (orient3d(p, q, u, w) != Sign::zero) continue;
    const Vec3 r = p + (q - p).cross(u - p);
    const Sign s = orient3d(p, q, u, r);
    if (s == Sign::zero || orient3d(q, p, w, r) != s) continue;
    const Vec3 n = (q - p).cross(u - p);
    const double n2 = n.squaredNorm();
    const std::array<double, 3> lambda{n.dot((q - w).cross(u - w)) / n2,
                                       n.dot((u - w).cross(p - w)) / n2,
                                       n.dot((p - w).cross(q - w)) / n2};
    bool kink = false;
    for (const VertexAttribute& a : attributes.vertex)
      kink = kink || (is_uv(a) && !affine_across(mesh, a, h, lambda));
    for (const CornerAttribute& a : attributes.corner)
      kink = kink || (is_uv(a) && !affine_across(mesh, a, h, lambda));
    if (kink) kinks.emplace_back(e);
  }
  return kinks;
}

}  // namespace attributes

std::vector<Edge> seam_edges(const HalfedgeMesh& mesh, const MeshAttributes& attributes) {
  const std::vector<bool> seam = attributes::seam_flags(mesh, attributes);
  std::vector<Edge> out;
  for (std::uint32_t e = 0; e < seam.size(); ++e)
    if (seam[e]) out.emplace_back(e);
  return out;
}

}  // namespace delmesh
