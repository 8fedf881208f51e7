// Faces of zero area (repair): after welding, the corners of such a face are
// three distinct points on one line (or, with welding off, two coincide).
// The middle one lies on the long side; flipping that side with the face
// beyond splits the neighbour at the middle point into two proper triangles
// that cover exactly what it covered, and the degenerate face is gone: the
// surface is unchanged. On the boundary, or where the flip is not possible,
// the face is removed (it covers nothing).

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/predicates.h"
#include "repair/soup.h"

namespace delmesh::repair_detail {
namespace {

// The corner of three distinct collinear points that lies between the others:
// on the axis of largest extent their coordinates are distinct.
int middle_corner(const std::array<Vec3, 3>& p) {
  int axis = 0;
  double extent = -1;
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min({p[0][i], p[1][i], p[2][i]});
    const double hi = std::max({p[0][i], p[1][i], p[2][i]});
    if (hi - lo > extent) {
      extent = hi - lo;
      axis = i;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double x = p[k][axis], y = p[(k + 1) % 3][axis], z = p[(k + 2) % 3][axis];
    if ((y < x && x < z) || (z < x && x < y)) return k;
  }
  return 0;  // not reached for distinct collinear points
}

}  // namespace

bool remove_zero_area_faces(Soup& s, Log& log) {
  const auto corners_of = [&](const std::array<Vertex, 3>& v) {
    return std::array<Vec3, 3>{s.positions[v[0].idx()], s.positions[v[1].idx()], s.positions[v[2].idx()]};
  };
  std::vector<std::uint32_t> todo;
  for (std::uint32_t f = 0; f < s.tris.size(); ++f) {
    const Triangle& t = s.tris[f];
    if (collinear(s.positions[t[0]], s.positions[t[1]], s.positions[t[2]])) todo.push_back(f);
  }
  if (todo.empty()) return false;
  HalfedgeMesh m = HalfedgeMesh::from_triangles(s.positions.size(), s.tris);
  const auto degenerate = [&](Face f) {
    const auto p = corners_of(m.face_vertices(f));
    return collinear(p[0], p[1], p[2]);
  };
  std::vector<bool> gone(s.tris.size(), false);
  const auto remove = [&](std::uint32_t f) {
    gone[f] = true;
    log.report.zero_area_faces.push_back(log.face(s, f));
  };
  // A face whose neighbour is degenerate too waits until that one is done;
  // a round without progress removes what is left.
  for (bool progress = true; progress && !todo.empty();) {
    progress = false;
    std::vector<std::uint32_t> later;
    for (const std::uint32_t fi : todo) {
      const Face f(fi);
      if (gone[fi] || !degenerate(f)) continue;
      const auto v = m.face_vertices(f);
      const auto p = corners_of(v);
      if (p[0] == p[1] || p[1] == p[2] || p[2] == p[0]) {
        remove(fi);
        progress = true;
        continue;
      }
      const int k = middle_corner(p);
      Halfedge h = m.halfedge(f);
      while (m.tail(h) != v[(k + 1) % 3]) h = m.next(h);  // the long side
      const Halfedge t = HalfedgeMesh::twin(h);
      if (m.is_boundary(t) || gone[m.face(t).idx()] || !m.can_flip(HalfedgeMesh::edge(h))) {
        remove(fi);
        progress = true;
        continue;
      }
      const Face g = m.face(t);
      if (degenerate(g)) {
        later.push_back(fi);
        continue;
      }
      // The corners' origins: the middle point's from f, the rest from g.
      const std::uint32_t mid_origin = s.corner[fi][corner_index(s.tris[fi], v[k].idx())];
      const Triangle g_tri = s.tris[g.idx()];
      const auto g_corner = s.corner[g.idx()];
      const bool g_flipped = s.flipped[g.idx()];
      const std::uint32_t g_source = s.source[g.idx()];
      log.report.zero_area_faces.push_back(log.face(s, fi));
      m.flip(HalfedgeMesh::edge(h));
      for (const Face x : {f, g}) {
        const auto w = m.face_vertices(x);
        for (int c = 0; c < 3; ++c) {
          s.tris[x.idx()][c] = w[c].idx();
          s.corner[x.idx()][c] =
              w[c] == v[k] ? mid_origin : g_corner[corner_index(g_tri, w[c].idx())];
        }
        s.flipped[x.idx()] = g_flipped;
        s.source[x.idx()] = g_source;
      }
      progress = true;
    }
    todo = std::move(later);
  }
  for (const std::uint32_t fi : todo)
    if (!gone[fi]) remove(fi);
  if (std::find(gone.begin(), gone.end(), true) == gone.end()) return false;
  std::size_t out = 0;
  for (std::size_t f = 0; f < s.tris.size(); ++f) {
    if (gone[f]) continue;
    s.tris[out] = s.tris[f];
    s.corner[out] = s.corner[f];
    s.flipped[out] = s.flipped[f];
    s.source[out] = s.source[f];
    ++out;
  }
  s.tris.resize(out);
  s.corner.resize(out);
  s.flipped.resize(out);
  s.source.resize(out);
  return true;
}

}  // namespace delmesh::repair_detail
