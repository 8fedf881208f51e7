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
//
// An edge can be NLD only beside a corner whose cosine is not certainly
// positive (cot(alpha) + cot(beta) < 0 needs a negative term; a boundary
// edge needs an obtuse corner), so the predicate runs only for edges beside
// such a corner, from that corner's face; the statistics compute the corner
// dots anyway. An edge with two such corners is decided from both faces and
// listed once by `finish`.
void scan_faces(const HalfedgeMesh& m, const Positions& pos, const ScanOptions& opt,
                std::size_t begin, std::size_t end, Partial& result) {
  Partial out;
  for (std::size_t f = begin; f < end; ++f) {
    const Halfedge hs[3] = {m.halfedge(Face(static_cast<std::uint32_t>(f))), m.next(hs[0]),
                            m.next(hs[1])};
    const Vec3* v[3] = {&pos[m.tail(hs[0])], &pos[m.tip(hs[0])], &pos[m.tip(hs[1])]};
    const unsigned acute = out.stats.add(hs[0], hs[1], hs[2], *v[0], *v[1], *v[2]);
    if (acute == 0b111u) continue;
    // Degenerate faces have a corner that is not certainly acute too.
    if (opt.check_face) opt.check_face(Face(static_cast<std::uint32_t>(f)));
    for (int k = 0; k < 3; ++k) {
      if ((acute >> k) & 1u) continue;
      // hs[k] runs v[k] -> v[k+1]; the apex of this face is v[k+2].
      const Halfedge h = hs[k], t = HalfedgeMesh::twin(h);
      const Vec3 &p = *v[k], &q = *v[(k + 1) % 3], &u = *v[(k + 2) % 3];
      bool ld = true;
      if (m.is_boundary(t)) {
        ld = !opt.check_boundary || cot_sign(p, q, u) != Sign::negative;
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
  a.nld.erase(std::unique(a.nld.begin(), a.nld.end()), a.nld.end());
  r.nld = std::move(a.nld);
  r.stats = a.stats.finish(m, pos);
  return r;
}

}  // namespace

ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options) {
  const std::size_t nf = mesh.num_faces();
  Partial first, second;
  run_both(
      mesh.num_edges(), [&] { scan_faces(mesh, pos, options, 0, nf / 2, first); },
      [&] { scan_faces(mesh, pos, options, nf / 2, nf, second); });
  return finish(mesh, pos, first, &second);
}

}  // namespace delmesh::detail
