#include "floors.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

namespace delmesh::bench {
namespace {

bool fifo_nld(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  auto cot = [&](Halfedge g) {  // at the apex of g's face
    const Vec3& a = pos[m.tail(g)];
    const Vec3& b = pos[m.tip(g)];
    const Vec3& c = pos[m.tip(m.next(g))];
    const Vec3 u = a - c, v = b - c;
    return u.dot(v) / u.cross(v).norm();
  };
  return cot(h) + cot(t) < 0.0;
}

// Calls f on the halfedges of the four edges around e's two faces.
template <typename F>
void for_each_quad_edge(const HalfedgeMesh& mesh, Edge e, F&& f) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  f(mesh.next(h));
  f(mesh.next(mesh.next(h)));
  f(mesh.next(t));
  f(mesh.next(mesh.next(t)));
}

// The loop of fifo_flips with its test as a parameter.
template <typename Nld>
std::size_t fifo_loop(HalfedgeMesh& mesh, const Positions& positions, Nld&& nld) {
  const std::size_t n = mesh.num_edges();
  std::vector<std::uint32_t> ring;
  ring.reserve(n);
  std::vector<std::uint8_t> queued(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (mesh.is_boundary(Edge(i))) continue;
    ring.push_back(i);
    queued[i] = 1;
  }
  // A ring buffer of capacity n: each edge is in it at most once.
  std::size_t head = 0, size = ring.size(), swaps = 0;
  ring.resize(n);
  auto push = [&](Halfedge g) {
    const Edge x = HalfedgeMesh::edge(g);
    if (queued[x.idx()] || mesh.is_boundary(x)) return;
    queued[x.idx()] = 1;
    ring[(head + size++) % n] = x.idx();
  };
  while (size > 0) {
    const Edge e(ring[head]);
    head = (head + 1) % n;
    --size;
    queued[e.idx()] = 0;
    if (!nld(mesh, positions, e) || !mesh.can_flip(e)) continue;
    mesh.flip(e);
    ++swaps;
    for_each_quad_edge(mesh, e, push);
  }
  return swaps;
}

// Section 4.2.1's priority of an interior edge from its two apex cotangents:
// -cot(alpha + beta - pi), which grows with the excess over (0, pi).
double priority(double ca, double cb) {
  const double key = -(ca * cb - 1) / (ca + cb);
  return key == key ? key : -1e300;  // NaN (a degenerate face) last
}

double cot_at(const HalfedgeMesh& m, const Positions& pos, Halfedge g) {  // at g's apex
  const Vec3& c = pos[m.tip(m.next(g))];
  const Vec3 u = pos[m.tail(g)] - c, v = pos[m.tip(g)] - c;
  return u.dot(v) / u.cross(v).norm();
}

// The rounded test and priority, from one pair of cotangents: the key of an
// NLD edge, nothing for another.
std::optional<double> rounded_key(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const double ca = cot_at(m, pos, h), cb = cot_at(m, pos, HalfedgeMesh::twin(h));
  if (!(ca + cb < 0.0)) return std::nullopt;
  return priority(ca, cb);
}

std::optional<double> exact_key(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  if (delaunay_edge_sign(m, pos, e) != Sign::negative) return std::nullopt;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  return priority(cot_at(m, pos, h), cot_at(m, pos, HalfedgeMesh::twin(h)));
}

// The loop of priority_flips with its test (giving an NLD edge's key) as a
// parameter. The first NLD edges are sorted once into a run; edges queued
// later go to a binary heap; each pop takes the larger front. A stamp per
// edge marks entries left stale by a neighbouring flip.
template <typename Key>
std::size_t priority_loop(HalfedgeMesh& mesh, const Positions& positions, Key&& key_of) {
  struct Entry {
    double key;
    std::uint32_t edge, stamp;
    bool operator<(const Entry& o) const { return key < o.key; }
  };
  const std::size_t n = mesh.num_edges();
  std::vector<std::uint32_t> stamp(n, 0);
  std::vector<Entry> run, heap;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (mesh.is_boundary(Edge(i))) continue;
    if (const std::optional<double> k = key_of(mesh, positions, Edge(i))) run.push_back({*k, i, 0});
  }
  std::sort(run.begin(), run.end(), [](const Entry& a, const Entry& b) { return b < a; });
  std::size_t head = 0, swaps = 0;
  auto requeue = [&](Halfedge g) {
    const Edge x = HalfedgeMesh::edge(g);
    if (mesh.is_boundary(x)) return;
    const std::uint32_t s = ++stamp[x.idx()];
    if (const std::optional<double> k = key_of(mesh, positions, x)) {
      heap.push_back({*k, x.idx(), s});
      std::push_heap(heap.begin(), heap.end());
    }
  };
  while (head < run.size() || !heap.empty()) {
    Entry top;
    if (head < run.size() && (heap.empty() || !(run[head] < heap.front()))) {
      top = run[head++];
    } else {
      std::pop_heap(heap.begin(), heap.end());
      top = heap.back();
      heap.pop_back();
    }
    const Edge e(top.edge);
    if (top.stamp != stamp[e.idx()] || !mesh.can_flip(e)) continue;
    mesh.flip(e);
    ++stamp[e.idx()];
    ++swaps;
    for_each_quad_edge(mesh, e, requeue);
  }
  return swaps;
}

}  // namespace

std::size_t fifo_flips(HalfedgeMesh& mesh, const Positions& positions) {
  return fifo_loop(mesh, positions, fifo_nld);
}

std::size_t fifo_exact_flips(HalfedgeMesh& mesh, const Positions& positions) {
  return fifo_loop(mesh, positions, [](const HalfedgeMesh& m, const Positions& pos, Edge e) {
    return delaunay_edge_sign(m, pos, e) == Sign::negative;
  });
}

std::size_t priority_flips(HalfedgeMesh& mesh, const Positions& positions) {
  return priority_loop(mesh, positions, rounded_key);
}

std::size_t priority_exact_flips(HalfedgeMesh& mesh, const Positions& positions) {
  return priority_loop(mesh, positions, exact_key);
}

}  // namespace delmesh::bench
