// intrinsic_floor/NAME and intrinsic_delaunay/NAME: the library's intrinsic
// Delaunay triangulation (default options) against the floor any intrinsic
// flip routine with the same contract has to pay: from a const mesh and its
// positions, copy the connectivity, take one rounded length per edge, then
// Lawson flips from a first-in-first-out queue of all interior edges with a
// rounded cotangent test, no exact fallback, no input-edge bookkeeping, no
// final scan. The floor is no Delaunay tool (rounding decides its ties either
// way and nothing checks what it leaves); it shows how fast the work can be
// (docs/benchmarks.md, "Intrinsic Delaunay against its floor").

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks.h"
#include "cases.h"
#include "delmesh/core/attributes.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"

namespace delmesh::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The result of the floor: what intrinsic_delaunay returns, minus the marks.
struct FloorResult {
  HalfedgeMesh mesh;
  std::vector<double> len;
  std::size_t flips = 0;
};

// Corner opposite the shared side, squared lengths: z the shared side, x and
// y the other two. cot = d / sqrt(q), d = x + y - z, q = 4xy - d^2.
bool floor_nld(double z, double x1, double y1, double x2, double y2) {
  const double d1 = x1 + y1 - z, d2 = x2 + y2 - z;
  if (d1 >= 0 && d2 >= 0) return false;  // both angles at most 90 degrees
  return d1 * std::sqrt(4 * x2 * y2 - d2 * d2) + d2 * std::sqrt(4 * x1 * y1 - d1 * d1) < 0;
}

// Length of the new diagonal [c, d] of the quad a b c d (e = [a, b]), the two
// triangles laid out in the plane on either side of the x axis.
double floor_flipped_length(double ab, double bc, double ca, double ad, double db) {
  const double inv = 0.5 / ab, ab2 = ab * ab;
  const double cx = (ab2 + ca * ca - bc * bc) * inv, dx = (ab2 + ad * ad - db * db) * inv;
  const double cy = std::sqrt(std::max(0.0, ca * ca - cx * cx));
  const double dy = std::sqrt(std::max(0.0, ad * ad - dx * dx));
  return std::sqrt((cx - dx) * (cx - dx) + (cy + dy) * (cy + dy));
}

// Not inlined, so that callgrind can count it alone (--toggle-collect).
[[gnu::noinline]] FloorResult floor_flips(const HalfedgeMesh& input, const Positions& pos) {
  FloorResult r{input, {}, 0};
  HalfedgeMesh& m = r.mesh;
  const std::uint32_t n = static_cast<std::uint32_t>(m.num_edges());
  std::vector<double>& len = r.len;
  len.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i));
    len[i] = (pos[m.tip(h)] - pos[m.tail(h)]).norm();
  }
  // A ring buffer of capacity n: each edge is in it at most once.
  std::vector<std::uint32_t> ring(n);
  std::vector<std::uint8_t> queued(n, 0);
  std::uint32_t head = 0, size = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (m.is_boundary(Edge(i))) continue;
    ring[size++] = i;
    queued[i] = 1;
  }
  auto push = [&](Halfedge g) {
    const Edge x = HalfedgeMesh::edge(g);
    if (queued[x.idx()] || m.is_boundary(x)) return;
    queued[x.idx()] = 1;
    std::uint32_t slot = head + size++;
    if (slot >= n) slot -= n;
    ring[slot] = x.idx();
  };
  while (size > 0) {
    const Edge e(ring[head]);
    if (++head == n) head = 0;
    --size;
    queued[e.idx()] = 0;
    const Halfedge h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
    const Halfedge h1 = m.next(h), h2 = m.next(h1), t1 = m.next(t), t2 = m.next(t1);
    const double ab = len[e.idx()], bc = len[HalfedgeMesh::edge(h1).idx()],
                 ca = len[HalfedgeMesh::edge(h2).idx()], ad = len[HalfedgeMesh::edge(t1).idx()],
                 db = len[HalfedgeMesh::edge(t2).idx()];
    if (!floor_nld(ab * ab, bc * bc, ca * ca, ad * ad, db * db)) continue;
    if (m.face(h) == m.face(t)) continue;  // self-folded: no flip
    m.flip_unchecked(e);
    len[e.idx()] = floor_flipped_length(ab, bc, ca, ad, db);
    ++r.flips;
    push(t2);  // the new faces' order, as the library's
    push(h1);
    push(h2);
    push(t1);
  }
  return r;
}

void set_counters(benchmark::State& state, const LoadedMesh& m, std::size_t flips) {
  state.counters["edges"] = static_cast<double>(m.mesh.num_edges());
  state.counters["faces"] = static_cast<double>(m.mesh.num_faces());
  state.counters["flips"] = static_cast<double>(flips);
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(m.mesh.num_edges()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}

// Both time the call alone: the result is destroyed after the clock stops.
void bm_intrinsic_floor(benchmark::State& state, const MeshCase& c) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  std::size_t flips = 0;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    FloorResult r = floor_flips(m->mesh, m->positions);
    state.SetIterationTime(seconds_since(t0));
    benchmark::DoNotOptimize(r.len.data());
    flips = r.flips;
  }
  set_counters(state, *m, flips);
}

void bm_intrinsic_delaunay(benchmark::State& state, const MeshCase& c) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  std::size_t flips = 0;
  bool converged = false;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    IntrinsicReport r = intrinsic_delaunay(m->mesh, m->positions);
    state.SetIterationTime(seconds_since(t0));
    benchmark::DoNotOptimize(r.triangulation.lengths.raw().data());
    flips = r.flips;  // and r goes before the next call, as the floor's result
    converged = r.converged();
  }
  set_counters(state, *m, flips);
  state.counters["converged"] = converged ? 1 : 0;
}

}  // namespace

/// Registers intrinsic_floor/NAME and intrinsic_delaunay/NAME for every case,
/// side by side.
void register_intrinsic_floor(const std::vector<MeshCase>& cases) {
  for (const MeshCase& c : cases) {
    benchmark::RegisterBenchmark(("intrinsic_floor/" + c.name).c_str(), bm_intrinsic_floor, c)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("intrinsic_delaunay/" + c.name).c_str(), bm_intrinsic_delaunay,
                                 c)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace delmesh::bench
