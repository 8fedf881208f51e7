// Properties of intrinsic_delaunay(): planar equivalence with an exact
// empty-circumcircle oracle, Delaunay meshes need no flip, the metric (area,
// triangle inequalities) survives the flips, Delta-complex validity.

#include "delmesh/intrinsic/intrinsic_delaunay.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>

#include "delmesh/core/validate.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

using test::build;

// Exact in-circle test in the xy plane: sign of the lifted determinant, > 0 if
// d is strictly inside the circle through a, b, c (counter-clockwise).
int incircle_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const mpq_class adx = mpq_class(a.x()) - d.x(), ady = mpq_class(a.y()) - d.y();
  const mpq_class bdx = mpq_class(b.x()) - d.x(), bdy = mpq_class(b.y()) - d.y();
  const mpq_class cdx = mpq_class(c.x()) - d.x(), cdy = mpq_class(c.y()) - d.y();
  const mpq_class al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy,
                  cl = cdx * cdx + cdy * cdy;
  const mpq_class det =
      adx * (bdy * cl - bl * cdy) - ady * (bdx * cl - bl * cdx) + al * (bdx * cdy - bdy * cdx);
  return sgn(det);
}
int orient2d_exact(const Vec3& a, const Vec3& b, const Vec3& c) {
  const mpq_class det = (mpq_class(b.x()) - a.x()) * (mpq_class(c.y()) - a.y()) -
                        (mpq_class(b.y()) - a.y()) * (mpq_class(c.x()) - a.x());
  return sgn(det);
}

void expect_metric_ok(const IntrinsicTriangulation& tri) {
  const HalfedgeMesh& m = tri.mesh;
  for (std::uint32_t i = 0; i < m.num_edges(); ++i) EXPECT_GT(tri.lengths[Edge(i)], 0.0);
  for (std::uint32_t i = 0; i < m.num_faces(); ++i) {
    const Halfedge h = m.halfedge(Face(i));
    const double a = tri.lengths[HalfedgeMesh::edge(h)];
    const double b = tri.lengths[HalfedgeMesh::edge(m.next(h))];
    const double c = tri.lengths[HalfedgeMesh::edge(m.next(m.next(h)))];
    const double slack = 1e-12 * (a + b + c);
    EXPECT_LE(a, b + c + slack) << "face " << i;
    EXPECT_LE(b, a + c + slack) << "face " << i;
    EXPECT_LE(c, a + b + slack) << "face " << i;
  }
}

void expect_all_delaunay(const IntrinsicTriangulation& tri) {
  for (std::uint32_t i = 0; i < tri.mesh.num_edges(); ++i) {
    EXPECT_NE(intrinsic_delaunay_sign(tri.mesh, tri.lengths, Edge(i)), Sign::negative)
        << "edge " << i;
  }
}

TEST(IntrinsicDelaunay, DiamondIsFlippedOnce) {
  const auto in = build(test::diamond(0.5));  // [0,1] is NLD
  const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
  EXPECT_TRUE(r.converged());
  EXPECT_EQ(r.flips, 1u);
  // The new edge joins (0, 0.5) and (0, -0.5).
  EXPECT_NEAR(r.triangulation.lengths[Edge(0)], 1.0, 1e-12);
  const auto ok = build(test::diamond(2.0));
  EXPECT_EQ(intrinsic_delaunay(ok.mesh, ok.positions).flips, 0u);
}

// A 3 x 4 rectangle cut by its diagonal: every length is exact (3, 4, 5) and
// both angles opposite the diagonal are right angles, a tie.
IndexedMesh rectangle_345() {
  return {{Vec3(0, 0, 0), Vec3(4, 3, 0), Vec3(0, 3, 0), Vec3(4, 0, 0)}, {{0, 1, 2}, {1, 0, 3}}};
}

TEST(IntrinsicDelaunay, CocircularTieIsNotFlipped) {
  const auto in = build(rectangle_345());
  const EdgeData<double> len = edge_lengths(in.mesh, in.positions);
  ASSERT_EQ(len[Edge(0)], 5.0);
  EXPECT_EQ(intrinsic_delaunay_sign(in.mesh, len, Edge(0)), Sign::zero);
  const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
  EXPECT_EQ(r.flips, 0u);
  EXPECT_EQ(r.ties, 1u);
}

// One ulp on the diagonal decides the sign: the filter cannot, the exact path must.
TEST(IntrinsicDelaunay, OneUlpFromATieIsDecidedExactly) {
  const auto in = build(rectangle_345());
  EdgeData<double> len = edge_lengths(in.mesh, in.positions);
  len[Edge(0)] = std::nextafter(5.0, 6.0);
  const auto exact_before = predicate_counters().exact;
  EXPECT_EQ(intrinsic_delaunay_sign(in.mesh, len, Edge(0)), Sign::negative);
  EXPECT_EQ(predicate_counters().exact, exact_before + 1);
  len[Edge(0)] = std::nextafter(5.0, 4.0);
  EXPECT_EQ(intrinsic_delaunay_sign(in.mesh, len, Edge(0)), Sign::positive);
  // A boundary edge is never flipped.
  EXPECT_EQ(intrinsic_delaunay_sign(in.mesh, len, Edge(1)), Sign::positive);
}

TEST(IntrinsicDelaunay, SignAgreesWithExtrinsicPredicateOnPlanarMesh) {
  const auto in = build(generate(Family::planar_random, {.seed = 3, .resolution = 60}));
  const EdgeData<double> len = edge_lengths(in.mesh, in.positions);
  for (std::uint32_t i = 0; i < in.mesh.num_edges(); ++i) {
    const Edge e(i);
    if (in.mesh.is_boundary(e)) continue;
    const Sign s = intrinsic_delaunay_sign(in.mesh, len, e);
    // Rounded lengths may move a tie either way; otherwise the signs agree.
    if (s != Sign::zero) {
      EXPECT_EQ(s == Sign::negative, !is_locally_delaunay(in.mesh, in.positions, e))
          << "edge " << i;
    }
  }
}

// On a planar mesh the intrinsic Delaunay triangulation is the planar one:
// every face has an empty circumcircle (brute force, exact), and every
// intrinsic length is the distance between its endpoints.
TEST(IntrinsicDelaunay, PlanarEqualsDelaunayTriangulation) {
  for (std::uint64_t seed : {1u, 2u, 5u}) {
    const auto in = build(generate(Family::planar_random, {.seed = seed, .resolution = 60}));
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    ASSERT_TRUE(r.converged());
    EXPECT_GT(r.flips, 0u) << "seed " << seed;
    const HalfedgeMesh& m = r.triangulation.mesh;
    EXPECT_TRUE(validate(m).ok()) << validate(m).to_string();  // planar: still simplicial
    for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0);
      const double d = (in.positions[m.tip(h)] - in.positions[m.tail(h)]).norm();
      EXPECT_NEAR(r.triangulation.lengths[Edge(i)], d, 1e-12 * d);
    }
    for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
      const auto v = m.face_vertices(Face(f));
      const Vec3 &a = in.positions[v[0]], &b = in.positions[v[1]], &c = in.positions[v[2]];
      ASSERT_EQ(orient2d_exact(a, b, c), 1) << "face " << f << " seed " << seed;
      for (std::uint32_t k = 0; k < m.num_vertices(); ++k) {
        if (Vertex(k) == v[0] || Vertex(k) == v[1] || Vertex(k) == v[2]) continue;
        EXPECT_LE(incircle_exact(a, b, c, in.positions[Vertex(k)]), 0)
            << "vertex " << k << " inside circumcircle of face " << f << " seed " << seed;
      }
    }
  }
}

struct FamilyCase {
  Family family;
  GenerateOptions options;
};

std::vector<FamilyCase> small_families(std::uint64_t seed) {
  return {{Family::torus_knot, {.seed = seed, .resolution = 24, .resolution2 = 6}},
          {Family::noisy_sphere, {.seed = seed, .resolution = 4, .spikes = 3}},
          {Family::thin_slab, {.seed = seed, .resolution = 6}},
          {Family::cylinder, {.seed = seed, .resolution = 5, .resolution2 = 10}},
          {Family::planar_random, {.seed = seed, .resolution = 60}},
          {Family::tetrahedron, {.seed = seed}},
          {Family::hemisphere, {.seed = seed, .resolution = 4}},
          {Family::bumpy_torus, {.seed = seed, .resolution = 20, .resolution2 = 8, .bumps = 4}}};
}

// A Delaunay mesh is its own intrinsic Delaunay triangulation: make_delaunay's
// output needs no intrinsic flip.
TEST(IntrinsicDelaunay, DelaunayMeshNeedsNoFlips) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (const FamilyCase& c : small_families(seed)) {
      auto in = build(generate(c.family, c.options));
      MakeDelaunayOptions options;
      options.boundary = BoundaryMode::split;
      const MakeDelaunayReport made = make_delaunay(in.mesh, in.positions, options);
      ASSERT_TRUE(made.converged()) << to_string(c.family) << " seed " << seed;
      const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
      EXPECT_TRUE(r.converged());
      EXPECT_EQ(r.flips, 0u) << to_string(c.family) << " seed " << seed;
    }
  }
}

// Flips keep the metric: lengths positive with triangle inequalities, total
// Heron area equal to the extrinsic area, a valid Delta-complex, every edge
// Delaunay at the end; non-Delaunay inputs need flips.
TEST(IntrinsicDelaunay, FlipsKeepTheMetric) {
  for (std::uint64_t seed : {1u, 4u}) {
    for (const FamilyCase& c : small_families(seed)) {
      const auto in = build(generate(c.family, c.options));
      const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
      SCOPED_TRACE(std::string(to_string(c.family)) + " seed " + std::to_string(seed));
      ASSERT_TRUE(r.converged());
      EXPECT_EQ(r.nld_edges_remaining, 0u);
      const ValidationReport v = validate(r.triangulation.mesh, {.allow_delta_complex = true});
      EXPECT_TRUE(v.ok()) << v.to_string();
      EXPECT_EQ(r.triangulation.mesh.num_faces(), in.mesh.num_faces());
      expect_metric_ok(r.triangulation);
      expect_all_delaunay(r.triangulation);
      const double area = surface_area(in.mesh, in.positions);
      EXPECT_NEAR(intrinsic_surface_area(r.triangulation), area, 1e-9 * area);
      if (c.family != Family::tetrahedron) {
        EXPECT_GT(r.flips, 0u);  // every family but the flat tetrahedron starts NLD
      }
    }
  }
}

TEST(IntrinsicDelaunay, MaxFlipsIsReported) {
  const auto in = build(generate(Family::planar_random, {.seed = 1, .resolution = 60}));
  const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions, {.max_flips = 3});
  EXPECT_EQ(r.status, IntrinsicStatus::max_flips_reached);
  EXPECT_EQ(r.flips, 3u);
  EXPECT_STREQ(to_string(r.status), "max_flips_reached");
  // Continuing from the partial result converges and keeps the metric.
  const IntrinsicReport rest = intrinsic_delaunay(r.triangulation);
  EXPECT_TRUE(rest.converged());
  expect_metric_ok(rest.triangulation);
}

}  // namespace
}  // namespace delmesh
