#include "core/prefetch.h"
#include "scan.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <exception>


#include "delmesh/core/growth.h"
#include "delmesh/geometry/predicates.h"
#include "stats/face_stats.h"

namespace delmesh::detail {
namespace {

// Faces per chunk: small enough that a worker starting late only means the
// others take more chunks; large enough that the per-chunk results cost
// nothing. The chunks, and so the merged result, do not depend on the
// number of workers; they are surface_stats' too (kFaceChunk).
constexpr std::size_t kChunk = kFaceChunk;
static_assert(kChunk % 64 == 0, "a chunk's faces fill whole words of ScanResult::mixed");

// Faces ahead whose halfedges (twice this) and positions are prefetched: the
// loads of a face's corners waited on the cache (docs/design.md, "Speed").
constexpr std::size_t kScanAhead = 16;

// Faces per block whose NLD candidates are decided together, and how many
// candidates ahead their far points are prefetched (scan_faces).
constexpr std::size_t kDecideBlock = 256, kDecideAhead = 8;

// One chunk's statistics, or the exception its face check threw. Written once
// per chunk, a cache line each: per-face writes to neighbouring results
// share cache lines between workers (docs/design.md, "Speed").
struct alignas(64) ChunkResult {
  FaceStatsAccumulator stats;
  std::exception_ptr error;
};

// An edge can be NLD only beside a corner whose cosine is not certainly
// positive (cot(alpha) + cot(beta) < 0 needs a negative term; a boundary
// edge needs an obtuse corner), so the predicate runs only for edges beside
// such a corner, from that corner's face; the statistics compute the corner
// dots anyway. An edge with two such corners is decided from both faces and
// listed once by scan_mesh.
template <bool kStatistics>
void scan_faces(const HalfedgeMesh& m, const Positions& pos, const ScanOptions& opt,
                std::size_t begin, std::size_t end, ChunkResult& out,
                std::vector<std::uint64_t>& nld_bits, std::vector<std::uint64_t>& mixed_bits) {
  FaceStatsAccumulator stats;
  auto first = [&](std::size_t i) { return m.halfedge(Face(static_cast<std::uint32_t>(i))); };
  // The edges beside a corner that is not certainly acute, decided after each
  // block of faces: the point across such an edge is three dependent reads
  // away and random in the arrays, so it is prefetched a few edges ahead
  // (decided face by face, each of those reads waited on the cache).
  std::array<Halfedge, 3 * kDecideBlock> pending;
  auto decide = [&](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i + kDecideAhead < n) detail::prefetch(m, m.next(HalfedgeMesh::twin(pending[i + kDecideAhead])));
      if (i + kDecideAhead / 2 < n) {
        const Halfedge t = HalfedgeMesh::twin(pending[i + kDecideAhead / 2]);
        if (!m.is_boundary(t)) detail::prefetch(&pos[m.tip(m.next(t))]);
      }
      // h runs p -> q; the apex of its face is u.
      const Halfedge h = pending[i], t = HalfedgeMesh::twin(h);
      const Vec3 &p = pos[m.tail(h)], &q = pos[m.tip(h)], &u = pos[m.tip(m.next(h))];
      bool ld = true;
      if (m.is_boundary(t)) {
        ld = !opt.check_boundary || cot_sign(p, q, u) != Sign::negative;
      } else {
        ld = delaunay_sign(p, q, u, pos[m.tip(m.next(t))]) != Sign::negative;
      }
      if (!ld) {
        // Two workers may set bits of one word (edges of neighbouring chunks).
        const std::uint32_t e = HalfedgeMesh::edge(h).idx();
        std::atomic_ref<std::uint64_t>(nld_bits[e >> 6])
            .fetch_or(std::uint64_t{1} << (e & 63), std::memory_order_relaxed);
      }
    }
  };
  std::size_t np = 0;
  for (std::size_t f = begin; f < end; ++f) {
    // Each stage one link further, for a nearer face: its first halfedge;
    // the next one and two corners; the third corner.
    if (f + 2 * kScanAhead < end) detail::prefetch(m, first(f + 2 * kScanAhead));
    if (f + kScanAhead < end) {
      const Halfedge g = first(f + kScanAhead);
      detail::prefetch(m, m.next(g));
      detail::prefetch(&pos[m.tail(g)]);
      detail::prefetch(&pos[m.tip(g)]);
    }
    if (f + kScanAhead / 2 < end)
      detail::prefetch(&pos[m.tip(m.next(first(f + kScanAhead / 2)))]);
    const Halfedge hs[3] = {first(f), m.next(hs[0]), m.next(hs[1])};
    const Vec3* v[3] = {&pos[m.tail(hs[0])], &pos[m.tip(hs[0])], &pos[m.tip(hs[1])]};
    if (opt.part_mult != 0) {
      auto part = [&](Vertex x) { return (std::uint64_t{x.idx()} * opt.part_mult) >> 32; };
      const std::uint64_t p0 = part(m.tail(hs[0]));
      if (part(m.tip(hs[0])) != p0 || part(m.tip(hs[1])) != p0)
        mixed_bits[f >> 6] |= std::uint64_t{1} << (f & 63);  // the word is this chunk's
    }
    unsigned mask;
    if constexpr (kStatistics) {
      mask = stats.add(hs[0], hs[1], hs[2], *v[0], *v[1], *v[2]);
    } else {
      mask = FaceStatsAccumulator::classify(*v[0], *v[1], *v[2]);
    }
    const unsigned acute = mask & FaceStatsAccumulator::kAcuteCorners;
    if (acute != 0b111u) {
      // Degenerate faces have a corner that is not certainly acute too.
      if (opt.check_face)
        opt.check_face(Face(static_cast<std::uint32_t>(f)),
                       (mask & FaceStatsAccumulator::kSurelyProper) != 0);
      for (int k = 0; k < 3; ++k)
        if (((acute >> k) & 1u) == 0) pending[np++] = hs[k];
    }
    if ((f - begin) % kDecideBlock == kDecideBlock - 1) {
      decide(np);
      np = 0;
    }
  }
  decide(np);
  out.stats = stats;
}

}  // namespace

ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options) {
  const std::size_t nf = mesh.num_faces();
  const std::size_t num_chunks = (nf + kChunk - 1) / kChunk;
  std::vector<ChunkResult> chunks(num_chunks);
  // A bit per edge, set by whichever face decides it NLD: the edges come out
  // by increasing index (the order of an edge-by-edge scan), each once, and
  // the workers need no lists of their own to sort and merge (docs/design.md,
  // "Speed").
  std::vector<std::uint64_t> bits((mesh.num_edges() + 63) / 64, 0);
  // A bit per face, not a list: most faces can be mixed (8 bytes each with
  // the list's growth, at make's peak).
  std::vector<std::uint64_t> mixed(options.part_mult != 0 ? (nf + 63) / 64 : 0, 0);
  auto scan_chunk = [&](std::size_t c) {
    try {
      const std::size_t begin = c * kChunk, end = std::min(nf, (c + 1) * kChunk);
      if (options.statistics) {
        scan_faces<true>(mesh, pos, options, begin, end, chunks[c], bits, mixed);
      } else {
        scan_faces<false>(mesh, pos, options, begin, end, chunks[c], bits, mixed);
      }
    } catch (...) {
      chunks[c].error = std::current_exception();
    }
  };
  if (options.workers != nullptr && mesh.num_edges() >= kScanParallelMinEdges) {
    options.workers->for_each(num_chunks, scan_chunk);
  } else {
    for (std::size_t c = 0; c < num_chunks; ++c) scan_chunk(c);
  }
  // Merged in face order, whichever worker took a chunk: the same result on
  // every run, and the lowest refused face is the one reported.
  FaceStatsAccumulator stats;
  for (const ChunkResult& c : chunks) {
    if (c.error) std::rethrow_exception(c.error);
    stats.merge(c.stats);
  }
  std::size_t count = 0;
  for (const std::uint64_t b : bits) count += static_cast<std::size_t>(std::popcount(b));
  std::vector<std::uint32_t> nld;
  reserve_huge(nld, count);
  for (std::size_t w = 0; w < bits.size(); ++w)
    for (std::uint64_t b = bits[w]; b != 0; b &= b - 1)
      nld.push_back(static_cast<std::uint32_t>(64 * w + std::countr_zero(b)));
  return {std::move(nld), options.statistics ? stats.finish(mesh, pos) : SurfaceStats{},
          std::move(mixed)};
}

}  // namespace delmesh::detail
