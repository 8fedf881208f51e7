// Lawson flips on edge lengths. The flip decision is exact with respect to the
// metric of the input positions wherever the input triangulation still stands:
// an edge whose two triangles are made of input edges is decided by the
// extrinsic predicate on the positions (the intrinsic cot formula on exact
// squared lengths is the same real number as dot / |cross| on the positions).
// Elsewhere it is the exact predicate on the stored doubles,
// delaunay_sign_from_lengths (geometry/predicates.h); new lengths are rounded.

#include "delmesh/intrinsic/intrinsic_delaunay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "geometry/power_scale.h"

namespace delmesh {
namespace {

// The lengths of one triangle seen from one of its halfedges h: l0 = |h|,
// l1 = |next(h)|, l2 = |next(next(h))|. The corner opposite h is between the
// sides l1 and l2.
struct Corner {
  double l0, l1, l2;
};
Corner corner(const HalfedgeMesh& m, const EdgeData<double>& len, Halfedge h) {
  const Halfedge h1 = m.next(h);
  const Halfedge h2 = m.next(h1);
  return {len[HalfedgeMesh::edge(h)], len[HalfedgeMesh::edge(h1)], len[HalfedgeMesh::edge(h2)]};
}

// Area from three side lengths, Kahan's arrangement of Heron's formula
// (stable for needle-like triangles); 0 if the sides violate the triangle
// inequality.
// The sides are scaled to at most 1 first (exactly, by a power of two), so
// that the product of four sums neither overflows nor underflows.
double heron(double a, double b, double c) {
  const int e = detail::scale_exponent({a, b, c});
  a = std::ldexp(a, -e);
  b = std::ldexp(b, -e);
  c = std::ldexp(c, -e);
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0 ? std::ldexp(0.25 * std::sqrt(p), 2 * e) : 0.0;
}

// Length of the edge [c, d] that replaces interior edge e = [a, b], from the
// two triangles (a, b, c) and (b, a, d) unfolded into the plane with a at the
// origin and b on the positive x axis, c above and d below.
double flipped_length(const HalfedgeMesh& m, const EdgeData<double>& len, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);  // a -> b
  const Halfedge t = HalfedgeMesh::twin(h);         // b -> a
  double lab = len[e];
  double lbc = len[HalfedgeMesh::edge(m.next(h))];
  double lca = len[HalfedgeMesh::edge(m.next(m.next(h)))];
  double lad = len[HalfedgeMesh::edge(m.next(t))];
  double ldb = len[HalfedgeMesh::edge(m.next(m.next(t)))];
  // In units of 2^s, the quad's largest side in [1/2, 1): the squares below
  // stay in range for lengths near 1e200 or 1e-200 (exact scaling).
  const int s = detail::scale_exponent({lab, lbc, lca, lad, ldb});
  for (double* l : {&lab, &lbc, &lca, &lad, &ldb}) *l = std::ldexp(*l, -s);
  const double cx = (lab * lab + lca * lca - lbc * lbc) / (2 * lab);
  const double cy = 2 * heron(lab, lbc, lca) / lab;
  const double dx = (lab * lab + lad * lad - ldb * ldb) / (2 * lab);
  const double dy = -2 * heron(lab, lad, ldb) / lab;
  return std::ldexp(std::hypot(cx - dx, cy - dy), s);
}

// The predicate of intrinsic_delaunay_sign(tri, e) for an interior edge, the
// quad's halfedges gathered once: h = a -> b in (a, b, c), t = b -> a in
// (b, a, d). If all five edges are input edges, both triangles have exactly the
// metric of the positions, and the extrinsic predicate decides on them.
Sign quad_sign(const IntrinsicTriangulation& tri, Edge e) {
  const HalfedgeMesh& m = tri.mesh;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge h1 = m.next(h), h2 = m.next(h1);
  const Halfedge t = HalfedgeMesh::twin(h);
  const Halfedge t1 = m.next(t), t2 = m.next(t1);
  const Edge e1 = HalfedgeMesh::edge(h1), e2 = HalfedgeMesh::edge(h2);
  const Edge f1 = HalfedgeMesh::edge(t1), f2 = HalfedgeMesh::edge(t2);
  const EdgeData<char>& input = tri.is_input_edge;
  if (input.size() != 0 && input[e] && input[e1] && input[e2] && input[f1] && input[f2]) {
    const Positions& pos = tri.positions;
    return delaunay_sign(pos[m.tip(h2)], pos[m.tip(h)], pos[m.tip(h1)], pos[m.tip(t1)]);
  }
  const EdgeData<double>& len = tri.lengths;
  return delaunay_sign_from_lengths(len[e], len[e1], len[e2], len[f1], len[f2]);
}

}  // namespace

EdgeData<double> edge_lengths(const HalfedgeMesh& mesh, const Positions& positions) {
  validate_position_count(mesh, positions);
  EdgeData<double> len(mesh.num_edges());
  for (std::uint32_t i = 0; i < mesh.num_edges(); ++i) {
    len[Edge(i)] = edge_length(mesh, positions, Edge(i));
  }
  return len;
}

Sign intrinsic_delaunay_sign(const HalfedgeMesh& mesh, const EdgeData<double>& lengths, Edge e) {
  if (mesh.is_boundary(e)) return Sign::positive;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Corner c1 = corner(mesh, lengths, h), c2 = corner(mesh, lengths, HalfedgeMesh::twin(h));
  return delaunay_sign_from_lengths(c1.l0, c1.l1, c1.l2, c2.l1, c2.l2);
}

Sign intrinsic_delaunay_sign(const IntrinsicTriangulation& tri, Edge e) {
  // An input quad is decided on the positions, not on the rounded square roots
  // stored as lengths: an exact cocircular tie of the input stays a tie.
  if (tri.mesh.is_boundary(e)) return Sign::positive;
  return quad_sign(tri, e);
}

namespace {

// The sizes the flip loop relies on, checked at the API edge like the
// position count of the (mesh, positions) overload.
void validate_triangulation(const IntrinsicTriangulation& tri) {
  const HalfedgeMesh& m = tri.mesh;
  if (tri.lengths.size() != m.num_edges())
    throw InputError(fmt::format("{} lengths for {} edges", tri.lengths.size(), m.num_edges()));
  if (tri.positions.size() != 0) validate_position_count(m, tri.positions);
  if (tri.is_input_edge.size() == 0) return;
  if (tri.is_input_edge.size() != m.num_edges())
    throw InputError(fmt::format("{} input-edge marks for {} edges", tri.is_input_edge.size(),
                                 m.num_edges()));
  if (tri.positions.size() == 0)
    throw InputError("input-edge marks without positions");
}

// The flip loop, on a triangulation the report takes over (moved, not copied).
IntrinsicReport lawson_flips(IntrinsicTriangulation input, const IntrinsicOptions& options) {
  IntrinsicReport report;
  report.triangulation = std::move(input);
  IntrinsicTriangulation& tri = report.triangulation;
  HalfedgeMesh& m = tri.mesh;
  EdgeData<double>& len = tri.lengths;
  DELMESH_ASSERT(len.size() == m.num_edges());
  DELMESH_ASSERT(tri.is_input_edge.size() == 0 || (tri.is_input_edge.size() == m.num_edges() &&
                                                   tri.positions.size() == m.num_vertices()));
  const std::size_t max_flips =
      options.max_flips > 0 ? options.max_flips : 1'000'000 + 100 * m.num_edges();

  // FIFO of edges to test; an edge is queued at most once at a time.
  std::deque<Edge> queue;
  std::vector<char> queued(m.num_edges(), 0);
  for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
    if (!m.is_boundary(Edge(i))) {
      queue.push_back(Edge(i));
      queued[i] = 1;
    }
  }
  while (!queue.empty()) {
    const Edge e = queue.front();
    queue.pop_front();
    queued[e.idx()] = 0;
    if (intrinsic_delaunay_sign(tri, e) != Sign::negative) continue;
    // A self-folded edge (both sides in one face) cannot be flipped; it is
    // Delaunay anyway in exact arithmetic (its opposite angles are two
    // corners of one triangle), so this needs rounded or degenerate lengths.
    if (!m.can_flip_topologically(e)) {
      ++report.unflippable;
      continue;
    }
    if (report.flips >= max_flips) {
      report.status = IntrinsicStatus::max_flips_reached;
      break;
    }
    const double new_length = flipped_length(m, len, e);
    if (!(new_length > 0.0) || !std::isfinite(new_length)) {  // degenerate input
      ++report.unflippable;
      continue;
    }
    m.flip_unchecked(e);
    len[e] = new_length;
    // The new edge is known by its rounded length only.
    if (tri.is_input_edge.size() != 0) tri.is_input_edge[e] = 0;
    ++report.flips;
    // The four sides of the quad may have lost their Delaunay property.
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    const Halfedge t = HalfedgeMesh::twin(h);
    for (const Halfedge s : {m.next(h), m.next(m.next(h)), m.next(t), m.next(m.next(t))}) {
      const Edge se = HalfedgeMesh::edge(s);
      if (!queued[se.idx()] && !m.is_boundary(se)) {
        queue.push_back(se);
        queued[se.idx()] = 1;
      }
    }
  }

  for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
    const Edge e(i);
    if (m.is_boundary(e)) continue;
    const Sign s = intrinsic_delaunay_sign(tri, e);
    if (s == Sign::negative) ++report.nld_edges_remaining;
    if (s == Sign::zero) ++report.ties;
  }
  // "converged" only when the scan agrees: the queue can empty with an edge
  // left NLD by rounding, which the fuzz target found (docs/design.md).
  if (report.status == IntrinsicStatus::converged && report.nld_edges_remaining > 0)
    report.status = IntrinsicStatus::nld_edges_remain;
  return report;
}

}  // namespace

IntrinsicReport intrinsic_delaunay(const HalfedgeMesh& mesh, const Positions& positions,
                                   const IntrinsicOptions& options) {
  validate_position_count(mesh, positions);
  return lawson_flips(IntrinsicTriangulation{mesh, edge_lengths(mesh, positions), positions,
                                             EdgeData<char>(mesh.num_edges(), 1)},
                      options);
}

IntrinsicReport intrinsic_delaunay(const IntrinsicTriangulation& input,
                                   const IntrinsicOptions& options) {
  validate_triangulation(input);
  return lawson_flips(input, options);
}

double intrinsic_face_area(const IntrinsicTriangulation& tri, Face f) {
  const Corner c = corner(tri.mesh, tri.lengths, tri.mesh.halfedge(f));
  return heron(c.l0, c.l1, c.l2);
}

double intrinsic_surface_area(const IntrinsicTriangulation& tri) {
  double sum = 0.0;
  for (std::uint32_t i = 0; i < tri.mesh.num_faces(); ++i) sum += intrinsic_face_area(tri, Face(i));
  return sum;
}

const char* to_string(IntrinsicStatus status) {
  switch (status) {
    case IntrinsicStatus::converged:
      return "converged";
    case IntrinsicStatus::max_flips_reached:
      return "max_flips_reached";
    case IntrinsicStatus::nld_edges_remain:
      return "nld_edges_remain";
  }
  return "unknown";
}

}  // namespace delmesh
