// Properties of intrinsic_delaunay(): planar equivalence with an exact
// empty-circumcircle oracle, Delaunay meshes need no flip, the metric (area,
// triangle inequalities) survives the flips, Delta-complex validity.

#include "delmesh/intrinsic/intrinsic_delaunay.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/validate.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/intrinsic/proper.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::build;

// The lifted in-circle determinant in the xy plane, in rationals: > 0 if d is
// strictly inside the circle through a, b, c (counter-clockwise). With `sum`,
// also the sum of the absolute values of its terms.
mpq_class incircle_det(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       mpq_class* sum = nullptr) {
  const mpq_class adx = mpq_class(a.x()) - d.x(), ady = mpq_class(a.y()) - d.y();
  const mpq_class bdx = mpq_class(b.x()) - d.x(), bdy = mpq_class(b.y()) - d.y();
  const mpq_class cdx = mpq_class(c.x()) - d.x(), cdy = mpq_class(c.y()) - d.y();
  const mpq_class al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy,
                  cl = cdx * cdx + cdy * cdy;
  if (sum != nullptr) {
    *sum = abs(adx) * (abs(bdy) * cl + bl * abs(cdy)) + abs(ady) * (abs(bdx) * cl + bl * abs(cdx)) +
           al * (abs(bdx) * abs(cdy) + abs(bdy) * abs(cdx));
  }
  return adx * (bdy * cl - bl * cdy) - ady * (bdx * cl - bl * cdx) + al * (bdx * cdy - bdy * cdx);
}
int incircle_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return sgn(incircle_det(a, b, c, d));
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
    EXPECT_NE(intrinsic_delaunay_sign(tri, Edge(i)), Sign::negative) << "edge " << i;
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

// A flip's new length against the distance of its two points, in long
// double from the coordinates: quads in a plane through the origin, at random
// tilts and scales (10^-200 to 10^200, not powers of two), with both apexes
// inside the circle on the diagonal (so it is flipped) and at least a tenth of
// it from the line (the layout loses digits only on flatter quads). The
// layout's rounding is some ulps; a new length from a wrong formula, or the
// sum of squares formed where it under- or overflows, is far outside.
TEST(IntrinsicDelaunay, NewLengthIsTheDistanceOfTheQuadsApexes) {
  std::mt19937_64 rng(2412);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, -200.0 + 400.0 * unit(rng));
    const double tilt = unit(rng), turn = 6.28 * unit(rng);
    const Vec3 ex(std::cos(turn), std::sin(turn), 0);
    const Vec3 ey =
        Vec3(-std::sin(turn), std::cos(turn), 0) * std::cos(tilt) + Vec3(0, 0, std::sin(tilt));
    const auto apex = [&](double side) {
      for (;;) {
        const double x = 0.2 + 0.6 * unit(rng), h = 0.1 + 0.4 * unit(rng);
        if ((x - 0.5) * (x - 0.5) + h * h < 0.24) return Eigen::Vector2d(x, side * h);
      }
    };
    const Eigen::Vector2d c = apex(1), d = apex(-1);
    const auto place = [&](const Eigen::Vector2d& p) {
      return ((p.x() * ex + p.y() * ey) * scale).eval();
    };
    const IndexedMesh quad{{place({0, 0}), place({1, 0}), place(c), place(d)},
                           {{0, 1, 2}, {1, 0, 3}}};
    const auto in = build(quad);
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    ASSERT_EQ(r.flips, 1u) << "trial " << trial;
    long double exact2 = 0;
    for (int i = 0; i < 3; ++i) {
      const long double t = static_cast<long double>(quad.positions[2][i]) -
                            static_cast<long double>(quad.positions[3][i]);
      exact2 += t * t;
    }
    const double exact = static_cast<double>(std::sqrt(exact2));
    // The flipped edge is the one no longer an input edge.
    for (std::uint32_t e = 0; e < r.triangulation.mesh.num_edges(); ++e) {
      if (r.triangulation.is_input_edge[Edge(e)]) continue;
      EXPECT_NEAR(r.triangulation.lengths[Edge(e)], exact, 64 * 0x1p-53 * exact)
          << "trial " << trial << " scale " << scale;
    }
  }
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

// Sign of d1 / sqrt(c1) + d2 / sqrt(c2) for rationals c1, c2 > 0, by comparing
// squares when the two terms differ in sign.
int cot_sum_sign(const mpq_class& d1, const mpq_class& c1, const mpq_class& d2,
                 const mpq_class& c2) {
  EXPECT_GT(sgn(c1), 0);
  EXPECT_GT(sgn(c2), 0);
  const int s1 = sgn(d1), s2 = sgn(d2);
  if (s1 >= 0 && s2 >= 0) return (s1 > 0 || s2 > 0) ? 1 : 0;
  if (s1 <= 0 && s2 <= 0) return (s1 < 0 || s2 < 0) ? -1 : 0;
  // d1 / sqrt(c1) + d2 / sqrt(c2) has the sign of d1 sqrt(c2) + d2 sqrt(c1).
  const int cmp = sgn(mpq_class(d1 * d1 * c2 - d2 * d2 * c1));
  return s1 > 0 ? cmp : -cmp;
}

// Independent exact oracle for an interior edge [p, q] with opposite vertices u
// and v, from the coordinates in rationals: cot at u = dot / |cross|.
// Non-degenerate triangles only.
int cot_sum_sign_oracle(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  auto corner = [](const Vec3& a, const Vec3& b, const Vec3& apex, mpq_class& dot,
                   mpq_class& cross2) {
    mpq_class x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      x[i] = mpq_class(a[i]) - apex[i];
      y[i] = mpq_class(b[i]) - apex[i];
    }
    dot = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    const mpq_class c0 = x[1] * y[2] - x[2] * y[1], c1 = x[2] * y[0] - x[0] * y[2],
                    c2 = x[0] * y[1] - x[1] * y[0];
    cross2 = c0 * c0 + c1 * c1 + c2 * c2;
  };
  mpq_class d1, c1, d2, c2;
  corner(p, q, u, d1, c1);
  corner(p, q, v, d2, c2);
  return cot_sum_sign(d1, c1, d2, c2);
}

// The same oracle on an edge's stored lengths, in rationals: with x, y the
// squares of the other two sides of a triangle and z that of the edge,
// cot = (x + y - z) / sqrt(4xy - (x + y - z)^2). Non-degenerate triangles only.
int lengths_sign_oracle(const IntrinsicTriangulation& tri, Edge e) {
  const HalfedgeMesh& m = tri.mesh;
  const auto corner = [&](Halfedge h, mpq_class& d, mpq_class& q) {
    const mpq_class l0 = tri.lengths[HalfedgeMesh::edge(h)];
    const mpq_class l1 = tri.lengths[HalfedgeMesh::edge(m.next(h))];
    const mpq_class l2 = tri.lengths[HalfedgeMesh::edge(m.next(m.next(h)))];
    const mpq_class x = l1 * l1, y = l2 * l2;
    d = x + y - l0 * l0;
    q = 4 * x * y - d * d;
  };
  mpq_class d1, c1, d2, c2;
  corner(HalfedgeMesh::halfedge(e, 0), d1, c1);
  corner(HalfedgeMesh::halfedge(e, 1), d2, c2);
  return cot_sum_sign(d1, c1, d2, c2);
}

int oracle_sign(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  return cot_sum_sign_oracle(pos[m.tail(h)], pos[m.tip(h)], pos[m.tip(m.next(h))],
                             pos[m.tip(m.next(HalfedgeMesh::twin(h)))]);
}

// A grid of n x k rectangles spanned by orthogonal u and v (vertex (i, j) at
// origin + i u + j v), each cut by one diagonal, alternating in a
// checkerboard. With exact coordinates every interior diagonal has two right
// angles opposite: an exact cocircular tie. `jitter` (if not 0) moves every
// vertex by a random multiple of it in each coordinate.
IndexedMesh rectangle_grid(int n, int k, const Vec3& origin, const Vec3& u, const Vec3& v,
                           double jitter = 0.0, std::uint64_t seed = 1) {
  IndexedMesh g;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> step(-2, 2);
  auto index = [k](int i, int j) { return static_cast<std::uint32_t>(i * (k + 1) + j); };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= k; ++j) {
      Vec3 p = origin + static_cast<double>(i) * u + static_cast<double>(j) * v;
      if (jitter != 0.0) {
        for (int c = 0; c < 3; ++c) p[c] += step(rng) * jitter;
      }
      g.positions.push_back(p);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) {
      const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1),
                          d = index(i, j + 1);
      if ((i + j) % 2 == 0) {
        g.triangles.push_back({a, b, c});
        g.triangles.push_back({a, c, d});
      } else {
        g.triangles.push_back({a, b, d});
        g.triangles.push_back({b, c, d});
      }
    }
  }
  return g;
}

// The surface of the cube [o, o + s]^3, each face cut by one diagonal: the six
// diagonals are exact ties, as on cube_no_bottom.obj after make.
IndexedMesh split_cube(const Vec3& o, double s) {
  IndexedMesh g;
  for (int i = 0; i < 8; ++i) {
    g.positions.push_back(o + s * Vec3((i & 1) ^ ((i >> 1) & 1), (i >> 1) & 1, (i >> 2) & 1));
  }
  // Vertices 0..3 around the bottom, 4..7 above them; quads oriented outwards.
  const std::uint32_t quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  for (const auto& q : quads) {
    g.triangles.push_back({q[0], q[1], q[2]});
    g.triangles.push_back({q[0], q[2], q[3]});
  }
  return g;
}

struct TieCase {
  const char* name;
  IndexedMesh mesh;
  std::size_t ties;  // interior diagonals
};

// A 6 x 5 grid has 30 diagonals, all interior and all ties; its other interior
// edges have two 45 degree angles opposite.
std::vector<TieCase> tie_cases() {
  return {
      {"unit squares", rectangle_grid(6, 5, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), 30},
      {"1 x 2 rectangles", rectangle_grid(6, 5, Vec3(0.5, -3, 1), Vec3(1, 0, 0), Vec3(0, 2, 0)),
       30},
      {"tilted in 3D", rectangle_grid(6, 5, Vec3(0, 0, 0), Vec3(1, 2, 2), Vec3(2, 1, -2)), 30},
      {"small dyadic", rectangle_grid(6, 5, Vec3(7, 7, 7), Vec3(0.125, 0, 0), Vec3(0, 0, 0.375)),
       30},
      {"cube", split_cube(Vec3(-1.5, 0.25, 3), 3.0), 6},
  };
}

// The issue this guards against: the stored lengths are rounded square roots,
// so an exact tie of the positions looks, to an exact predicate on those
// lengths, like an NLD edge or a Delaunay one at random. Decided on the
// positions, a Delaunay mesh with exact ties needs no intrinsic flip, and the
// ties are reported as ties.
TEST(IntrinsicDelaunay, ExactCocircularTiesAreNotFlipped) {
  for (const TieCase& c : tie_cases()) {
    SCOPED_TRACE(c.name);
    const auto in = build(c.mesh);
    std::size_t ties = 0;
    for (std::uint32_t i = 0; i < in.mesh.num_edges(); ++i) {
      const Edge e(i);
      ASSERT_TRUE(is_locally_delaunay(in.mesh, in.positions, e)) << "edge " << i;
      if (in.mesh.is_boundary(e)) continue;
      const int s = oracle_sign(in.mesh, in.positions, e);
      ASSERT_GE(s, 0) << "edge " << i;
      ties += s == 0 ? 1 : 0;
    }
    ASSERT_EQ(ties, c.ties);

    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    EXPECT_TRUE(r.converged());
    EXPECT_EQ(r.flips, 0u);
    EXPECT_EQ(r.ties, c.ties);
    EXPECT_EQ(r.nld_edges_remaining, 0u);
    EXPECT_EQ(check_proper(r.triangulation).ties.size(), c.ties);
    ASSERT_EQ(r.triangulation.is_input_edge.size(), in.mesh.num_edges());
    ASSERT_EQ(r.triangulation.positions.size(), in.mesh.num_vertices());
  }
}

// What the lengths alone make of the unit grid: fl(sqrt 2)^2 > 2, so every
// diagonal looks NLD and gets flipped. This is why the input triangulation is
// decided on the positions.
TEST(IntrinsicDelaunay, RoundedLengthsAloneMisjudgeExactTies) {
  const auto in = build(rectangle_grid(6, 5, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)));
  const IntrinsicTriangulation lengths_only{in.mesh, edge_lengths(in.mesh, in.positions)};
  EXPECT_GT(intrinsic_delaunay(lengths_only).flips, 0u);
  EXPECT_EQ(intrinsic_delaunay(in.mesh, in.positions).flips, 0u);
}

// A non-Delaunay mesh needs flips: the unit grid with one vertex moved towards
// the middle of a diagonal, by a little and by the least amount a double can
// (one ulp of 3 in x: the angle opposite the diagonal becomes obtuse by about
// 4e-16 rad).
TEST(IntrinsicDelaunay, NonDelaunayGridNeedsFlips) {
  for (const double delta : {0x1p-4, 0x1p-30, 0x1p-51}) {
    SCOPED_TRACE(delta);
    IndexedMesh g = rectangle_grid(6, 5, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
    // Square (2, 2) (even: diagonal from (2, 2) to (3, 3)); move its corner
    // (3, 2), opposite the diagonal, towards the diagonal's middle.
    Vec3& b = g.positions[3 * 6 + 2];
    ASSERT_EQ(b, Vec3(3, 2, 0));
    b.x() -= delta;
    ASSERT_LT(b.x(), 3.0);
    const auto in = build(g);
    std::size_t nld = 0;
    for (std::uint32_t i = 0; i < in.mesh.num_edges(); ++i) {
      if (!in.mesh.is_boundary(Edge(i))) nld += oracle_sign(in.mesh, in.positions, Edge(i)) < 0;
    }
    ASSERT_GT(nld, 0u);
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    EXPECT_TRUE(r.converged());
    EXPECT_GT(r.flips, 0u);
    EXPECT_EQ(r.nld_edges_remaining, 0u);
    expect_all_delaunay(r.triangulation);
    // The flipped edges are no longer input edges; the rest still are.
    std::size_t flipped = 0;
    for (const char is_input : r.triangulation.is_input_edge.raw()) flipped += is_input == 0;
    EXPECT_GT(flipped, 0u);
    EXPECT_LE(flipped, r.flips);
  }
}

// On the input triangulation the intrinsic predicate is the exact one of the
// positions, whatever the rounding of the lengths: grids jittered at the ulp
// level (ties broken both ways by a hair) and generated non-Delaunay meshes.
TEST(IntrinsicDelaunay, InputSignEqualsExactOracle) {
  std::vector<test::MeshWithPositions> meshes;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    meshes.push_back(
        build(rectangle_grid(8, 7, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 0x1p-52, seed)));
    meshes.push_back(
        build(rectangle_grid(8, 7, Vec3(0, 0, 0), Vec3(1, 2, 2), Vec3(2, 1, -2), 0x1p-50, seed)));
    for (const FamilyCase& c : small_families(seed))
      meshes.push_back(build(generate(c.family, c.options)));
  }
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const auto& in = meshes[k];
    const IntrinsicTriangulation tri{in.mesh, edge_lengths(in.mesh, in.positions), in.positions,
                                     EdgeData<char>(in.mesh.num_edges(), 1)};
    bool delaunay = true;
    for (std::uint32_t i = 0; i < in.mesh.num_edges(); ++i) {
      const Edge e(i);
      if (in.mesh.is_boundary(e)) continue;
      const int expected = oracle_sign(in.mesh, in.positions, e);
      EXPECT_EQ(static_cast<int>(intrinsic_delaunay_sign(tri, e)), expected)
          << "mesh " << k << " edge " << i;
      delaunay = delaunay && expected >= 0;
    }
    EXPECT_EQ(intrinsic_delaunay(in.mesh, in.positions).flips == 0, delaunay) << "mesh " << k;
  }
}

TEST(IntrinsicDelaunay, MaxFlipsIsReported) {
  const auto in = build(generate(Family::planar_random, {.seed = 1, .resolution = 60}));
  const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions, {.max_flips = 3});
  EXPECT_EQ(r.status, IntrinsicStatus::max_flips_reached);
  EXPECT_EQ(r.flips, 3u);
  EXPECT_STREQ(to_string(r.status), "max_flips_reached");
  // Continuing from the partial result converges and keeps the metric; the
  // positions and input-edge marks travel with it.
  EXPECT_EQ(r.triangulation.positions.size(), in.mesh.num_vertices());
  EXPECT_EQ(r.triangulation.is_input_edge.size(), in.mesh.num_edges());
  const IntrinsicReport rest = intrinsic_delaunay(r.triangulation);
  EXPECT_TRUE(rest.converged());
  expect_metric_ok(rest.triangulation);
}

TEST(IntrinsicDelaunay, PositionCountThrows) {
  test::expect_position_count_errors(
      test::diamond(0.5), [](HalfedgeMesh& m, Positions& p) { (void)intrinsic_delaunay(m, p); });
  test::expect_position_count_errors(
      test::diamond(0.5), [](HalfedgeMesh& m, Positions& p) { (void)edge_lengths(m, p); });
  // A triangulation whose parts disagree in size.
  test::expect_position_count_errors(test::diamond(0.5), [](HalfedgeMesh& m, Positions& p) {
    (void)intrinsic_delaunay(IntrinsicTriangulation{m, EdgeData<double>(m.num_edges(), 1.0), p,
                                                    EdgeData<char>(m.num_edges(), 1)});
  });
  const test::MeshWithPositions b = build(test::diamond(0.5));
  const EdgeData<double> len = edge_lengths(b.mesh, b.positions);
  EdgeData<double> short_len = len;
  short_len.raw().pop_back();
  EXPECT_THROW((void)intrinsic_delaunay(IntrinsicTriangulation{b.mesh, short_len}), InputError);
  EXPECT_THROW((void)intrinsic_delaunay(IntrinsicTriangulation{
                   b.mesh, len, b.positions, EdgeData<char>(b.mesh.num_edges() - 1, 1)}),
               InputError);
  EXPECT_THROW((void)intrinsic_delaunay(
                   IntrinsicTriangulation{b.mesh, len, {}, EdgeData<char>(b.mesh.num_edges(), 1)}),
               InputError);
  // Lengths only, and lengths with positions and marks: both accepted (the
  // diamond's one interior edge is not Delaunay).
  EXPECT_EQ(intrinsic_delaunay(IntrinsicTriangulation{b.mesh, len}).flips, 1u);
  EXPECT_EQ(intrinsic_delaunay(IntrinsicTriangulation{b.mesh, len, b.positions,
                                                      EdgeData<char>(b.mesh.num_edges(), 1)})
                .flips,
            1u);
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Coordinates near 2^±600: squared lengths leave the double range. The flips
// must be the unscaled ones and the lengths the unscaled ones, scaled, bit
// for bit (before, edge_lengths overflowed to inf and nothing was flipped).
TEST(IntrinsicDelaunay, PowerOfTwoScalingGivesTheSameTriangulation) {
  for (const Family f : all_families()) {
    const IndexedMesh in = generate(f, {.seed = 2});
    const auto base = test::build(in);
    const IntrinsicReport r0 = intrinsic_delaunay(base.mesh, base.positions);
    for (const int k : {-600, 600}) {
      IndexedMesh s = in;
      for (Vec3& p : s.positions)
        for (int i = 0; i < 3; ++i) p[i] = std::ldexp(p[i], k);
      const auto m = test::build(s);
      const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
      SCOPED_TRACE(std::string(to_string(f)) + " 2^" + std::to_string(k));
      EXPECT_EQ(r.flips, r0.flips);
      EXPECT_EQ(r.status, r0.status);
      EXPECT_EQ(r.nld_edges_remaining, 0u);
      ASSERT_EQ(r.triangulation.mesh.triangles(), r0.triangulation.mesh.triangles());
      std::size_t differ = 0;
      for (std::size_t e = 0; e < r.triangulation.lengths.size(); ++e)
        differ +=
            r.triangulation.lengths.raw()[e] != std::ldexp(r0.triangulation.lengths.raw()[e], k);
      EXPECT_EQ(differ, 0u);
    }
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Found by fuzz_make_delaunay: a planar mesh with two vertices an ulp apart
// (0 and 2), where a flip's new edge gets a rounded length just past a tie.
// The run used to say "converged" with that edge not Delaunay; the status
// must agree with the final exact scan.
TEST(IntrinsicDelaunay, StatusAgreesWithTheFinalScan) {
  IndexedMesh in;
  in.positions = {{0.10041159391403198, 0.9365730285644531, 0},
                  {0, 1, 0},
                  {0.100411593914032, 0.9365730285644531, 0},
                  {0.3566650152206421, 0.7651185989379883, 0},
                  {0.3417970538139343, 0.20840305089950562, 0},
                  {0.3566650152206421, 0.44712281227111816, 0},
                  {0.7752043008804321, 0.6682678461074829, 0},
                  {0.9083794355392456, 0.4528752565383911, 0},
                  {1, 0, 0},
                  {1, 1, 0}};
  in.triangles = {{3, 2, 0}, {2, 1, 0}, {4, 6, 5}, {5, 3, 0}, {0, 4, 5}, {3, 5, 6}, {2, 3, 6},
                  {1, 2, 6}, {0, 8, 4}, {4, 8, 6}, {8, 7, 6}, {7, 8, 9}, {6, 7, 9}, {1, 6, 9}};
  ASSERT_EQ(std::nextafter(in.positions[0].x(), 1.0), in.positions[2].x());
  const auto m = test::build(in);
  const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
  std::size_t nld = 0;
  for (std::uint32_t e = 0; e < r.triangulation.mesh.num_edges(); ++e)
    nld += intrinsic_delaunay_sign(r.triangulation, Edge(e)) == Sign::negative;
  EXPECT_EQ(r.nld_edges_remaining, nld);
  EXPECT_EQ(r.converged(), nld == 0) << to_string(r.status);
  if (nld > 0) {
    EXPECT_EQ(r.status, IntrinsicStatus::nld_edges_remain);
    EXPECT_STREQ(to_string(r.status), "nld_edges_remain");
  }
}

}  // namespace
}  // namespace delmesh

// From the review of 7f84b7a (the new length as sqrt(n^2 + h^2) / 2ab): a
// flip's new length against the exact flipped length of the five stored
// lengths it is computed from, on flat, capped, needle and nearly coincident
// quads, at scales across the double range; power-of-two scaling on either
// side of flipped_length's 2^-100 and 2^100 switches.

namespace delmesh {
namespace {

// The exact length of [c, d] for the quad (a, b, c), (b, a, d) with these side
// lengths (each triangle's area 0 where its sides violate the triangle
// inequality): sqrt(n^2 + (sqrt(P1) + sqrt(P2))^2) / (2 ab), n the exact
// (ca^2 - bc^2) - (ad^2 - db^2), P Heron's product (16 area^2), in 1200 bits.
double exact_flipped_length(double ab, double bc, double ca, double ad, double db) {
  const auto heron16 = [](double x, double y, double z) {
    const mpq_class a(x), b(y), c(z);
    const mpq_class p = (a + b + c) * (b + c - a) * (a - b + c) * (a + b - c);
    return p > 0 ? p : mpq_class(0);
  };
  const mpq_class qca(ca), qbc(bc), qad(ad), qdb(db);
  const mpq_class n = (qca * qca - qbc * qbc) - (qad * qad - qdb * qdb);
  constexpr int kBits = 1200;
  const mpf_class s =
      sqrt(mpf_class(heron16(ab, bc, ca), kBits)) + sqrt(mpf_class(heron16(ab, ad, db), kBits));
  const mpf_class l = sqrt(mpf_class(n * n, kBits) + s * s) / (2 * mpf_class(ab, kBits));
  // mpf_get_d truncates; the reference is within an ulp, far inside the bound.
  return l.get_d();
}

// Quads unfolded in the xy plane, a = (0, 0), b = (1, 0), c above and d below.
struct Quad {
  double cx, cy, dx, dy;
};
Quad random_quad(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double t = std::pow(10.0, -15.0 * u(rng) - 1.0);  // 1e-16 .. 1e-1
  switch (kind) {
    case 0:  // flat: both apexes near the diagonal
      return {u(rng), t * u(rng), u(rng), -t * u(rng)};
    case 1: {  // nearly coincident apexes on the diagonal
      const double x = 0.01 + 0.98 * u(rng);
      return {x, t * u(rng), x + t * (2 * u(rng) - 1), -t * u(rng)};
    }
    case 2:  // both apexes near b
      return {1 + t * (2 * u(rng) - 1), t * u(rng), 1 + t * (2 * u(rng) - 1), -t * u(rng)};
    case 3:  // a cap: c near the segment, d well below
      return {0.01 + 0.98 * u(rng), t, 0.2 + 0.6 * u(rng), -0.1 - 0.4 * u(rng)};
    case 4:  // one needle along ab, the other fat
      return {u(rng), t, 0.2 + 0.6 * u(rng), -0.2 - 0.3 * u(rng)};
    default: {
      // c on the perpendicular bisector, at most 1/(8F) above ab (its angle
      // near 180 degrees), d on it at F below: ab is flipped though ad and db
      // are up to 10^150 times longer, and ab |cd| (2^-450 and less of the
      // largest side squared) underflows a sum of squares. (Past about 2^500
      // the needle (ab, ad, db) itself loses its area in heron(), whose
      // scaling by the largest side leaves the product of four sums
      // subnormal: a separate, older limit.)
      const double lf = 1 + 149 * u(rng);
      return {0.5, std::pow(10.0, -lf - 1 - 99 * u(rng)), 0.5, -std::pow(10.0, lf)};
    }
  }
}

// For the five lengths of [a, b], [b, c], [c, a], [a, d], [d, b]: a flipped
// length rounded from the stored lengths carries the rounding of their
// squares, some u max^2 / ab in its x part (u = 2^-53), and a few u of itself
// elsewhere. A wrong formula (a sign, a factor, a lost term, an under- or
// overflowed square) is off by a fraction of the length itself.
TEST(IntrinsicDelaunay, NewLengthIsTheExactOneWithinItsRoundingBound) {
  std::mt19937_64 rng(977);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int flipped = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int kind = trial % 6;
    const Quad q = random_quad(rng, kind);
    // Scales from 2^-1000 to 2^1000, powers of two and not (kind 5: with
    // every coordinate of a magnitude in [2^-1000, 2^1000]).
    const double lo = kind == 5 ? -1000 - std::log2(q.cy) : -1000;
    const double hi = kind == 5 ? 1000 + std::log2(q.cy) : 1000;
    const int k = static_cast<int>(std::lround(lo + (hi - lo) * u(rng)));
    const double scale = std::ldexp(trial % 2 == 0 ? 1.0 : 1.0 + u(rng), k);
    const IndexedMesh quad{{Vec3(0, 0, 0), Vec3(scale, 0, 0), Vec3(q.cx * scale, q.cy * scale, 0),
                            Vec3(q.dx * scale, q.dy * scale, 0)},
                           {{0, 1, 2}, {1, 0, 3}}};
    const auto in = test::build(quad);
    const EdgeData<double> len = edge_lengths(in.mesh, in.positions);
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> by_ends;
    for (std::uint32_t e = 0; e < in.mesh.num_edges(); ++e) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(e), 0);
      const std::uint32_t v = in.mesh.tail(h).idx(), w = in.mesh.tip(h).idx();
      by_ends[{std::min(v, w), std::max(v, w)}] = len[Edge(e)];
    }
    const double ab = by_ends[{0, 1}], bc = by_ends[{1, 2}], ca = by_ends[{0, 2}],
                 ad = by_ends[{0, 3}], db = by_ends[{1, 3}];
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    const double exact = exact_flipped_length(ab, bc, ca, ad, db);
    // Apexes over the segment ab at angles near 180 degrees (kinds 0, 1, 4,
    // 5) are flipped, unless the stored lengths make both triangles flat
    // with c = d (a new edge of length 0: nld_edges_remain, by design); a
    // cap with d far below, or apexes past b, may already be Delaunay.
    if (r.flips != 1) {
      if (kind == 0 || kind == 1 || kind == 4 || kind == 5) {
        EXPECT_EQ(exact, 0.0) << "trial " << trial << " kind " << kind << " 2^" << k;
      }
      continue;
    }
    ++flipped;
    const double big = std::max({ab, bc, ca, ad, db});
    const double bound = 0x1p-53 * (8 * (big / ab) * big + 16 * exact) + 0x1p-1074;
    for (std::uint32_t e = 0; e < r.triangulation.mesh.num_edges(); ++e) {
      if (r.triangulation.is_input_edge[Edge(e)]) continue;
      const double got = r.triangulation.lengths[Edge(e)];
      EXPECT_TRUE(std::isfinite(got) && got >= 0) << "trial " << trial;
      // Kind 5: ca = bc and ad = db exactly, so n = 0 and only the areas
      // (a few ulps) and the last steps round.
      if (kind == 5) {
        EXPECT_NEAR(got, exact, 1e-12 * exact)
            << "trial " << trial << " 2^" << k << std::hexfloat << " lengths " << ab << " " << bc
            << " " << ca << " " << ad << " " << db;
      }
      EXPECT_LE(std::abs(got - exact), bound)
          << "trial " << trial << " kind " << kind << std::hexfloat << " lengths " << ab << " "
          << bc << " " << ca << " " << ad << " " << db << " got " << got << " exact " << exact;
    }
  }
  EXPECT_GT(flipped, 2500);
}

// Power-of-two scalings that move a mesh's lengths across 2^-100 and 2^100
// (where flipped_length switches from its unscaled arithmetic to scaling the
// sides) and far out: the same flips and triangles, and each length the
// unscaled one times 2^k, bit for bit, wherever the positions scale exactly.
TEST(IntrinsicDelaunay, PowerOfTwoScalingAcrossTheSwitches) {
  for (const Family f : all_families()) {
    for (const std::uint64_t seed : {1u}) {
      for (const double noise : {-1.0, 1.0}) {
        const IndexedMesh in = generate(f, {.seed = seed, .noise = noise});
        const auto base = test::build(in);
        const IntrinsicReport r0 = intrinsic_delaunay(base.mesh, base.positions);
        for (const int k : {-1000, -900, -700, -300, -150, -101, -99, -60, 60, 99, 101, 150, 300,
                            700, 900, 1000}) {
          IndexedMesh s = in;
          bool exact = true;
          for (Vec3& p : s.positions) {
            for (int i = 0; i < 3; ++i) {
              const double x = std::ldexp(p[i], k);
              exact = exact && std::ldexp(x, -k) == p[i] && std::isfinite(x);
              p[i] = x;
            }
          }
          if (!exact) continue;
          const auto m = test::build(s);
          const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
          SCOPED_TRACE(std::string(to_string(f)) + " seed " + std::to_string(seed) + " noise " +
                       std::to_string(noise) + " 2^" + std::to_string(k));
          EXPECT_EQ(r.flips, r0.flips);
          EXPECT_EQ(r.status, r0.status);
          EXPECT_EQ(r.ties, r0.ties);
          ASSERT_EQ(r.triangulation.mesh.triangles(), r0.triangulation.mesh.triangles());
          std::size_t differ = 0;
          for (std::size_t e = 0; e < r.triangulation.lengths.size(); ++e) {
            const double want = std::ldexp(r0.triangulation.lengths.raw()[e], k);
            if (!std::isnormal(want)) continue;
            differ += r.triangulation.lengths.raw()[e] != want;
          }
          EXPECT_EQ(differ, 0u);
        }
      }
    }
  }
}

// Two flat quads with nearly coincident apexes (found by the review of
// 7f84b7a, by a random search): each is flipped by the exact predicate on
// the positions, and the exact flipped length of the stored lengths is
// positive, but (ca^2 - bc^2) - (ad^2 - db^2) rounded to 0 and the flip was
// refused: nld_edges_remain, where 23619db converged with one flip (whose
// layout failed so on other quads, about 20 times as often). n is now
// (ca - ad)(ca + ad) - (bc - db)(bc + db).
TEST(IntrinsicDelaunay, NearlyCoincidentApexesGetAPositiveLength) {
  const std::vector<std::vector<Vec3>> quads = {
      {Vec3(0, 0, 0), Vec3(0.0078125, 0, 0),
       Vec3(0.00061380815061067148, 3.6145031335720653e-20, 0),
       Vec3(0.00061380815061067159, -8.8568020373732453e-20, 0)},
      {Vec3(0, 0, 0), Vec3(2.9103830456733704e-11, 0, 0),
       Vec3(1.0590625602050418e-11, 3.7953429999784921e-27, 0),
       Vec3(1.0590625602050416e-11, -1.1616508525503081e-25, 0)}};
  for (const auto& p : quads) {
    const auto in = test::build(IndexedMesh{p, {{0, 1, 2}, {1, 0, 3}}});
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    EXPECT_EQ(r.status, IntrinsicStatus::converged);
    EXPECT_EQ(r.flips, 1u);
    EXPECT_EQ(r.nld_edges_remaining, 0u);
    for (std::uint32_t e = 0; e < r.triangulation.mesh.num_edges(); ++e) {
      EXPECT_GT(r.triangulation.lengths[Edge(e)], 0.0);
    }
  }
}

// Every face a flip made must keep a metric: its three stored lengths satisfy
// the triangle inequality, to within the rounding of the sums (a few ulps);
// and the status agrees with an exact scan of the result. (A face of input
// edges has the input's rounded lengths, which a needle can already leave a
// few ulps short.)
void expect_a_metric_and_an_honest_status(const IntrinsicReport& r) {
  const IntrinsicTriangulation& t = r.triangulation;
  for (std::uint32_t f = 0; f < t.mesh.num_faces(); ++f) {
    const Halfedge h0 = t.mesh.halfedge(Face(f)), h1 = t.mesh.next(h0), h2 = t.mesh.next(h1);
    const Edge e0 = HalfedgeMesh::edge(h0), e1 = HalfedgeMesh::edge(h1),
               e2 = HalfedgeMesh::edge(h2);
    if (t.is_input_edge[e0] && t.is_input_edge[e1] && t.is_input_edge[e2]) continue;
    const double a = t.lengths[e0], b = t.lengths[e1], c = t.lengths[e2];
    constexpr double kUlps = 1 + 0x1p-50;
    EXPECT_TRUE(a <= (b + c) * kUlps && b <= (a + c) * kUlps && c <= (a + b) * kUlps)
        << "face " << f << ": " << a << " " << b << " " << c;
  }
  std::size_t nld = 0;
  for (std::uint32_t e = 0; e < t.mesh.num_edges(); ++e)
    nld += intrinsic_delaunay_sign(t, Edge(e)) == Sign::negative;
  EXPECT_EQ(r.nld_edges_remaining, nld);
  EXPECT_EQ(r.converged(), nld == 0) << to_string(r.status);
}

// From a review: open fans of needles (sides from 1e-20 to 1). Where two long
// sides of a quad agree to an ulp, the unfolding cancels, and a new length
// came out a thousand times too short: the flip made a face whose lengths
// are no triangle, and the run said "converged". The new length is now kept
// where both new faces are triangles.
TEST(IntrinsicDelaunay, NeedleFansKeepTheTriangleInequality) {
  {
    IndexedMesh in;
    in.positions = {{0x0p+0, 0x0p+0, 0x0p+0},
                    {0x1.c1b180ba69fd6p-57, 0x0p+0, -0x1.0a4935a2211d1p-63},
                    {0x1.ae4b4e03ae089p-6, 0x1.14b209547eda5p-4, 0x1.878f87a548a1fp-5},
                    {-0x1.b347cc284ea25p-2, 0x1.8eb91e6b4e7e3p-2, -0x1.541a79fe62205p-3},
                    {-0x1.4cfa75b31ec01p-67, -0x1.48a0a2c09e4abp-68, -0x1.ae28b3003c43ap-69},
                    {0x1.ff69e7d57f172p-28, -0x1.6be60f6094e03p-24, 0x1.445b812f8725ap-25}};
    in.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
    const auto m = test::build(in);
    SCOPED_TRACE("the review's fan");
    expect_a_metric_and_an_honest_status(intrinsic_delaunay(m.mesh, m.positions));
  }
  for (const std::uint32_t faces : {4u, 6u, 8u, 12u}) {
    for (std::uint64_t seed = 1; seed <= 1500; ++seed) {
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> radius(0.2, 1.0), height(-0.5, 0.5), exponent(-20, 0);
      IndexedMesh in;
      in.positions.push_back({0, 0, 0});
      for (std::uint32_t i = 0; i <= faces; ++i) {
        const double angle = 6.0 * i / (faces + 1);  // below 2 pi: an open fan
        const double r = radius(rng);
        in.positions.push_back(std::pow(10.0, exponent(rng)) *
                               Vec3(r * std::cos(angle), r * std::sin(angle), height(rng)));
      }
      for (std::uint32_t i = 1; i <= faces; ++i) in.triangles.push_back({0, i, i + 1});
      const auto m = test::build(in);
      const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
      SCOPED_TRACE(::testing::Message() << faces << " faces, seed " << seed);
      expect_a_metric_and_an_honest_status(r);
      if (::testing::Test::HasFailure()) return;
    }
  }
}

// The in-circle determinant of incircle_det() over the sum of the absolute
// values of its terms: a relative measure, 0 for cocircular points. In
// doubles first (their error is below 1e-15 of the sum), rationals near 0.
double incircle_relative(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  {
    const Vec3 p = a - d, q = b - d, r = c - d;
    const double pl = p.x() * p.x() + p.y() * p.y(), ql = q.x() * q.x() + q.y() * q.y(),
                 rl = r.x() * r.x() + r.y() * r.y();
    const double det = p.x() * (q.y() * rl - ql * r.y()) - p.y() * (q.x() * rl - ql * r.x()) +
                       pl * (q.x() * r.y() - q.y() * r.x());
    const double sum = std::abs(p.x()) * (std::abs(q.y()) * rl + ql * std::abs(r.y())) +
                       std::abs(p.y()) * (std::abs(q.x()) * rl + ql * std::abs(r.x())) +
                       pl * (std::abs(q.x()) * std::abs(r.y()) + std::abs(q.y()) * std::abs(r.x()));
    if (std::abs(det / sum) > 1e-12) return det / sum;
  }
  mpq_class sum;
  const mpq_class det = incircle_det(a, b, c, d, &sum);
  return mpq_class(det / sum).get_d();
}

IndexedMesh parabola_fan(std::uint32_t n) {
  IndexedMesh in;
  const double step = 2.0 / (n - 1);  // as numpy's linspace(-1, 1, n)
  for (std::uint32_t i = 0; i < n; ++i) {
    const double x = i + 1 == n ? 1.0 : i * step - 1.0;
    in.positions.push_back({x, x * x, 0.0});
  }
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    const bool ccw = orient2d_exact(in.positions[0], in.positions[i], in.positions[i + 1]) > 0;
    in.triangles.push_back(ccw ? Triangle{0, i, i + 1} : Triangle{0, i + 1, i});
  }
  return in;
}

// From a review: points of the parabola y = x^2 on [-1, 1], fanned from the
// first. Three consecutive points are nearly collinear, and the points come
// in pairs nearly symmetric about x = 0, so many quads are within rounding of
// cocircular (an isosceles trapezoid, up to the rounding of the
// coordinates): a flip's new edge, of a rounded length, came out NLD too, and
// nothing flipped it (flipping it again only flips it back), so the run
// ended nld_edges_remain (n = 100: 2373 flips, one NLD edge; 400 and 1000:
// three and four; 500 happened to converge). A new edge now gets the largest
// length within the rounding bound at which it is Delaunay.
// The planar convex input's intrinsic Delaunay triangulation is a planar
// Delaunay triangulation: checked by the exact oracles (on the positions for
// input quads, else on the stored lengths) and by empty circumcircles on the
// positions, up to the near-ties.
TEST(IntrinsicDelaunay, ParabolaFanConvergesToTheDelaunayTriangulation) {
  for (const std::uint32_t n : {100u, 400u, 500u, 1000u}) {
    SCOPED_TRACE(::testing::Message() << "n = " << n);
    const IndexedMesh fan = parabola_fan(n);
    const auto in = build(fan);
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    EXPECT_TRUE(r.converged()) << to_string(r.status) << ", " << r.nld_edges_remaining << " NLD";
    EXPECT_EQ(r.unflippable, 0u);
    const IntrinsicTriangulation& t = r.triangulation;
    const HalfedgeMesh& m = t.mesh;
    EXPECT_TRUE(validate(m).ok()) << validate(m).to_string();  // planar: still simplicial
    expect_metric_ok(t);
    for (std::uint32_t i = 0; i < m.num_edges(); ++i) {
      const Edge e(i);
      if (m.is_boundary(e)) continue;
      // The predicate's reading: the positions if the quad's five edges are
      // input edges, else the stored lengths.
      const Halfedge h = HalfedgeMesh::halfedge(e, 0), t0 = HalfedgeMesh::twin(h);
      bool input_quad = t.is_input_edge[e] != 0;
      for (const Halfedge s : {m.next(h), m.next(m.next(h)), m.next(t0), m.next(m.next(t0))})
        input_quad = input_quad && t.is_input_edge[HalfedgeMesh::edge(s)];
      EXPECT_GE(input_quad ? oracle_sign(m, in.positions, e) : lengths_sign_oracle(t, e), 0)
          << "edge " << i;
      const double d = (in.positions[m.tip(h)] - in.positions[m.tail(h)]).norm();
      EXPECT_NEAR(t.lengths[e], d, 1e-12 * d) << "edge " << i;
    }
    for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
      const auto v = m.face_vertices(Face(f));
      const Vec3 &a = in.positions[v[0]], &b = in.positions[v[1]], &c = in.positions[v[2]];
      ASSERT_EQ(orient2d_exact(a, b, c), 1) << "face " << f;
      for (std::uint32_t k = 0; k < m.num_vertices(); ++k) {
        if (Vertex(k) == v[0] || Vertex(k) == v[1] || Vertex(k) == v[2]) continue;
        // Strictly inside by at most the rounding of the coordinates: the
        // near-ties above (about 3e-17 at most), decided by the stored
        // lengths, not the positions.
        EXPECT_LE(incircle_relative(a, b, c, in.positions[Vertex(k)]), 1e-15)
            << "vertex " << k << " inside the circumcircle of face " << f;
      }
    }
  }
}

}  // namespace
}  // namespace delmesh
