// mesh_geometry: angles, areas, normals and the Delaunay test on a mesh, the
// split that keeps positions in sync, and the unfolded crossing point of
// Figure 6, each against a reference computed here another way (side lengths,
// exact rationals, Heron's formula).

#include "delmesh/geometry/mesh_geometry.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::build;

// Edge [a, b] of the mesh, or an invalid edge.
Edge edge_between(const HalfedgeMesh& m, std::uint32_t a, std::uint32_t b) {
  const Halfedge h = m.find_halfedge(Vertex(a), Vertex(b));
  return h.is_valid() ? HalfedgeMesh::edge(h) : Edge();
}

// The quad around interior edge e as the library names it: p = tail of
// halfedge(e, 0), q its tip, u opposite in p's face, v in the twin's face.
struct QuadView {
  Vec3 p, q, u, v;
};
QuadView quad_of(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  return {pos[m.tail(h)], pos[m.tip(h)], pos[m.tip(m.next(h))], pos[m.tip(m.next(t))]};
}

// Four points as the two-face mesh (p, q, u), (q, p, v) around [p, q].
test::MeshWithPositions quad_mesh(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  return build(IndexedMesh{{p, q, u, v}, {{0, 1, 2}, {1, 0, 3}}});
}

// Reference crossing parameter by unfolding from side lengths only (law of
// cosines): u' and v' on opposite sides of p' = (0, 0), q' = (L, 0), then the
// line through u', v' meets the x axis at x; t = x / L. Long double.
long double reference_crossing(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  using LD = long double;
  auto d2 = [](const Vec3& a, const Vec3& b) {
    LD s = 0;
    for (int i = 0; i < 3; ++i) {
      const LD d = static_cast<LD>(a[i]) - static_cast<LD>(b[i]);
      s += d * d;
    }
    return s;
  };
  const LD l2 = d2(p, q), l = std::sqrt(l2);
  auto unfold = [&](const Vec3& w) {
    const LD x = (d2(p, w) - d2(q, w) + l2) / (2 * l);
    return std::pair<LD, LD>(x, std::sqrt(std::max<LD>(0, d2(p, w) - x * x)));
  };
  const auto [ux, uy] = unfold(u);
  const auto [vx, vy_abs] = unfold(v);
  const LD vy = -vy_abs;
  // Point on u'v' with y = 0.
  const LD s = uy / (uy - vy);
  return (ux + s * (vx - ux)) / l;
}

// --- unfolded_crossing_parameter -------------------------------------------------

// A planar convex quad: the parameter is where the diagonals really cross,
// computed in exact rationals in the plane and then mapped into 3D by an
// orthonormal frame.
std::string input_error(const IndexedMesh& in) {
  const auto m = test::build(in);
  try {
    validate_input(m.mesh, m.positions);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

// Zero area exactly, not nearly: one ulp off the line is a proper face.
TEST(ValidateInput, RefusesExactlyTheZeroAreaFaces) {
  const Vec3 a(0.1, 0.2, 0.3), b(1.7, 2.9, 4.1);
  const Vec3 on = a + 0.5 * (b - a);  // rounded, so maybe off the line: decide exactly
  for (double dy : {0.0, std::numeric_limits<double>::epsilon(), -1e-300}) {
    IndexedMesh in{{a, b, Vec3(on.x(), on.y() + dy, on.z())}, {{0, 1, 2}}};
    const bool zero = collinear(in.positions[0], in.positions[1], in.positions[2]);
    const std::string err = input_error(in);
    EXPECT_EQ(!err.empty(), zero) << dy << ": " << err;
  }
  // A strip on one line, the same strip lifted by 1e-300, coincident corners.
  EXPECT_NE(input_error(test::collinear_strip(5))
                .find("face 0 (vertices 0, 1, 6; counting from 0)"
                      " is degenerate (zero area): its vertices "
                      "lie on one line"),
            std::string::npos);
  EXPECT_EQ(input_error(test::collinear_strip(5, 1e-300)), "");
  IndexedMesh twin = test::diamond(0.5);
  twin.positions[3] = twin.positions[1];
  EXPECT_NE(input_error(twin).find("two of its vertices have the same position"),
            std::string::npos);
  IndexedMesh nan = test::diamond(0.5);
  nan.positions[2].z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(input_error(nan).find("vertex 2 (counting from 0) has a non-finite coordinate"),
            std::string::npos);
  EXPECT_EQ(input_error(test::diamond(0.5)), "");
}

TEST(UnfoldedCrossing, PlanarConvexQuadIsTheIntersectionOfTheDiagonals) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // 2D points: p, q on the x-axis-ish, u above, v below the line pq; keep
    // only strictly convex quads (the diagonals cross inside both).
    const Eigen::Vector2d p(unit(rng) - 1.5, unit(rng) * 0.3), q(unit(rng) + 1.5, unit(rng) * 0.3);
    const Eigen::Vector2d u(unit(rng) * 1.4, 0.1 + std::abs(unit(rng)) * 2);
    const Eigen::Vector2d v(unit(rng) * 1.4, -0.1 - std::abs(unit(rng)) * 2);
    // Exact: p + t (q - p) = u + s (v - u), by Cramer in rationals.
    const mpq_class px(p.x()), py(p.y()), qx(q.x()), qy(q.y()), ux(u.x()), uy(u.y()), vx(v.x()),
        vy(v.y());
    const mpq_class ax = qx - px, ay = qy - py, bx = ux - vx, by = uy - vy, cx = ux - px,
                    cy = uy - py;
    const mpq_class det = ax * by - ay * bx;
    if (sgn(det) == 0) continue;
    const mpq_class t = (cx * by - cy * bx) / det, s = (ax * cy - ay * cx) / det;
    if (!(t > 0 && t < 1 && s > 0 && s < 1)) continue;  // not strictly convex
    // Either the plane z = 0 itself (exact) or a rotated copy in 3D.
    for (bool rotated : {false, true}) {
      Vec3 e1(1, 0, 0), e2(0, 1, 0), o(0, 0, 0);
      if (rotated) {
        e1 = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
        e2 = e1.cross(Vec3(unit(rng), unit(rng), unit(rng))).normalized();
        o = Vec3(unit(rng), unit(rng), unit(rng)) * 10;
      }
      auto lift = [&](const Eigen::Vector2d& x) { return Vec3(o + x.x() * e1 + x.y() * e2); };
      auto m = quad_mesh(lift(p), lift(q), lift(u), lift(v));
      const Edge e = edge_between(m.mesh, 0, 1);
      const double got = unfolded_crossing_parameter(m.mesh, m.positions, e);
      // The parameter is measured from tail(halfedge(e, 0)).
      const bool from_p = m.mesh.tail(HalfedgeMesh::halfedge(e, 0)) == Vertex(0);
      const double expected = from_p ? t.get_d() : 1.0 - t.get_d();
      ASSERT_NEAR(got, expected, rotated ? 1e-12 : 4e-15) << "trial " << trial;
    }
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// Random NLD quads in 3D (folded): the parameter matches the side-length
// unfolding, and the split there cuts [p, q] into two locally Delaunay edges
// (Figure 6: in the unfolded plane x lies on [u, v], so each half is opposite
// two angles of a triangle), checked by the independent exact test.
TEST(UnfoldedCrossing, SplitOfFoldedNldQuadGivesTwoLocallyDelaunayHalves) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 4000 && checked < 1000; ++trial) {
    const Vec3 p(-1 + 0.3 * unit(rng), 0.2 * unit(rng), 0.2 * unit(rng));
    const Vec3 q(1 + 0.3 * unit(rng), 0.2 * unit(rng), 0.2 * unit(rng));
    // u and v around the axis at random angles (the fold) and distances.
    auto around = [&] {
      const double ang = std::numbers::pi * unit(rng), r = 0.05 + 0.9 * std::abs(unit(rng));
      return Vec3(0.8 * unit(rng), r * std::cos(ang), r * std::sin(ang));
    };
    const Vec3 u = around(), v = around();
    auto m = quad_mesh(p, q, u, v);
    const Edge e = edge_between(m.mesh, 0, 1);
    if (test::independent_delaunay_sign(m.mesh, m.positions, e) >= 0) continue;  // LD: skip
    ++checked;
    const QuadView k = quad_of(m.mesh, m.positions, e);
    const double t = unfolded_crossing_parameter(m.mesh, m.positions, e);
    ASSERT_GT(t, 0.0);
    ASSERT_LT(t, 1.0);
    ASSERT_NEAR(t, static_cast<double>(reference_crossing(k.p, k.q, k.u, k.v)), 1e-9)
        << "trial " << trial;
    const Vec3 x = k.p + t * (k.q - k.p);
    const std::size_t nv = m.mesh.num_vertices();
    const Halfedge h = split_edge(m.mesh, m.positions, e, x);
    ASSERT_EQ(m.mesh.tip(h).idx(), nv);
    ASSERT_EQ(std::memcmp(&m.positions[Vertex(static_cast<std::uint32_t>(nv))], &x, sizeof(Vec3)),
              0);
    for (const Vec3* end : {&k.p, &k.q}) {
      // Find the half from x to this endpoint by position.
      Edge half;
      const Halfedge start = m.mesh.halfedge(Vertex(static_cast<std::uint32_t>(nv)));
      Halfedge g = start;
      do {
        if (m.positions[m.mesh.tip(g)] == *end) half = HalfedgeMesh::edge(g);
        g = m.mesh.rotate_cw(g);
      } while (g != start);
      ASSERT_TRUE(half.is_valid());
      EXPECT_GE(test::independent_delaunay_sign(m.mesh, m.positions, half), 0)
          << "trial " << trial << ": half of the split edge is NLD, t = " << t;
    }
  }
  EXPECT_GE(checked, 500);
}

TEST(UnfoldedCrossing, SymmetricFoldedDiamondCrossesAtTheMiddleAndAsymmetricOnesDoNot) {
  // folded_diamond: u, v symmetric about the plane y = 0, so t = 1/2 exactly.
  auto m = build(test::folded_diamond(0.5, 0.3));
  const Edge e = edge_between(m.mesh, 0, 1);
  EXPECT_NEAR(unfolded_crossing_parameter(m.mesh, m.positions, e), 0.5, 1e-15);
  // Move u towards q: the crossing moves towards q as well (measured from p).
  for (double shift : {0.2, 0.4, -0.3}) {
    auto a = quad_mesh(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(shift, 0.5, 0.3), Vec3(0, -0.5, 0.3));
    const Edge ea = edge_between(a.mesh, 0, 1);
    const QuadView k = quad_of(a.mesh, a.positions, ea);
    const double t = unfolded_crossing_parameter(a.mesh, a.positions, ea);
    EXPECT_NEAR(t, static_cast<double>(reference_crossing(k.p, k.q, k.u, k.v)), 1e-12);
    // Unfolded, u' = (shift, r) and v' = (0, -r) with equal heights r: the
    // crossing is at x = shift / 2 on [-1, 1].
    const double x_from_vertex0 = (shift / 2 + 1) / 2;
    const bool from0 = a.mesh.tail(HalfedgeMesh::halfedge(ea, 0)) == Vertex(0);
    EXPECT_NEAR(t, from0 ? x_from_vertex0 : 1 - x_from_vertex0, 1e-12) << shift;
  }
}

// mesh_geometry.h: "if rounding pushes it out, or a face is degenerate, 0.5
// is returned". Library bug (reported): with one degenerate face (u on the
// segment [p, q], height 0) the result is the foot of u instead, so a split
// there lands exactly on u (see make_delaunay's collinear-face test).
TEST(UnfoldedCrossing, DegenerateFaceGivesTheDocumentedMiddle) {
  for (double ux : {1.0, 2.0, 3.5}) {
    SCOPED_TRACE(ux);
    auto m = quad_mesh(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(ux, 0, 0), Vec3(2, -1, 0.5));
    const Edge e = edge_between(m.mesh, 0, 1);
    EXPECT_EQ(unfolded_crossing_parameter(m.mesh, m.positions, e), 0.5);
  }
  // Both faces degenerate: also 0.5.
  auto both = quad_mesh(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0));
  EXPECT_EQ(unfolded_crossing_parameter(both.mesh, both.positions, edge_between(both.mesh, 0, 1)),
            0.5);
}

// --- split_edge --------------------------------------------------------------------

TEST(SplitEdge, KeepsPositionsInSyncForInteriorAndBoundaryEdges) {
  auto m = build(test::fan(5));
  const Positions before = m.positions;
  const std::size_t nv = m.mesh.num_vertices(), ne = m.mesh.num_edges(), nf = m.mesh.num_faces();
  // Interior edge [0, 1]: two faces split.
  const Edge interior = edge_between(m.mesh, 0, 1);
  ASSERT_FALSE(m.mesh.is_boundary(interior));
  const Vertex a = m.mesh.tail(HalfedgeMesh::halfedge(interior, 0));
  const Vec3 x1(0.25, 0.125, 0.0);
  const Halfedge h1 = split_edge(m.mesh, m.positions, interior, x1);
  EXPECT_EQ(m.positions.size(), m.mesh.num_vertices());
  EXPECT_EQ(m.mesh.num_vertices(), nv + 1);
  EXPECT_EQ(m.mesh.num_edges(), ne + 3);
  EXPECT_EQ(m.mesh.num_faces(), nf + 2);
  EXPECT_EQ(m.mesh.tip(h1), Vertex(static_cast<std::uint32_t>(nv)));
  EXPECT_EQ(m.mesh.tail(h1), a);
  EXPECT_EQ(std::memcmp(&m.positions[m.mesh.tip(h1)], &x1, sizeof(Vec3)), 0);
  EXPECT_EQ(test::validation_problems(m.mesh), "");
  // Boundary edge [1, 2]: one face split.
  const Edge boundary = edge_between(m.mesh, 1, 2);
  ASSERT_TRUE(m.mesh.is_boundary(boundary));
  const Vec3 x2 = 0.5 * (m.positions[Vertex(1)] + m.positions[Vertex(2)]);
  const Halfedge h2 = split_edge(m.mesh, m.positions, boundary, x2);
  EXPECT_EQ(m.positions.size(), m.mesh.num_vertices());
  EXPECT_EQ(m.mesh.num_vertices(), nv + 2);
  EXPECT_EQ(m.mesh.num_edges(), ne + 5);
  EXPECT_EQ(m.mesh.num_faces(), nf + 3);
  EXPECT_EQ(m.mesh.tip(h2), Vertex(static_cast<std::uint32_t>(nv + 1)));
  EXPECT_EQ(std::memcmp(&m.positions[m.mesh.tip(h2)], &x2, sizeof(Vec3)), 0);
  EXPECT_TRUE(m.mesh.is_boundary(m.mesh.tip(h2)));
  EXPECT_EQ(test::validation_problems(m.mesh), "");
  // Old vertices keep their positions bit for bit.
  EXPECT_EQ(std::memcmp(m.positions.raw().data(), before.raw().data(), nv * sizeof(Vec3)), 0);
  // A split at a point on the segment keeps the area (planar fan).
  EXPECT_NEAR(surface_area(m.mesh, m.positions), surface_area(build(test::fan(5)).mesh, before),
              1e-15);
}

// --- angles, areas, normals, lengths ----------------------------------------------------

// Heron from the side lengths, long double.
long double heron(const Vec3& a, const Vec3& b, const Vec3& c) {
  const long double x = (b - c).norm(), y = (a - c).norm(), z = (a - b).norm();
  // Kahan's stable form: sort x >= y >= z.
  long double s[3] = {x, y, z};
  std::sort(s, s + 3, std::greater<>());
  const long double A = s[0], B = s[1], C = s[2];
  return 0.25L * std::sqrt(std::max<long double>(
                     0, (A + (B + C)) * (C - (A - B)) * (C + (A - B)) * (A + (B - C))));
}

TEST(MeshGeometry, AreasNormalsAnglesAndLengthsOnRandomTriangles) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 a(unit(rng), unit(rng), unit(rng)), b(unit(rng), unit(rng), unit(rng)),
        c(unit(rng), unit(rng), unit(rng));
    auto m = build(IndexedMesh{{a, b, c}, {{0, 1, 2}}});
    const Face f(0);
    const double area = face_area(m.mesh, m.positions, f);
    const long double ref = heron(a, b, c);
    ASSERT_NEAR(area, static_cast<double>(ref), 1e-13 * (1 + static_cast<double>(ref)));
    EXPECT_DOUBLE_EQ(surface_area(m.mesh, m.positions), area);
    const Vec3 n = face_normal(m.mesh, m.positions, f);
    ASSERT_NEAR(n.norm(), 1.0, 1e-14);
    // Perpendicular to the edges, right-handed with the face order (a, b, c).
    EXPECT_NEAR(n.dot((b - a).normalized()), 0.0, 1e-12);
    EXPECT_NEAR(n.dot((c - a).normalized()), 0.0, 1e-12);
    EXPECT_GT(n.dot((b - a).cross(c - a)), 0.0);
    // Opposite angles: the three angles of the face sum to pi, and each one
    // agrees with the law of cosines.
    double sum = 0;
    Halfedge h = m.mesh.halfedge(f);
    for (int k = 0; k < 3; ++k, h = m.mesh.next(h)) {
      const double ang = opposite_angle(m.mesh, m.positions, h);
      const Vec3& apex = m.positions[m.mesh.tip(m.mesh.next(h))];
      const long double la = (m.positions[m.mesh.tail(h)] - apex).norm(),
                        lb = (m.positions[m.mesh.tip(h)] - apex).norm(),
                        lc = (m.positions[m.mesh.tail(h)] - m.positions[m.mesh.tip(h)]).norm();
      const long double cosine = (la * la + lb * lb - lc * lc) / (2 * la * lb);
      ASSERT_NEAR(ang, static_cast<double>(std::acos(std::clamp<long double>(cosine, -1, 1))),
                  1e-7);
      sum += ang;
    }
    EXPECT_NEAR(sum, std::numbers::pi, 1e-13);
    for (std::uint32_t i = 0; i < 3; ++i) {
      const Halfedge g = HalfedgeMesh::halfedge(Edge(i), 0);
      EXPECT_NEAR(
          edge_length(m.mesh, m.positions, Edge(i)),
          static_cast<double>((m.positions[m.mesh.tip(g)] - m.positions[m.mesh.tail(g)]).norm()),
          1e-15);
    }
  }
}

TEST(MeshGeometry, RightAngleAndDegenerateFaces) {
  // 3-4-5 triangle: the angle opposite the hypotenuse is exactly pi / 2.
  auto m = build(IndexedMesh{{Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 4, 0)}, {{0, 1, 2}}});
  const Halfedge hyp = m.mesh.find_halfedge(Vertex(1), Vertex(2));
  EXPECT_DOUBLE_EQ(opposite_angle(m.mesh, m.positions, hyp), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(face_area(m.mesh, m.positions, Face(0)), 6.0);
  EXPECT_DOUBLE_EQ(edge_length(m.mesh, m.positions, HalfedgeMesh::edge(hyp)), 5.0);
  EXPECT_TRUE(is_locally_delaunay(m.mesh, m.positions, HalfedgeMesh::edge(hyp)));  // a tie
  // Collinear face: zero area, zero normal, angles 0, 0 and pi, never NaN.
  auto d = build(IndexedMesh{{Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(3, 3, 3)}, {{0, 1, 2}}});
  EXPECT_EQ(face_area(d.mesh, d.positions, Face(0)), 0.0);
  EXPECT_EQ(face_normal(d.mesh, d.positions, Face(0)), Vec3::Zero());
  double sum = 0;
  Halfedge h = d.mesh.halfedge(Face(0));
  for (int k = 0; k < 3; ++k, h = d.mesh.next(h)) {
    const double ang = opposite_angle(d.mesh, d.positions, h);
    EXPECT_FALSE(std::isnan(ang));
    sum += ang;
  }
  EXPECT_NEAR(sum, std::numbers::pi, 1e-15);
  // The straight angle (at vertex 1) faces boundary edge [2, 0]: obtuse.
  EXPECT_FALSE(is_locally_delaunay(d.mesh, d.positions, edge_between(d.mesh, 2, 0)));
  EXPECT_TRUE(is_locally_delaunay(d.mesh, d.positions, edge_between(d.mesh, 0, 1)));
  // Coincident vertices: still no NaN.
  auto c = build(IndexedMesh{{Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(0, 0, 0)}, {{0, 1, 2}}});
  EXPECT_EQ(face_normal(c.mesh, c.positions, Face(0)), Vec3::Zero());
  for (Halfedge g = c.mesh.halfedge(Face(0));;) {
    EXPECT_FALSE(std::isnan(opposite_angle(c.mesh, c.positions, g)));
    g = c.mesh.next(g);
    if (g == c.mesh.halfedge(Face(0))) break;
  }
}

// Slivers whose sides differ by factors beyond 1e150 (the cross product's
// square, or the short side's beside the long one, is below the doubles):
// area, normal and angles against long double, whose range holds them.
TEST(MeshGeometry, SliversWithSidesFarApart) {
  for (const auto& [eps, scale] : std::vector<std::pair<double, double>>{
           {1e-160, 1}, {1e-200, 1}, {1e-300, 1}, {1e-200, 1e100}, {1e-250, 1e250}}) {
    SCOPED_TRACE(::testing::Message() << "short side " << eps << ", long side " << scale);
    const Vec3 a(0, 0, 0), b = eps * scale * Vec3(0.3, 0.5, 0.7), c = scale * Vec3(0.9, -0.2, 0.1);
    auto m = build(IndexedMesh{{a, b, c}, {{0, 1, 2}}});
    const long double bx = b.x(), by = b.y(), bz = b.z(), cx = c.x(), cy = c.y(), cz = c.z();
    const long double nx = by * cz - bz * cy, ny = bz * cx - bx * cz, nz = bx * cy - by * cx;
    const long double cross = std::sqrt(nx * nx + ny * ny + nz * nz);
    EXPECT_NEAR(face_area(m.mesh, m.positions, Face(0)), static_cast<double>(0.5L * cross),
                1e-13 * static_cast<double>(0.5L * cross));
    const Vec3 n = face_normal(m.mesh, m.positions, Face(0));
    EXPECT_NEAR(n.x(), static_cast<double>(nx / cross), 1e-13);
    EXPECT_NEAR(n.y(), static_cast<double>(ny / cross), 1e-13);
    EXPECT_NEAR(n.z(), static_cast<double>(nz / cross), 1e-13);
    // The right triangle of legs eps and 1 in the axes, whose differences are
    // exact: the angle at (0, 1, 0) is atan(eps), to within rounding.
    auto r = build(
        IndexedMesh{{Vec3(0, 0, 0), Vec3(eps * scale, 0, 0), Vec3(0, scale, 0)}, {{0, 1, 2}}});
    const double angle =
        opposite_angle(r.mesh, r.positions, r.mesh.find_halfedge(Vertex(0), Vertex(1)));
    EXPECT_NEAR(angle, std::atan(eps), 1e-14 * std::atan(eps));
    EXPECT_NEAR(face_area(r.mesh, r.positions, Face(0)), 0.5 * eps * scale * scale,
                1e-14 * (0.5 * eps * scale * scale));
  }
}

// Random open surfaces (a perturbed fan-triangulated grid): is_locally_delaunay
// agrees with the independent exact sign on every edge, boundary included,
// and the rounded excess has the right sign whenever it is far from zero.
TEST(MeshGeometry, LocallyDelaunayAgreesWithIndependentCheckAndExcessSign) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::size_t nld = 0, ld = 0;
  for (int trial = 0; trial < 40; ++trial) {
    IndexedMesh in;
    const int n = 6;
    const double jitter = trial % 2 ? 0.45 : 0.05;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        in.positions.emplace_back(i + jitter * unit(rng), j + jitter * unit(rng),
                                  (trial % 4 < 2 ? 0.0 : 0.7) * unit(rng));
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (unit(rng) > 0) {
          in.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
          in.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        } else {
          in.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
          in.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
      }
    auto m = build(in);
    for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
      const Edge e(i);
      const int s = test::independent_delaunay_sign(m.mesh, m.positions, e);
      ASSERT_EQ(is_locally_delaunay(m.mesh, m.positions, e), s >= 0) << "edge " << i;
      const double excess = delaunay_excess(m.mesh, m.positions, e);
      ASSERT_FALSE(std::isnan(excess));
      if (std::abs(excess) > 1e-9) {
        ASSERT_EQ(excess > 0, s < 0) << "edge " << i << " excess " << excess;
      }
      (s < 0 ? nld : ld) += 1;
    }
  }
  EXPECT_GT(nld, 100u);
  EXPECT_GT(ld, 100u);
}

TEST(MeshGeometry, DelaunayExcessOfKnownQuads) {
  // diamond(h): the angles opposite [0, 1] are 2 atan(1 / h) each.
  for (double h : {0.25, 0.5, 1.0, 2.0}) {
    auto m = build(test::diamond(h));
    const Edge e = edge_between(m.mesh, 0, 1);
    EXPECT_NEAR(delaunay_excess(m.mesh, m.positions, e), 4 * std::atan(1 / h) - std::numbers::pi,
                1e-14);
    EXPECT_EQ(is_locally_delaunay(m.mesh, m.positions, e), h >= 1.0);
    // Boundary edge [1, 2]: angle at vertex 0 minus pi / 2.
    const Edge b = edge_between(m.mesh, 1, 2);
    EXPECT_NEAR(delaunay_excess(m.mesh, m.positions, b), std::atan(h) - std::numbers::pi / 2,
                1e-14);
  }
}

// The API edge's rule, and the whole-mesh function of this header.
TEST(PositionCount, ValidateAndSurfaceAreaThrow) {
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { validate_position_count(m, p); });
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { validate_positions(m, p); });
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { (void)surface_area(m, p); });
  const test::MeshWithPositions b = build(test::diamond());
  EXPECT_NO_THROW(validate_position_count(b.mesh, b.positions));
}

}  // namespace
}  // namespace delmesh
