// folded_edges and self_intersections on meshes with known answers: flat,
// folded past, and folded exactly to 90 degrees; an exact-sign oracle (cross
// products in rationals) on near-perpendicular quads; closed pieces that
// interpenetrate (3 crossing pairs, worked out below) or not; coincident
// vertices with different indices; coplanar overlap across a shared edge.

#include "delmesh/stats/surface_quality.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::build;
using test::MeshWithPositions;

std::size_t count_folds(const IndexedMesh& m) {
  const MeshWithPositions b = build(m);
  return folded_edges(b.mesh, b.positions).size();
}

SelfIntersectionReport intersections(const IndexedMesh& m,
                                     const SelfIntersectionOptions& options = {}) {
  const MeshWithPositions b = build(m);
  return self_intersections(b.mesh, b.positions, options);
}

// Appends the tetrahedron with corners c, its faces oriented outward.
void add_tetrahedron(IndexedMesh& m, const std::array<Vec3, 4>& c) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  const Vec3 centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
  for (const Vec3& p : c) m.positions.push_back(p);
  const std::array<std::array<std::uint32_t, 3>, 4> faces = {
      {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}}};
  for (auto f : faces) {
    const Vec3 n = (c[f[1]] - c[f[0]]).cross(c[f[2]] - c[f[0]]);
    if (n.dot(c[f[0]] - centre) < 0) std::swap(f[1], f[2]);
    m.triangles.push_back({base + f[0], base + f[1], base + f[2]});
  }
}

// A: the corner tetrahedron x, y, z >= 0, x + y + z <= 4. B: apex (1, 1, 1)
// inside A, base at z = -1 below A. B's three side faces cross A's bottom face
// (z = 0; their cross-section there is the triangle (0.75, 0.75), (1.5, 0.75),
// (0.75, 1.5), inside it) and nothing else (B has x, y >= 0.5 and
// x + y + z <= 3 < 4); B's base is below A. So exactly 3 pairs.
// `drop` moves B down: at drop = 1 its apex touches A's bottom face, for
// drop > 1 nothing intersects.
IndexedMesh poked_tetrahedra(double drop) {
  IndexedMesh m;
  add_tetrahedron(m, {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), Vec3(0, 0, 4)});
  add_tetrahedron(m, {Vec3(1, 1, 1 - drop), Vec3(0.5, 0.5, -1 - drop), Vec3(2, 0.5, -1 - drop),
                      Vec3(0.5, 2, -1 - drop)});
  return m;
}

// --- folds -------------------------------------------------------------------

TEST(SurfaceQualityFolds, FlatSquareHasNoFold) {
  // Unit square as two triangles, both faces facing +z.
  const IndexedMesh square = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)},
                              {{0, 1, 2}, {0, 2, 3}}};
  EXPECT_EQ(count_folds(square), 0u);
  EXPECT_EQ(count_folds(test::diamond(0.5)), 0u);
  EXPECT_EQ(count_folds(test::fan(7)), 0u);
}

TEST(SurfaceQualityFolds, DiamondFoldedPast90DegreesHasOneFold) {
  // Normals' dot product (h^2 - lift^2) / (h^2 + lift^2): negative for lift > h.
  const MeshWithPositions b = build(test::folded_diamond(0.5, 0.6));
  const std::vector<Edge> folded = folded_edges(b.mesh, b.positions);
  ASSERT_EQ(folded.size(), 1u);
  // The fold is the shared edge [0, 1].
  const Halfedge h = HalfedgeMesh::halfedge(folded[0], 0);
  const auto a = b.mesh.tail(h).idx(), c = b.mesh.tip(h).idx();
  EXPECT_EQ(std::min(a, c), 0u);
  EXPECT_EQ(std::max(a, c), 1u);
  // Just short of 90 degrees: no fold.
  EXPECT_EQ(count_folds(test::folded_diamond(0.6, 0.5)), 0u);
}

TEST(SurfaceQualityFolds, ExactlyNinetyDegreesIsNotAFold) {
  EXPECT_EQ(count_folds(test::folded_diamond(1.0, 1.0)), 0u);
  EXPECT_EQ(count_folds(test::folded_diamond(0.1, 0.1)), 0u);
  // The same right angle, tilted so that no coordinate difference is 0: the
  // faces (p, q, u) and (q, p, v) lie in perpendicular planes through [p, q].
  // e = q - p = (1, 1, 1); a = u - p = (1, -1, 0) and b = v - p = (1, 1, -2)
  // are both perpendicular to e and to each other.
  const Vec3 p(0.25, 0.5, 0.125);
  const IndexedMesh tilted = {{p, p + Vec3(1, 1, 1), p + Vec3(1, -1, 0), p + Vec3(1, 1, -2)},
                              {{0, 1, 2}, {1, 0, 3}}};
  EXPECT_EQ(count_folds(tilted), 0u);
  // n0 . n1 = (e.a)(e.b) - (e.e)(a.b) = -3 (a.b): tilting b by +delta a
  // (a.b = 2 delta) folds the quad, by -delta a opens it.
  IndexedMesh past = tilted;
  past.positions[3] = p + Vec3(1, 1, -2) + 1e-9 * Vec3(1, -1, 0);
  EXPECT_EQ(count_folds(past), 1u);
  IndexedMesh short_of = tilted;
  short_of.positions[3] = p + Vec3(1, 1, -2) - 1e-9 * Vec3(1, -1, 0);
  EXPECT_EQ(count_folds(short_of), 0u);
}

TEST(SurfaceQualityFolds, SharpConvexEdgesFold) {
  // "Normals more than 90 degrees apart" is a dihedral angle below 90
  // degrees, convex or not: the regular tetrahedron's outward normals have
  // dot products -1/3 (dihedral angle 70.5 degrees), so all 6 edges fold.
  EXPECT_EQ(count_folds(test::regular_tetrahedron()), 6u);
  // The corner tetrahedron has dihedral angles of 90 degrees (at the three
  // edges through the origin) and about 54.7 degrees (at the others): its
  // normals differ by 90 and by about 125.3 degrees, so three folds.
  IndexedMesh corner;
  add_tetrahedron(corner, {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), Vec3(0, 0, 4)});
  EXPECT_EQ(count_folds(corner), 3u);
}

TEST(SurfaceQualityFolds, DegenerateFaceFoldsNothing) {
  // Vertex 3 on the line through [0, 1]: face (1, 0, 3) has a zero normal.
  const IndexedMesh m = {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(3, 0, 0)},
                         {{0, 1, 2}, {1, 0, 3}}};
  EXPECT_EQ(count_folds(m), 0u);
}

// Sign of n0 . n1 from the cross products themselves, in rationals: an
// oracle independent of the Lagrange identity the implementation uses.
int exact_normal_dot_sign(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  using V = std::array<mpq_class, 3>;
  const auto diff = [](const Vec3& x, const Vec3& y) {
    return V{mpq_class(x.x()) - mpq_class(y.x()), mpq_class(x.y()) - mpq_class(y.y()),
             mpq_class(x.z()) - mpq_class(y.z())};
  };
  const auto cross = [](const V& x, const V& y) {
    return V{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  const V n0 = cross(diff(q, p), diff(u, p));  // face (p, q, u)
  const V n1 = cross(diff(p, q), diff(v, q));  // face (q, p, v)
  const mpq_class d = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
  return sgn(d);
}

TEST(SurfaceQualityFolds, SignIsExactNearNinetyDegrees) {
  // Right-angle quads (as in ExactlyNinetyDegreesIsNotAFold) scaled, moved
  // and perturbed by a few units in the last place: exact ties and near-ties
  // where the rounded dot product can have the wrong sign.
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> ulps(-4, 4);
  std::uniform_real_distribution<double> offset(-100.0, 100.0);
  std::uniform_int_distribution<int> scale_exp(-20, 20);
  int folds = 0, ties = 0, naive_wrong = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double s = std::ldexp(1.0, scale_exp(rng));
    const Vec3 p(offset(rng), offset(rng), offset(rng));
    std::array<Vec3, 4> c = {p, p + s * Vec3(1, 1, 1), p + s * Vec3(1, -1, 0),
                             p + s * Vec3(1, 1, -2)};
    if (trial % 4 != 0) {  // a quarter stays as rounded (ties among them)
      for (Vec3& x : c) {
        for (int i = 0; i < 3; ++i) {
          const int k = ulps(rng);
          for (int j = 0; j < std::abs(k); ++j) x[i] = std::nextafter(x[i], k > 0 ? 1e300 : -1e300);
        }
      }
    }
    const int expected = exact_normal_dot_sign(c[0], c[1], c[2], c[3]);
    const IndexedMesh m = {{c[0], c[1], c[2], c[3]}, {{0, 1, 2}, {1, 0, 3}}};
    ASSERT_EQ(count_folds(m), expected < 0 ? 1u : 0u) << "trial " << trial;
    folds += expected < 0;
    ties += expected == 0;
    const Vec3 n0 = (c[1] - c[0]).cross(c[2] - c[0]);
    const Vec3 n1 = (c[0] - c[1]).cross(c[3] - c[1]);
    const double naive = n0.dot(n1);
    naive_wrong += (naive < 0) != (expected < 0);
  }
  // The set must discriminate: folds and non-folds, exact ties, and cases
  // where a rounded dot product decides wrongly.
  EXPECT_GT(folds, 100);
  EXPECT_GT(ties, 10);
  EXPECT_GT(naive_wrong, 0);
}

// --- self-intersections -------------------------------------------------------

TEST(SurfaceQualityIntersections, SimpleSurfacesDoNotSelfIntersect) {
  EXPECT_EQ(intersections(test::regular_tetrahedron()).intersecting_pairs, 0u);
  EXPECT_EQ(intersections(test::fan(9)).intersecting_pairs, 0u);
  EXPECT_EQ(intersections(test::diamond(0.3)).intersecting_pairs, 0u);
  // Folded far past 90 degrees, but the faces still meet only at their edge.
  EXPECT_EQ(intersections(test::folded_diamond(0.1, 3.0)).intersecting_pairs, 0u);
  const SelfIntersectionReport r = intersections(test::spike());
  EXPECT_EQ(r.intersecting_pairs, 0u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_TRUE(r.examples.empty());
}

TEST(SurfaceQualityIntersections, InterpenetratingTetrahedraGiveThreePairs) {
  const SelfIntersectionReport r = intersections(poked_tetrahedra(0.0));
  EXPECT_EQ(r.intersecting_pairs, 3u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  ASSERT_EQ(r.examples.size(), 3u);
  // A's faces are 0..3, face 0 its bottom z = 0; B's are 4..7 in
  // add_tetrahedron's order, its base (local corners 1, 3, 2) being face 6,
  // which crosses nothing.
  const IndexedMesh m = poked_tetrahedra(0.0);
  for (const auto v : m.triangles[0]) EXPECT_EQ(m.positions[v].z(), 0.0);
  for (const auto v : m.triangles[6]) EXPECT_EQ(m.positions[v].z(), -1.0);
  const std::array<std::uint32_t, 3> sides = {4, 5, 7};
  for (std::size_t i = 0; i < r.examples.size(); ++i) {
    EXPECT_EQ(r.examples[i].first.idx(), 0u) << "A's bottom face";
    EXPECT_EQ(r.examples[i].second.idx(), sides[i]) << "B's side faces, in order";
  }
  // Fewer examples on request; the count stays.
  const SelfIntersectionReport one = intersections(poked_tetrahedra(0.0), {.max_examples = 1});
  EXPECT_EQ(one.intersecting_pairs, 3u);
  ASSERT_EQ(one.examples.size(), 1u);
  EXPECT_EQ(one.examples[0].second.idx(), 4u);
}

TEST(SurfaceQualityIntersections, SeparatedTetrahedraDoNotIntersect) {
  EXPECT_EQ(intersections(poked_tetrahedra(1.5)).intersecting_pairs, 0u);
  // drop = 1: B's apex touches A's bottom face at a point inside it. Each of
  // B's three side faces has the apex: 3 touching pairs.
  EXPECT_EQ(intersections(poked_tetrahedra(1.0)).intersecting_pairs, 3u);
}

TEST(SurfaceQualityIntersections, CoincidentVerticesWithDifferentIndicesIntersect) {
  // Two tetrahedra touching at the origin, with separate vertex indices: each
  // of the 3 faces of one at the origin touches each of the 3 of the other.
  IndexedMesh m;
  add_tetrahedron(m, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  add_tetrahedron(m, {Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)});
  EXPECT_EQ(intersections(m).intersecting_pairs, 9u);
}

TEST(SurfaceQualityIntersections, CoplanarOverlapAcrossSharedEdge) {
  // Faces (p, q, u) and (q, p, v) in the plane z = 0 with u and v on the same
  // side of [p, q]: they overlap (and fold: the normals are opposite).
  const IndexedMesh m = {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.5, 2, 0)},
                         {{0, 1, 2}, {1, 0, 3}}};
  const SelfIntersectionReport r = intersections(m);
  EXPECT_EQ(r.intersecting_pairs, 1u);
  EXPECT_EQ(count_folds(m), 1u);
}

TEST(SurfaceQualityIntersections, DegenerateFacesAreCountedApart) {
  const IndexedMesh m = {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(3, 0, 0)},
                         {{0, 1, 2}, {1, 0, 3}}};
  const SelfIntersectionReport r = intersections(m);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.intersecting_pairs, 0u);
}

TEST(SurfaceQualityIntersections, NonFiniteCoordinateThrows) {
  MeshWithPositions b = build(test::regular_tetrahedron());
  b.positions.raw()[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)self_intersections(b.mesh, b.positions), InputError);
}

// --- reports ------------------------------------------------------------------

TEST(SurfaceQualityReport, CombinesFoldsAndIntersections) {
  const MeshWithPositions b = build(poked_tetrahedra(0.0));
  const SurfaceQualityReport r = surface_quality(b.mesh, b.positions, {.max_examples = 2});
  // A has 3 folds (SharpConvexEdgesFold); B's are counted apart here.
  IndexedMesh b_alone;
  add_tetrahedron(b_alone, {Vec3(1, 1, 1), Vec3(0.5, 0.5, -1), Vec3(2, 0.5, -1), Vec3(0.5, 2, -1)});
  EXPECT_EQ(r.folded_edges, 3u + count_folds(b_alone));
  EXPECT_LE(r.folded_examples.size(), 2u);
  EXPECT_TRUE(r.has_self_intersections);
  EXPECT_EQ(r.self_intersections.intersecting_pairs, 3u);
  EXPECT_EQ(r.self_intersections.examples.size(), 2u);

  const SurfaceQualityReport folds_only =
      surface_quality(b.mesh, b.positions, {.self_intersections = false});
  EXPECT_FALSE(folds_only.has_self_intersections);
  EXPECT_EQ(folds_only.self_intersections.intersecting_pairs, 0u);
  EXPECT_EQ(folds_only.folded_edges, r.folded_edges);
}

TEST(SurfaceQualityReport, ComparesInputAndOutput) {
  const MeshWithPositions in = build(poked_tetrahedra(0.0));
  const MeshWithPositions out = build(poked_tetrahedra(1.5));
  const SurfaceComparison c = compare_surfaces(in.mesh, in.positions, out.mesh, out.positions);
  EXPECT_EQ(c.input.self_intersections.intersecting_pairs, 3u);
  EXPECT_EQ(c.output.self_intersections.intersecting_pairs, 0u);
}

TEST(SurfaceQuality, PositionCountThrows) {
  const MeshWithPositions ok = build(test::diamond());
  test::expect_position_count_errors(test::diamond(), [](HalfedgeMesh& m, Positions& p) {
    (void)folded_edges(m, p);
  });
  test::expect_position_count_errors(test::diamond(), [](HalfedgeMesh& m, Positions& p) {
    (void)self_intersections(m, p);
  });
  test::expect_position_count_errors(test::diamond(), [](HalfedgeMesh& m, Positions& p) {
    (void)surface_quality(m, p, {.self_intersections = false});
  });
  test::expect_position_count_errors(test::diamond(), [&](HalfedgeMesh& m, Positions& p) {
    (void)compare_surfaces(ok.mesh, ok.positions, m, p);
  });
}

}  // namespace
}  // namespace delmesh
