#include "delmesh/core/halfedge_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "delmesh/core/growth.h"
#include "delmesh/core/validate.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::build;
using test::validation_problems;

std::vector<IndexedMesh> suite() {
  return {test::diamond(0.5), test::fan(6),          test::regular_tetrahedron(),
          test::spike(),      test::thin_slab(),     test::obtuse_triangle(),
          test::flat_tetrahedron(), test::cylinder_quad()};
}

TEST(HalfedgeMesh, BuildKeepsFacesAndIndices) {
  for (const auto& in : suite()) {
    auto m = build(in);
    EXPECT_EQ(validation_problems(m.mesh), "");
    ASSERT_EQ(m.mesh.num_faces(), in.triangles.size());
    ASSERT_EQ(m.mesh.num_vertices(), in.positions.size());
    for (std::size_t f = 0; f < in.triangles.size(); ++f) {
      const auto v = m.mesh.face_vertices(Face(static_cast<std::uint32_t>(f)));
      EXPECT_EQ(v[0].idx(), in.triangles[f][0]);
      EXPECT_EQ(v[1].idx(), in.triangles[f][1]);
      EXPECT_EQ(v[2].idx(), in.triangles[f][2]);
    }
  }
}

TEST(HalfedgeMesh, CountsOfTetrahedronAndFan) {
  auto tet = build(test::regular_tetrahedron());
  EXPECT_EQ(tet.mesh.num_edges(), 6u);
  for (std::uint32_t v = 0; v < 4; ++v) {
    EXPECT_EQ(tet.mesh.valence(Vertex(v)), 3u);
    EXPECT_FALSE(tet.mesh.is_boundary(Vertex(v)));
  }
  auto fan = build(test::fan(5));
  EXPECT_EQ(fan.mesh.num_edges(), 10u);
  EXPECT_EQ(fan.mesh.valence(Vertex(0)), 5u);
  EXPECT_FALSE(fan.mesh.is_boundary(Vertex(0)));
  for (std::uint32_t v = 1; v <= 5; ++v) {
    EXPECT_TRUE(fan.mesh.is_boundary(Vertex(v)));
    EXPECT_EQ(fan.mesh.valence(Vertex(v)), 3u);
  }
  EXPECT_EQ(test::topology(fan.mesh).boundary_loops, 1u);
}

TEST(HalfedgeMesh, PrevInvertsNextEverywhere) {
  for (const auto& in : suite()) {
    auto m = build(in);
    for (std::uint32_t h = 0; h < m.mesh.num_halfedges(); ++h)
      EXPECT_EQ(m.mesh.prev(m.mesh.next(Halfedge(h))), Halfedge(h));
  }
}

TEST(HalfedgeMesh, FlipDiamond) {
  auto m = build(test::diamond(0.5));
  const Edge e(0);
  // Edge 0 joins vertices 0 and 1 (the first directed halfedge of face 0).
  ASSERT_TRUE(m.mesh.find_halfedge(Vertex(0), Vertex(1)).is_valid());
  ASSERT_TRUE(m.mesh.can_flip(e));
  m.mesh.flip(e);
  EXPECT_EQ(validation_problems(m.mesh), "");
  EXPECT_FALSE(m.mesh.find_halfedge(Vertex(0), Vertex(1)).is_valid());
  EXPECT_TRUE(m.mesh.find_halfedge(Vertex(2), Vertex(3)).is_valid());
  // A quad has two diagonals: flipping again restores [0, 1].
  m.mesh.flip(e);
  EXPECT_EQ(validation_problems(m.mesh), "");
  EXPECT_TRUE(m.mesh.find_halfedge(Vertex(0), Vertex(1)).is_valid());
}

TEST(HalfedgeMesh, TetrahedronEdgesCannotFlip) {
  auto m = build(test::regular_tetrahedron());
  for (std::uint32_t e = 0; e < 6; ++e) EXPECT_FALSE(m.mesh.can_flip(Edge(e)));
  auto d = build(test::diamond());
  for (std::uint32_t e = 0; e < d.mesh.num_edges(); ++e)
    EXPECT_EQ(d.mesh.can_flip(Edge(e)), !d.mesh.is_boundary(Edge(e)));
}

TEST(HalfedgeMesh, SplitEveryEdgeKeepsInvariants) {
  for (const auto& in : suite()) {
    auto m = build(in);
    const auto topo = test::topology(m.mesh);
    const std::size_t n = m.mesh.num_edges();
    for (std::uint32_t e = 0; e < n; ++e) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(e), 0);
      const Vertex a = m.mesh.tail(h), b = m.mesh.tip(h);
      const std::size_t faces_before = m.mesh.num_faces();
      const bool boundary = m.mesh.is_boundary(Edge(e));
      const Halfedge r = m.mesh.split(Edge(e));
      ASSERT_EQ(validation_problems(m.mesh), "") << "after splitting edge " << e;
      EXPECT_EQ(r, h);
      EXPECT_EQ(m.mesh.tail(r), a);
      EXPECT_EQ(m.mesh.tip(r).idx(), m.mesh.num_vertices() - 1);
      EXPECT_TRUE(m.mesh.find_halfedge(m.mesh.tip(r), b).is_valid());
      EXPECT_EQ(m.mesh.num_faces(), faces_before + (boundary ? 1 : 2));
      EXPECT_EQ(m.mesh.is_boundary(m.mesh.tip(r)), boundary);
      EXPECT_EQ(m.mesh.valence(m.mesh.tip(r)), boundary ? 3u : 4u);
    }
    EXPECT_EQ(test::topology(m.mesh), topo);
  }
}

TEST(HalfedgeMesh, RandomFlipsAndSplitsKeepInvariants) {
  std::mt19937 rng(7);
  for (const auto& in : suite()) {
    auto m = build(in);
    const auto topo = test::topology(m.mesh);
    for (int step = 0; step < 300; ++step) {
      const Edge e(static_cast<std::uint32_t>(rng() % m.mesh.num_edges()));
      if (rng() % 3 == 0) {
        m.mesh.split(e);
      } else if (m.mesh.can_flip(e)) {
        m.mesh.flip(e);
      } else {
        continue;
      }
      ASSERT_EQ(validation_problems(m.mesh), "") << "step " << step;
    }
    EXPECT_EQ(test::topology(m.mesh), topo);
  }
}

// The faces as sorted vertex triples, each rotated to start at its smallest
// index: the surface, independent of face order.
std::vector<std::array<std::uint32_t, 3>> face_set(const HalfedgeMesh& m) {
  std::vector<std::array<std::uint32_t, 3>> out;
  for (const Triangle& t : m.triangles()) {
    std::array<std::uint32_t, 3> r{t[0], t[1], t[2]};
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(HalfedgeMesh, UnsplitUndoesEverySplit) {
  for (const auto& in : suite()) {
    auto m = build(in);
    const auto before = face_set(m.mesh);
    const std::size_t n = m.mesh.num_edges();
    for (std::uint32_t e = 0; e < n; ++e) {
      const Halfedge r = m.mesh.split(Edge(e));
      ASSERT_TRUE(m.mesh.can_unsplit(r)) << "edge " << e;
      // The split's own elements are last: nothing moves.
      const HalfedgeMesh::Moves mv = m.mesh.unsplit(r);
      ASSERT_EQ(validation_problems(m.mesh), "") << "after unsplitting edge " << e;
      EXPECT_EQ(mv.num_vertex_moves + mv.num_edge_moves + mv.num_face_moves, 0);
      EXPECT_EQ(m.mesh.num_edges(), n);
      EXPECT_EQ(face_set(m.mesh), before);
    }
  }
}

// Tags per vertex, edge and face that must follow unsplit()'s moves.
struct Tags {
  std::vector<std::uint32_t> v, e, f;
  std::uint32_t next = 0;
  void grow(const HalfedgeMesh& m) {
    while (v.size() < m.num_vertices()) v.push_back(next++);
    while (e.size() < m.num_edges()) e.push_back(next++);
    while (f.size() < m.num_faces()) f.push_back(next++);
  }
  void follow(const HalfedgeMesh& m, const HalfedgeMesh::Moves& mv) {
    apply_moves(v, mv.vertices, mv.num_vertex_moves, m.num_vertices());
    apply_moves(e, mv.edges, mv.num_edge_moves, m.num_edges());
    apply_moves(f, mv.faces, mv.num_face_moves, m.num_faces());
  }
};

// Unsplits h, checks the mesh and that the kept edge and its tail keep their
// tags (through the moves) and that no tag is lost or doubled.
void unsplit_checked(HalfedgeMesh& m, Halfedge h, Tags& tags) {
  const std::uint32_t a_tag = tags.v[m.tail(h).idx()];
  const std::uint32_t e_tag = tags.e[HalfedgeMesh::edge(h).idx()];
  std::uint32_t kept = HalfedgeMesh::edge(h).idx();
  const HalfedgeMesh::Moves mv = m.unsplit(h);
  ASSERT_EQ(validation_problems(m), "");
  tags.follow(m, mv);
  for (std::size_t i = 0; i < mv.num_edge_moves; ++i)
    if (mv.edges[i].from == kept) kept = mv.edges[i].to;  // the kept edge was last
  EXPECT_EQ(tags.e[kept], e_tag);
  const Halfedge k = HalfedgeMesh::halfedge(Edge(kept), static_cast<int>(h.idx() & 1u));
  EXPECT_EQ(tags.v[m.tail(k).idx()], a_tag);
  for (const auto* t : {&tags.v, &tags.e, &tags.f}) {
    std::vector<std::uint32_t> all(*t);
    std::sort(all.begin(), all.end());
    EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end()) << "a tag twice";
  }
}

TEST(HalfedgeMesh, UnsplitOutOfOrderMovesTheLastElements) {
  std::mt19937 rng(11);
  for (const Family family : {Family::noisy_sphere, Family::hemisphere, Family::bumpy_torus}) {
    const IndexedMesh in = generate(family, {.seed = 3, .target_faces = 600});
    auto m = build(in);
    const auto topo = test::topology(m.mesh);
    const auto before = face_set(m.mesh);
    const std::size_t nv = m.mesh.num_vertices(), ne = m.mesh.num_edges();
    Tags tags;
    tags.grow(m.mesh);
    // Splits of edges whose faces no earlier split touched, so every new
    // vertex keeps a split's star; then unsplits in random order, each
    // moving the last elements into the holes it leaves.
    std::vector<bool> touched(m.mesh.num_faces(), false);
    std::size_t made = 0;
    for (int k = 0; k < 400 && made < 40; ++k) {
      const Edge e(static_cast<std::uint32_t>(rng() % ne));
      const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
      bool free = true;
      for (const Halfedge g : {h, t})
        if (!m.mesh.is_boundary(g)) free = free && !touched[m.mesh.face(g).idx()];
      if (!free) continue;
      for (const Halfedge g : {h, t})
        if (!m.mesh.is_boundary(g)) touched[m.mesh.face(g).idx()] = true;
      m.mesh.split(e);
      touched.resize(m.mesh.num_faces(), true);
      tags.grow(m.mesh);
      ++made;
    }
    ASSERT_GE(made, 20u);
    while (m.mesh.num_vertices() > nv) {
      const Vertex v(static_cast<std::uint32_t>(nv + rng() % (m.mesh.num_vertices() - nv)));
      const Halfedge in_v = HalfedgeMesh::twin(m.mesh.halfedge(v));
      ASSERT_TRUE(m.mesh.can_unsplit(in_v)) << "vertex " << v.idx();
      unsplit_checked(m.mesh, in_v, tags);
      for (std::uint32_t i = 0; i < nv; ++i) ASSERT_EQ(tags.v[i], i) << "input vertex moved";
    }
    EXPECT_EQ(m.mesh.num_edges(), ne);
    EXPECT_EQ(test::topology(m.mesh), topo);
    EXPECT_EQ(face_set(m.mesh), before);
  }
}

TEST(HalfedgeMesh, RandomSplitsAndUnsplitsKeepInvariants) {
  std::mt19937 rng(13);
  for (const auto& in : suite()) {
    auto m = build(in);
    const auto topo = test::topology(m.mesh);
    const std::size_t nv = m.mesh.num_vertices();
    Tags tags;
    tags.grow(m.mesh);
    std::size_t unsplits = 0;
    for (int step = 0; step < 300; ++step) {
      if (rng() % 2 == 0 || m.mesh.num_vertices() == nv) {
        m.mesh.split(Edge(static_cast<std::uint32_t>(rng() % m.mesh.num_edges())));
        tags.grow(m.mesh);
        continue;
      }
      const Halfedge h(static_cast<std::uint32_t>(rng() % m.mesh.num_halfedges()));
      if (m.mesh.tip(h).idx() < nv || !m.mesh.can_unsplit(h)) continue;
      unsplit_checked(m.mesh, h, tags);
      ++unsplits;
    }
    EXPECT_GT(unsplits, 10u);
    EXPECT_EQ(test::topology(m.mesh), topo);
  }
}

TEST(HalfedgeMesh, UnsplitOnlyASplitsStar) {
  auto tet = build(test::regular_tetrahedron());
  for (std::uint32_t h = 0; h < tet.mesh.num_halfedges(); ++h)
    EXPECT_FALSE(tet.mesh.can_unsplit(Halfedge(h)));  // valence 3, no boundary
  EXPECT_FALSE(tet.mesh.can_unsplit(Halfedge()));
  auto fan5 = build(test::fan(5));
  for (std::uint32_t h = 0; h < fan5.mesh.num_halfedges(); ++h) {
    if (fan5.mesh.tip(Halfedge(h)) == Vertex(0)) {
      EXPECT_FALSE(fan5.mesh.can_unsplit(Halfedge(h)));  // valence 5
    }
  }
  // The centre of a 4-fan has a split's star: it goes, leaving two faces.
  auto fan4 = build(test::fan(4));
  const Halfedge in = HalfedgeMesh::twin(fan4.mesh.halfedge(Vertex(0)));
  ASSERT_TRUE(fan4.mesh.can_unsplit(in));
  fan4.mesh.unsplit(in);
  EXPECT_EQ(validation_problems(fan4.mesh), "");
  EXPECT_EQ(fan4.mesh.num_faces(), 2u);
  EXPECT_EQ(fan4.mesh.num_vertices(), 4u);
  // A split vertex whose two ends were joined since (a flip made [0, 1]
  // again) cannot go: the merged edge would be a second [0, 1].
  auto t = build(test::regular_tetrahedron());
  const Halfedge r = t.mesh.split(HalfedgeMesh::edge(t.mesh.find_halfedge(Vertex(0), Vertex(1))));
  ASSERT_TRUE(t.mesh.can_unsplit(r));
  Halfedge h23 = t.mesh.find_halfedge(Vertex(2), Vertex(3));
  ASSERT_TRUE(h23.is_valid());
  ASSERT_TRUE(t.mesh.can_flip(HalfedgeMesh::edge(h23)));
  t.mesh.flip(HalfedgeMesh::edge(h23));
  ASSERT_TRUE(t.mesh.find_halfedge(Vertex(0), Vertex(1)).is_valid());
  EXPECT_EQ(t.mesh.valence(t.mesh.tip(r)), 4u);
  EXPECT_FALSE(t.mesh.can_unsplit(r));
}

TEST(HalfedgeMesh, FlipUncheckedMakesADeltaComplex) {
  // Every edge of a tetrahedron joins its two apexes' edge already: flipping
  // it anyway creates a second edge between them (Definition 2 allows it).
  auto m = build(test::regular_tetrahedron());
  const Edge e(0);
  ASSERT_FALSE(m.mesh.can_flip(e));
  ASSERT_TRUE(m.mesh.can_flip_topologically(e));
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vertex c = m.mesh.tip(m.mesh.next(h));
  const Vertex d = m.mesh.tip(m.mesh.next(HalfedgeMesh::twin(h)));
  m.mesh.flip_unchecked(e);
  EXPECT_TRUE(validate(m.mesh, {.allow_delta_complex = true}).ok())
      << validate(m.mesh, {.allow_delta_complex = true}).to_string();
  const std::string strict = validation_problems(m.mesh);
  EXPECT_NE(strict.find("more than one edge"), std::string::npos) << strict;
  std::size_t cd_edges = 0;
  for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
    const Halfedge g = HalfedgeMesh::halfedge(Edge(i), 0);
    const Vertex a = m.mesh.tail(g), b = m.mesh.tip(g);
    cd_edges += (a == c && b == d) || (a == d && b == c);
  }
  EXPECT_EQ(cd_edges, 2u);
  // A boundary edge can never be flipped.
  auto fan = build(test::fan(4));
  for (std::uint32_t i = 0; i < fan.mesh.num_edges(); ++i)
    EXPECT_EQ(fan.mesh.can_flip_topologically(Edge(i)), !fan.mesh.is_boundary(Edge(i)));
}

TEST(HalfedgeMesh, IsolatedVerticesAreKept) {
  IndexedMesh in = test::regular_tetrahedron();
  in.positions.emplace_back(5, 5, 5);
  auto m = build(in);
  EXPECT_EQ(validation_problems(m.mesh), "");
  EXPECT_TRUE(m.mesh.is_isolated(Vertex(4)));
  EXPECT_EQ(m.mesh.valence(Vertex(4)), 0u);
}

// Refinement appends to every mesh array: growth by an eighth (not doubling)
// keeps the peak memory of a refinement that adds a few percent low.
TEST(Growth, ReserveMoreGrowsByAnEighth) {
  std::vector<std::uint32_t> v(80000, 0);
  v.shrink_to_fit();
  const std::size_t before = v.capacity();
  detail::reserve_more(v);
  EXPECT_GE(v.capacity(), before + 1);
  EXPECT_LE(v.capacity(), before + before / 8 + 256);
  const std::size_t grown = v.capacity();
  detail::reserve_more(v, grown - v.size());  // fits: no change
  EXPECT_EQ(v.capacity(), grown);
  detail::reserve_more(v, 3 * before);  // more than an eighth: exactly what is needed
  EXPECT_EQ(v.capacity(), v.size() + 3 * before);
  detail::grow_to(v, 10, std::uint32_t{7});  // never shrinks
  EXPECT_EQ(v.size(), 80000u);
}

}  // namespace
}  // namespace delmesh
