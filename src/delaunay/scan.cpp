#include "scan.h"

#include <algorithm>

#include "conforming.h"
#include "delmesh/geometry/predicates.h"
#include "stats/face_stats.h"

namespace delmesh::detail {
namespace {

struct alignas(64) Partial {
  std::vector<std::uint32_t> nld;
  FaceStatsAccumulator stats;
};

// Accumulates in locals and writes `out` once: the two threads' results sit
// side by side, and per-face writes to them would share a cache line.
void scan_faces(const HalfedgeMesh& m, const Positions& pos, bool check_boundary,
                std::size_t begin, std::size_t end, Partial& result) {
  Partial out;
  for (std::size_t f = begin; f < end; ++f) {
    const Halfedge hs[3] = {m.halfedge(Face(static_cast<std::uint32_t>(f))), m.next(hs[0]),
                            m.next(hs[1])};
    const Vec3* v[3] = {&pos[m.tail(hs[0])], &pos[m.tip(hs[0])], &pos[m.tip(hs[1])]};
    out.stats.add(hs[0], hs[1], hs[2], *v[0], *v[1], *v[2]);
    for (int k = 0; k < 3; ++k) {
      // hs[k] runs v[k] -> v[k+1]; the apex of this face is v[k+2].
      const Halfedge h = hs[k], t = HalfedgeMesh::twin(h);
      const bool first = (h.idx() & 1u) == 0;  // halfedge 0 of its edge
      const bool boundary = m.is_boundary(t);
      if (!first && !boundary) continue;  // decided from the other face
      const Vec3 &p = *v[k], &q = *v[(k + 1) % 3], &u = *v[(k + 2) % 3];
      bool ld = true;
      if (boundary) {
        ld = !check_boundary || cot_sign(p, q, u) != Sign::negative;
      } else {
        ld = delaunay_sign(p, q, u, pos[m.tip(m.next(t))]) != Sign::negative;
      }
      if (!ld) out.nld.push_back(HalfedgeMesh::edge(h).idx());
    }
  }
  result = std::move(out);
}

ScanResult finish(const HalfedgeMesh& m, const Positions& pos, Partial& a, const Partial* b) {
  ScanResult r;
  if (b != nullptr) {
    a.stats.merge(b->stats);
    a.nld.insert(a.nld.end(), b->nld.begin(), b->nld.end());
  }
  std::sort(a.nld.begin(), a.nld.end());  // the order of an edge-by-edge scan
  r.nld = std::move(a.nld);
  r.stats = a.stats.finish(m, pos);
  return r;
}

}  // namespace

ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, bool check_boundary,
                     const std::function<void()>& also) {
  const std::size_t nf = mesh.num_faces();
  // `also` (make_delaunay's face checks) costs about a quarter of a scan: the
  // first thread takes fewer faces then.
  const std::size_t split = also ? nf * 2 / 5 : nf / 2;
  Partial first, second;
  run_both(
      mesh.num_edges(),
      [&] {
        if (also) also();
        scan_faces(mesh, pos, check_boundary, 0, split, first);
      },
      [&] { scan_faces(mesh, pos, check_boundary, split, nf, second); });
  return finish(mesh, pos, first, &second);
}

ScanResult scan_mesh_serial(const HalfedgeMesh& mesh, const Positions& pos, bool check_boundary) {
  Partial all;
  scan_faces(mesh, pos, check_boundary, 0, mesh.num_faces(), all);
  return finish(mesh, pos, all, nullptr);
}

}  // namespace delmesh::detail
