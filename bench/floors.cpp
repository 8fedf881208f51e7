#include "floors.h"

#include <cstdint>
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
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    push(mesh.next(h));
    push(mesh.next(mesh.next(h)));
    push(mesh.next(t));
    push(mesh.next(mesh.next(t)));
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

}  // namespace delmesh::bench
