// check_proper(): each criterion of Section 3.3 on meshes built to violate it,
// an independent recount of every reported element, and proper meshes.

#include "delmesh/intrinsic/proper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "delmesh/generate/generate.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

using test::build;

ProperReport idt_proper(const IndexedMesh& indexed, IntrinsicReport* out = nullptr) {
  const auto in = build(indexed);
  IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
  EXPECT_TRUE(r.converged());
  ProperReport p = check_proper(r.triangulation);
  if (out != nullptr) *out = std::move(r);
  return p;
}

// Recounts the three criteria by brute force from the face list and checks
// that the report lists exactly those elements.
void expect_report_is_exact(const IntrinsicTriangulation& tri, const ProperReport& p) {
  const HalfedgeMesh& m = tri.mesh;
  std::size_t repeated = 0;
  for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
    const auto v = m.face_vertices(Face(f));
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) ++repeated;
  }
  EXPECT_EQ(p.repeated_vertex_triangles.size(), repeated);
  for (const auto& t : p.repeated_vertex_triangles) {
    EXPECT_TRUE(t[0] == t[1] || t[1] == t[2] || t[2] == t[0]);
  }
  // Valence from edge ends (a loop counts twice).
  std::vector<std::size_t> valence(m.num_vertices(), 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> joined;
  for (std::uint32_t e = 0; e < m.num_edges(); ++e) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e), 0);
    const auto a = m.tail(h).idx(), b = m.tip(h).idx();
    ++valence[a];
    ++valence[b];
    if (a != b) ++joined[{std::min(a, b), std::max(a, b)}];
  }
  std::vector<Vertex> low;
  for (std::uint32_t v = 0; v < m.num_vertices(); ++v) {
    if (!m.is_boundary(Vertex(v)) && valence[v] > 0 && valence[v] < 3) low.push_back(Vertex(v));
  }
  EXPECT_EQ(p.low_valence_vertices, low);
  std::vector<std::pair<Vertex, Vertex>> multi;
  for (const auto& [ab, n] : joined) {
    if (n > 1) multi.emplace_back(Vertex(ab.first), Vertex(ab.second));
  }
  EXPECT_EQ(p.multi_edges, multi);
}

TEST(Proper, FineIcosphereIsProper) {
  IntrinsicReport r;
  const ProperReport p =
      idt_proper(generate(Family::noisy_sphere, {.resolution = 6, .noise = 0.0, .spikes = 0}), &r);
  EXPECT_TRUE(p.is_proper());
  expect_report_is_exact(r.triangulation, p);
}

TEST(Proper, ExtrinsicMeshIsProper) {
  // Footnote 2: the triangulation of a manifold mesh itself is proper.
  const auto in = build(generate(Family::torus_knot, {.resolution = 24, .resolution2 = 6}));
  const ProperReport p = check_proper({in.mesh, edge_lengths(in.mesh, in.positions)});
  EXPECT_TRUE(p.is_proper());
}

// A valence-three spike leaning over one of its edges: the intrinsic flip of
// the NLD spike edge leaves the spike vertex with valence two (a Voronoi cell
// with two neighbours). An interior vertex of valence two always brings a
// double edge between its two neighbours (its two triangles share both of its
// edges, so their third sides join the same two vertices).
TEST(Proper, SpikeHasALowValenceVertex) {
  IntrinsicReport r;
  const ProperReport p = idt_proper(test::spike(), &r);
  EXPECT_FALSE(p.is_proper());
  EXPECT_GT(r.flips, 0u);
  ASSERT_EQ(p.low_valence_vertices.size(), 1u);
  EXPECT_EQ(p.low_valence_vertices[0], Vertex(6));
  EXPECT_TRUE(p.repeated_vertex_triangles.empty());
  expect_report_is_exact(r.triangulation, p);
}

TEST(Proper, NoisySphereSpikesHaveLowValence) {
  IntrinsicReport r;
  const ProperReport p =
      idt_proper(generate(Family::noisy_sphere, {.seed = 2, .resolution = 5, .spikes = 3}), &r);
  EXPECT_EQ(p.low_valence_vertices.size(), 3u);
  EXPECT_TRUE(p.repeated_vertex_triangles.empty());
  expect_report_is_exact(r.triangulation, p);
}

// A long thin slab sampled coarsely: geodesics run around the thin tube, so
// the Delaunay edges include loops (a cell that is not a disk) and two cells
// meet more than once.
TEST(Proper, ThinSlabHasRepeatedVertexTriangles) {
  IntrinsicReport r;
  const ProperReport p = idt_proper(generate(Family::thin_slab, {.resolution = 6}), &r);
  EXPECT_FALSE(p.is_proper());
  EXPECT_FALSE(p.repeated_vertex_triangles.empty());
  expect_report_is_exact(r.triangulation, p);
}

// The torus knot's necks are thin tubes sampled by three vertices per ring:
// two cells meet along two edges.
TEST(Proper, CoarseThinTubeHasMultiEdges) {
  IntrinsicReport r;
  const ProperReport p = idt_proper(generate(Family::torus_knot, {}), &r);
  EXPECT_FALSE(p.is_proper());
  EXPECT_FALSE(p.multi_edges.empty());
  expect_report_is_exact(r.triangulation, p);
}

// A closed triangular tube (side 1, length 8) with three vertices at each end
// and, half-way, only two: m0 on a corner line and m1 on the opposite face.
// Unrolled, the tube is a periodic strip; the bisectors of m0 and m1 are two
// lines along the tube, so their cells meet along two Voronoi edges while no
// cell wraps around the tube (no loop) and every vertex keeps valence >= 3:
// criterion 3 alone.
IndexedMesh two_cells_meeting_twice() {
  const double len = 8.0, zm = 0.45 * len, t = 0.4;
  const Vec3 c0(0, 0, 0), c1(1, 0, 0), c2(0.5, std::sqrt(3.0) / 2, 0);
  IndexedMesh m;
  m.positions = {c0,
                 c1,
                 c2,
                 c0 + Vec3(0, 0, len),
                 c1 + Vec3(0, 0, len),
                 c2 + Vec3(0, 0, len),
                 c0 + Vec3(0, 0, zm),
                 c1 + t * (c2 - c1) + Vec3(0, 0, zm)};
  // A0 A1 A2 = 0 1 2, B0 B1 B2 = 3 4 5, m0 = 6, m1 = 7; outward oriented.
  m.triangles = {{0, 1, 6}, {1, 4, 6}, {6, 4, 3}, {1, 2, 7}, {2, 5, 7}, {5, 4, 7},
                 {4, 1, 7}, {2, 0, 6}, {2, 6, 5}, {6, 3, 5}, {0, 2, 1}, {3, 4, 5}};
  return m;
}

TEST(Proper, TwoCellsMeetingTwiceIsAMultiEdgeOnly) {
  IntrinsicReport r;
  const ProperReport p = idt_proper(two_cells_meeting_twice(), &r);
  EXPECT_GT(r.flips, 0u);
  ASSERT_EQ(p.multi_edges.size(), 1u);
  EXPECT_EQ(p.multi_edges[0], std::make_pair(Vertex(6), Vertex(7)));
  EXPECT_TRUE(p.repeated_vertex_triangles.empty());
  EXPECT_TRUE(p.low_valence_vertices.empty());
  EXPECT_TRUE(p.is_general_position());
  expect_report_is_exact(r.triangulation, p);
}

TEST(Proper, OpenMeshesAreProper) {
  for (const Family f : {Family::cylinder, Family::hemisphere, Family::planar_random}) {
    IntrinsicReport r;
    const ProperReport p = idt_proper(generate(f, {.resolution = 5}), &r);
    EXPECT_TRUE(p.is_proper()) << to_string(f);
    expect_report_is_exact(r.triangulation, p);
  }
}

TEST(Proper, TiesAreReported) {
  const IndexedMesh square = {{Vec3(0, 0, 0), Vec3(4, 3, 0), Vec3(0, 3, 0), Vec3(4, 0, 0)},
                              {{0, 1, 2}, {1, 0, 3}}};
  const ProperReport p = idt_proper(square);
  ASSERT_EQ(p.ties.size(), 1u);
  EXPECT_EQ(p.ties[0], Edge(0));
  EXPECT_FALSE(p.is_general_position());
}

}  // namespace
}  // namespace delmesh
