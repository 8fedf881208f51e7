// Properness (Section 3.3): three scans over faces, vertices and edges.

#include "delmesh/intrinsic/proper.h"

#include <algorithm>

namespace delmesh {

ProperReport check_proper(const IntrinsicTriangulation& tri) {
  const HalfedgeMesh& m = tri.mesh;
  ProperReport r;

  for (std::uint32_t i = 0; i < m.num_faces(); ++i) {
    const auto v = m.face_vertices(Face(i));
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) r.repeated_vertex_triangles.push_back(v);
  }

  for (std::uint32_t i = 0; i < m.num_vertices(); ++i) {
    const Vertex v(i);
    if (m.is_isolated(v) || m.is_boundary(v)) continue;
    if (m.valence(v) < 3) r.low_valence_vertices.push_back(v);
  }

  std::vector<std::pair<Vertex, Vertex>> pairs;
  pairs.reserve(m.num_edges());
  for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0);
    const Vertex a = m.tail(h), b = m.tip(h);
    if (a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t i = 0; i < pairs.size();) {
    std::size_t j = i + 1;
    while (j < pairs.size() && pairs[j] == pairs[i]) ++j;
    if (j - i > 1) r.multi_edges.push_back(pairs[i]);
    i = j;
  }

  for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
    const Edge e(i);
    if (!m.is_boundary(e) && intrinsic_delaunay_sign(tri, e) == Sign::zero) {
      r.ties.push_back(e);
    }
  }
  return r;
}

}  // namespace delmesh
