#include "support/mesh_checks.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/validate.h"
#include "support/fixtures.h"

namespace delmesh::test {

void expect_position_count_errors(const IndexedMesh& indexed,
                                  const std::function<void(HalfedgeMesh&, Positions&)>& run) {
  const std::size_t n = indexed.positions.size();
  ASSERT_GT(n, 1u);
  for (const std::size_t count : {n - 1, n + 1}) {
    MeshWithPositions b = build(indexed);
    b.positions.raw().resize(count, Vec3(0.25, 0.5, 0.75));
    const std::string expected = std::to_string(count) + " positions for " + std::to_string(n) +
                                 " vertices";
    try {
      run(b.mesh, b.positions);
      ADD_FAILURE() << "no InputError for " << count << " positions, " << n << " vertices";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.size() >= expected.size() &&
                  what.compare(what.size() - expected.size(), expected.size(), expected) == 0)
          << what;
    }
  }
}
namespace {

mpq_class sq_len(const Vec3& a, const Vec3& b) {
  mpq_class s = 0;
  for (int i = 0; i < 3; ++i) {
    const mpq_class d = mpq_class(a[i]) - mpq_class(b[i]);
    s += d * d;
  }
  return s;
}

// For the corner opposite side c in a triangle with squared sides A, B
// (adjacent) and C (opposite): numerator of cot = A + B - C, and
// 16 area^2 = 4AB - (A + B - C)^2.
struct Corner {
  mpq_class num;    // A + B - C, same sign as cot
  mpq_class area2;  // 16 area^2 >= 0
};
Corner corner(const Vec3& apex, const Vec3& p, const Vec3& q) {
  const mpq_class a = sq_len(apex, p), b = sq_len(apex, q), c = sq_len(p, q);
  Corner k{a + b - c, 0};
  k.area2 = 4 * a * b - k.num * k.num;
  return k;
}

}  // namespace

int independent_delaunay_sign(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3 &p = pos[m.tail(h)], &q = pos[m.tip(h)];
  if (m.is_boundary(e)) {
    const Halfedge in = m.is_boundary(h) ? t : h;
    return sgn(corner(pos[m.tip(m.next(in))], p, q).num);
  }
  const Corner c1 = corner(pos[m.tip(m.next(h))], p, q);
  const Corner c2 = corner(pos[m.tip(m.next(t))], p, q);
  // cot1 + cot2 = num1 / sqrt(area2_1) + num2 / sqrt(area2_2) (times 2).
  const int s1 = sgn(c1.num), s2 = sgn(c2.num);
  const bool z1 = sgn(c1.area2) == 0, z2 = sgn(c2.area2) == 0;
  if (z1 && z2) return (s1 < 0 && s2 < 0) ? -1 : ((s1 > 0 && s2 > 0) ? 1 : 0);
  const int t1 = z2 ? 0 : s1;  // sign of num1 * sqrt(area2_2)
  const int t2 = z1 ? 0 : s2;
  if (t1 >= 0 && t2 >= 0) return (t1 > 0 || t2 > 0) ? 1 : 0;
  if (t1 <= 0 && t2 <= 0) return (t1 < 0 || t2 < 0) ? -1 : 0;
  const mpq_class diff = c1.num * c1.num * c2.area2 - c2.num * c2.num * c1.area2;
  return t1 > 0 ? sgn(diff) : -sgn(diff);
}

IndependentCheck independent_check(const HalfedgeMesh& m, const Positions& pos) {
  IndependentCheck r;
  for (std::size_t i = 0; i < m.num_edges(); ++i) {
    const Edge e(static_cast<std::uint32_t>(i));
    if (independent_delaunay_sign(m, pos, e) >= 0) continue;
    if (m.is_boundary(e)) {
      ++r.obtuse_boundary;
    } else {
      ++r.nld_interior;
    }
  }
  return r;
}

NldClassification classify_nld_edges(const HalfedgeMesh& m, const Positions& pos) {
  // Edges and faces as unordered vertex sets, from the triangle list only.
  using Pair = std::pair<std::uint32_t, std::uint32_t>;
  using Triple = std::array<std::uint32_t, 3>;
  auto pair_of = [](std::uint32_t a, std::uint32_t b) {
    return Pair(std::min(a, b), std::max(a, b));
  };
  auto triple_of = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    Triple t{a, b, c};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::set<Pair> edges;
  std::set<Triple> faces;
  for (const Triangle& t : m.triangles()) {
    for (int k = 0; k < 3; ++k) edges.insert(pair_of(t[k], t[(k + 1) % 3]));
    faces.insert(triple_of(t[0], t[1], t[2]));
  }
  NldClassification r;
  for (std::size_t i = 0; i < m.num_edges(); ++i) {
    const Edge e(static_cast<std::uint32_t>(i));
    if (m.is_boundary(e) || independent_delaunay_sign(m, pos, e) >= 0) continue;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const std::uint32_t p = m.tail(h).idx(), q = m.tip(h).idx();
    const std::uint32_t u = m.tip(m.next(h)).idx(), v = m.tip(m.next(t)).idx();
    if (!edges.contains(pair_of(u, v))) {
      ++r.swappable;
      continue;
    }
    const int exposed = 2 + static_cast<int>(faces.contains(triple_of(u, v, p))) +
                        static_cast<int>(faces.contains(triple_of(u, v, q)));
    (exposed == 2 ? r.exposed2 : exposed == 3 ? r.exposed3 : r.exposed4) += 1;
  }
  return r;
}

Topology topology(const HalfedgeMesh& m) {
  Topology t;
  std::size_t used = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    used += !m.is_isolated(Vertex(static_cast<std::uint32_t>(v)));
  t.euler = static_cast<long long>(used) - static_cast<long long>(m.num_edges()) +
            static_cast<long long>(m.num_faces());
  // Components by union-find over faces sharing an edge.
  std::vector<std::size_t> parent(m.num_faces());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 0; i < m.num_edges(); ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(static_cast<std::uint32_t>(i)), 0);
    if (m.is_boundary(h) || m.is_boundary(HalfedgeMesh::twin(h))) continue;
    parent[find(m.face(h).idx())] = find(m.face(HalfedgeMesh::twin(h)).idx());
  }
  for (std::size_t f = 0; f < m.num_faces(); ++f) t.components += find(f) == f;
  std::vector<bool> seen(m.num_halfedges(), false);
  for (std::size_t i = 0; i < m.num_halfedges(); ++i) {
    const Halfedge h(static_cast<std::uint32_t>(i));
    if (!m.is_boundary(h) || seen[i]) continue;
    ++t.boundary_loops;
    Halfedge g = h;
    do {
      seen[g.idx()] = true;
      g = m.next(g);
    } while (g != h);
  }
  return t;
}

std::string validation_problems(const HalfedgeMesh& m) { return validate(m).to_string(); }

}  // namespace delmesh::test
