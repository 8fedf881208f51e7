#include "delmesh/stats/point_distance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gmpxx.h>
#include <gtest/gtest.h>

#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {
namespace {

// The unit square in the plane z = 0, as two triangles.
const std::vector<Vec3> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<Triangle> kSquareFaces = {{0, 1, 2}, {0, 2, 3}};

TEST(DistancesToSurface, MatchesTheClosedFormForTheUnitSquare) {
  // Above the inside: the height; beside it: the distance to the nearest
  // side or corner, worked out by hand.
  const std::vector<Vec3> points = {
      {0.5, 0.5, 0.25}, {0.2, 0.9, -2.0}, {2.0, 0.5, 0.0}, {2.0, 2.0, 1.0}, {0.3, 0.3, 0.0}};
  const std::vector<double> d = distances_to_surface(points, kSquare, kSquareFaces);
  ASSERT_EQ(d.size(), points.size());
  EXPECT_NEAR(d[0], 0.25, 1e-15);
  EXPECT_NEAR(d[1], 2.0, 1e-15);
  EXPECT_NEAR(d[2], 1.0, 1e-15);
  EXPECT_NEAR(d[3], std::sqrt(3.0), 1e-15);
  EXPECT_EQ(d[4], 0.0);
}

TEST(DistancesToSurface, SkipsCollinearTrianglesAndRefusesOnlyThose) {
  std::vector<Vec3> pos = kSquare;
  pos.push_back({2, 0, 0});
  std::vector<Triangle> tri = kSquareFaces;
  tri.push_back({0, 1, 4});  // collinear: the segment [0, 2] on the x axis
  const std::vector<Vec3> far_along = {{2.0, 0.0, 0.0}};
  // Measured to the square (its corner (1, 0, 0)), not to the skipped segment.
  EXPECT_NEAR(distances_to_surface(far_along, pos, tri)[0], 1.0, 1e-15);
  EXPECT_THROW((void)distances_to_surface(far_along, pos, std::vector<Triangle>{{0, 1, 4}}),
               InputError);
  EXPECT_THROW((void)distances_to_surface(far_along, pos, std::vector<Triangle>{{0, 1, 9}}),
               InputError);
  EXPECT_TRUE(distances_to_surface({}, pos, std::vector<Triangle>{}).empty());
}

// The oracle: distance to a triangle as the smallest of the distance to its
// plane (when the foot is inside, by barycentric signs) and to its sides.
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const Vec3 foot = p - n * ((p - a).dot(n) / n.squaredNorm());
  const double u = (b - a).cross(foot - a).dot(n), v = (c - b).cross(foot - b).dot(n),
               w = (a - c).cross(foot - c).dot(n);
  const double sides =
      std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
  return u >= 0 && v >= 0 && w >= 0 ? std::min(sides, (p - foot).norm()) : sides;
}

// Hints change where each search starts, not what it finds: with a hint at
// a random vertex of the surface (often on the far side of a torus knot's
// tube, or of the sphere), at the vertex the point was placed near, or with
// none, every distance is the brute-force one; so on a flat mesh of long
// slivers (planar-random), where most points lie on the surface.
TEST(DistancesToSurface, HintsOnTheSurfaceGiveTheBruteForceDistances) {
  for (const Family family : {Family::torus_knot, Family::noisy_sphere, Family::planar_random}) {
    const IndexedMesh m = generate(family, {.seed = 5});
    SCOPED_TRACE(to_string(family));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> offset(-0.05, 0.05);
    std::uniform_int_distribution<std::size_t> any(0, m.positions.size() - 1);
    std::vector<Vec3> points;
    std::vector<std::uint32_t> far_hints, near_hints;
    for (std::size_t i = 0; i < 300; ++i) {
      const std::size_t v = any(rng);
      const double dz = family == Family::planar_random ? 0.0 : offset(rng);  // in the plane
      points.push_back(m.positions[v] + Vec3(offset(rng), offset(rng), dz));
      near_hints.push_back(static_cast<std::uint32_t>(v));
      far_hints.push_back(static_cast<std::uint32_t>(any(rng)));
    }
    const std::vector<double> none = distances_to_surface(points, m.positions, m.triangles);
    const std::vector<double> near =
        distances_to_surface(points, m.positions, m.triangles, near_hints);
    const std::vector<double> far =
        distances_to_surface(points, m.positions, m.triangles, far_hints);
    for (std::size_t i = 0; i < points.size(); ++i) {
      double brute = std::numeric_limits<double>::infinity();
      for (const Triangle& t : m.triangles)
        brute = std::min(brute, triangle_distance(points[i], m.positions[t[0]], m.positions[t[1]],
                                                  m.positions[t[2]]));
      EXPECT_NEAR(none[i], brute, 1e-12) << i;
      EXPECT_NEAR(near[i], brute, 1e-12) << i;
      EXPECT_NEAR(far[i], brute, 1e-12) << i;
    }
  }
  EXPECT_THROW((void)distances_to_surface(std::vector<Vec3>{{0, 0, 1}}, kSquare, kSquareFaces,
                                          std::vector<std::uint32_t>{0, 1}),
               InputError);
  EXPECT_THROW((void)distances_to_surface(std::vector<Vec3>{{0, 0, 1}}, kSquare, kSquareFaces,
                                          std::vector<std::uint32_t>{4}),
               InputError);
}

// Few hinted points are measured in one pass over the triangles, many
// through the tree: the same distances to the bit (the same triangles are
// closest, measured by the same function). A tree whose build was stopped
// is not there, and a search that needs it builds it.
TEST(SurfaceDistance, ScanningAndSearchingTheTreeGiveTheSameBits) {
  for (const Family family : {Family::torus_knot, Family::noisy_sphere, Family::planar_random}) {
    SCOPED_TRACE(to_string(family));
    const IndexedMesh m = generate(family, {.seed = 3, .target_faces = 20000});
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> offset(-0.02, 0.02), weight(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> any(0, m.triangles.size() - 1);
    std::vector<Vec3> points;
    std::vector<std::uint32_t> hints;
    for (std::size_t i = 0; i < 1000; ++i) {  // in and beside faces, as the report's
      const Triangle& t = m.triangles[any(rng)];
      const double u = weight(rng), v = weight(rng) * (1 - u);
      const double dz = family == Family::planar_random ? 0.0 : offset(rng);
      points.push_back((1 - u - v) * m.positions[t[0]] + u * m.positions[t[1]] +
                       v * m.positions[t[2]] + Vec3(offset(rng), offset(rng), dz));
      hints.push_back(t[i % 3]);
    }
    SurfaceDistance surface(m.positions, m.triangles, SurfaceDistance::Tree::later);
    EXPECT_FALSE(surface.has_tree());
    ASSERT_TRUE(surface.scans(points.size(), hints));
    EXPECT_FALSE(surface.scans(points.size(), {}));
    EXPECT_FALSE(surface.scans(m.triangles.size() / 8,
                               std::vector<std::uint32_t>(m.triangles.size() / 8, 0)));
    const std::vector<double> scanned = surface(points, hints);
    EXPECT_FALSE(surface.has_tree());
    const std::atomic<bool> stop{true};
    surface.build_tree(&stop);
    EXPECT_FALSE(surface.has_tree());
    // Repeated past one per 16 triangles: searched through the tree.
    std::vector<Vec3> many;
    std::vector<std::uint32_t> many_hints;
    while (many.size() <= m.triangles.size() / 16) {
      many.insert(many.end(), points.begin(), points.end());
      many_hints.insert(many_hints.end(), hints.begin(), hints.end());
    }
    ASSERT_FALSE(surface.scans(many.size(), many_hints));
    const std::vector<double> searched = surface(many, many_hints);
    EXPECT_TRUE(surface.has_tree());
    std::size_t zeros = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(scanned[i], searched[i]) << i;
      zeros += scanned[i] == 0.0;
    }
    if (family == Family::planar_random) {
      EXPECT_GT(zeros, points.size() / 2);
    }
  }
}

// Points hinted at vertices far from them (the centroids of faces between
// far corners, inside a sphere): their starts reach across the surface, and
// the pass over the triangles would measure most triangles for each; it
// gives up for the tree, with the tree's distances.
TEST(SurfaceDistance, ScanGivesUpForTheTreeWhereStartsReachAcross) {
  const IndexedMesh m = generate(Family::noisy_sphere, {.seed = 4, .target_faces = 20000});
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint32_t> any(
      0, static_cast<std::uint32_t>(m.positions.size() - 1));
  std::vector<Vec3> points;
  std::vector<std::uint32_t> hints;
  for (std::size_t i = 0; i < m.triangles.size() / 20; ++i) {
    const std::uint32_t a = any(rng), b = any(rng), c = any(rng);
    points.push_back((m.positions[a] + m.positions[b] + m.positions[c]) / 3.0);
    hints.push_back(a);
  }
  SurfaceDistance surface(m.positions, m.triangles, SurfaceDistance::Tree::later);
  ASSERT_TRUE(surface.scans(points.size(), hints));
  const std::vector<double> d = surface(points, hints);
  EXPECT_TRUE(surface.has_tree());  // it gave up
  const std::vector<double> searched = SurfaceDistance(m.positions, m.triangles)(points, hints);
  EXPECT_EQ(d, searched);
  for (std::size_t i = 0; i < points.size(); i += 37) {
    double brute = std::numeric_limits<double>::infinity();
    for (const Triangle& t : m.triangles)
      brute = std::min(brute, triangle_distance(points[i], m.positions[t[0]], m.positions[t[1]],
                                                m.positions[t[2]]));
    EXPECT_NEAR(d[i], brute, 1e-12) << i;
  }
}

// One tree for several sets of points, hinted or not, in any order: the
// same distances as a fresh search each time; bad surfaces and hints refused.
TEST(SurfaceDistance, AnswersSeveralSetsAsFreshSearchesDo) {
  const IndexedMesh m = generate(Family::torus_knot, {.seed = 2});
  std::vector<Vec3> a, b;
  std::vector<std::uint32_t> hints;
  for (std::size_t v = 0; v < m.positions.size(); v += 7) {
    a.push_back(m.positions[v] * 1.01);
    b.push_back(m.positions[v] + Vec3(0.02, -0.01, 0.03));
    hints.push_back(static_cast<std::uint32_t>(v));
  }
  SurfaceDistance surface(m.positions, m.triangles);
  const std::vector<double> first = surface(a, hints);
  const std::vector<double> second = surface(b);
  const std::vector<double> third = surface(a);
  // Hinted or not, the same up to rounding; the same search, the same bits.
  const std::vector<double> fresh_a = distances_to_surface(a, m.positions, m.triangles);
  const std::vector<double> fresh_b = distances_to_surface(b, m.positions, m.triangles, hints);
  ASSERT_EQ(first.size(), fresh_a.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_NEAR(first[i], fresh_a[i], 1e-15) << i;
    EXPECT_NEAR(second[i], fresh_b[i], 1e-15) << i;
  }
  EXPECT_EQ(third, fresh_a);
  // Queries without a hint among hinted ones, and queries on a vertex.
  std::vector<std::uint32_t> some = hints;
  for (std::size_t i = 0; i < some.size(); i += 2) some[i] = kNoHint;
  const std::vector<double> mixed = surface(a, some);
  for (std::size_t i = 0; i < mixed.size(); ++i) EXPECT_NEAR(mixed[i], fresh_a[i], 1e-15) << i;
  std::vector<Vec3> on_vertex;
  for (const std::uint32_t v : hints) on_vertex.push_back(m.positions[v]);
  for (const double d : surface(on_vertex, hints)) EXPECT_EQ(d, 0.0);
  EXPECT_THROW((void)surface(a, std::vector<std::uint32_t>{0}), InputError);
  const std::vector<Vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THROW((void)SurfaceDistance(line, std::vector<Triangle>{{0, 1, 2}}), InputError);
}

// The oracle for thin triangles: the exact squared distance from p to the
// closed triangle abc, in rationals (vertices, sides, and the plane when the
// foot is inside, each decided exactly).
struct Q3 {
  mpq_class x, y, z;
};
Q3 q3(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
Q3 operator-(const Q3& a, const Q3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
mpq_class dot(const Q3& a, const Q3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Q3 cross(const Q3& a, const Q3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double exact_distance(const Vec3& pv, const Vec3& av, const Vec3& bv, const Vec3& cv) {
  const Q3 p = q3(pv), a = q3(av), b = q3(bv), c = q3(cv);
  const Q3 n = cross(b - a, c - a);
  mpq_class best = dot(p - a, p - a);
  bool inside = true;
  for (const auto& [u, v] : {std::pair{a, b}, {b, c}, {c, a}}) {
    const Q3 e = v - u, w = p - u;
    const mpq_class uu = dot(w, w);
    if (uu < best) best = uu;
    const mpq_class t = dot(w, e), ee = dot(e, e);
    if (t > 0 && t < ee) {
      const mpq_class d = uu - t * t / ee;
      if (d < best) best = d;
    }
    if (dot(cross(e, w), n) < 0) inside = false;
  }
  if (inside) {
    const mpq_class h = dot(n, p - a);
    best = h * h / dot(n, n);
  }
  return std::sqrt(best.get_d());
}

// Slivers (a side 1e-3 to 1e-13 of the others), needles (a corner angle of
// 1e-3 to 1e-13) and triangles stretched by 1e-8 and 1e8 along two axes,
// with points near them, above the inside and beside it: every distance is
// the exact one up to rounding (some hundred ulps of the triangle's size,
// 1e-13 of it, or 1e-9 of the distance). The usual closed form's region tests lose every digit
// there and were 13x (sliver) to 10^7x (needle) off.
TEST(DistancesToSurface, ThinTrianglesMatchAnExactOracle) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const double thin = std::pow(10.0, -3.0 - (k % 11));
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    Vec3 c;
    if (k % 3 == 0) {  // sliver: c near the middle of ab
      c = 0.5 * (a + b) + thin * Vec3(u(rng), u(rng), u(rng));
    } else if (k % 3 == 1) {  // needle: c near b
      c = b + thin * Vec3(u(rng), u(rng), u(rng));
    } else {  // stretched
      c = Vec3(u(rng), u(rng), u(rng));
    }
    std::vector<Vec3> pos = {a, b, c};
    if (k % 3 == 2)
      for (Vec3& p : pos) p = Vec3(p.x() * 1e-8, p.y(), p.z() * 1e8);
    if (collinear(pos[0], pos[1], pos[2])) continue;
    const std::vector<Triangle> tri = {{0, 1, 2}};
    double size = 0;
    for (const Vec3& p : pos) size = std::max(size, (p - pos[0]).cwiseAbs().maxCoeff());
    std::vector<Vec3> points;
    for (int i = 0; i < 20; ++i) {
      const double w0 = std::abs(u(rng)), w1 = std::abs(u(rng)), w2 = std::abs(u(rng));
      const Vec3 on = (w0 * pos[0] + w1 * pos[1] + w2 * pos[2]) / (w0 + w1 + w2);
      const double away = std::pow(10.0, -2.0 - (i % 13)) * size;
      points.push_back(on + away * Vec3(u(rng), u(rng), u(rng)));
    }
    const std::vector<double> d = distances_to_surface(points, pos, tri);
    for (std::size_t i = 0; i < points.size(); ++i, ++checked) {
      const double want = exact_distance(points[i], pos[0], pos[1], pos[2]);
      EXPECT_NEAR(d[i], want, 1e-13 * size + 1e-9 * want) << k << " " << i;
    }
  }
  EXPECT_GT(checked, 5000);
}

// A point far beyond the surface (1e160 to 1e300 from a unit mesh, where
// the squares overflow) is at its distance to any point of the surface, to
// double precision; NaN stays NaN.
TEST(DistancesToSurface, FarPointsGetFiniteDistances) {
  for (const double far : {1e160, 1e200, 1e300, -1e300}) {
    const std::vector<Vec3> points = {{far, 0.5, 0.5}, {far, far, 0.0}};
    const std::vector<double> d = distances_to_surface(points, kSquare, kSquareFaces);
    EXPECT_DOUBLE_EQ(d[0], std::abs(far)) << far;
    EXPECT_DOUBLE_EQ(d[1], std::abs(far) * std::sqrt(2.0)) << far;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
      std::isnan(distances_to_surface(std::vector<Vec3>{{nan, 0, 0}}, kSquare, kSquareFaces)[0]));
}

// Points on the surface of a flat mesh are at 0 exactly, not at a rounding
// error: corners, midpoints of sides (shared by two triangles, or on the
// boundary) and points inside, on an integer grid in the tilted plane
// x + 2y + 3z = 0 (so that no coordinate is constant) and on a sliver fan.
TEST(DistancesToSurface, PointsOnAFlatMeshAreAtZeroExactly) {
  std::vector<Vec3> pos;
  std::vector<Triangle> tri;
  constexpr int n = 12;
  // (u, v) on the grid: x = 6u, y = 6v, z = -(6u + 12v) / 3 = -2u - 4v.
  const auto at = [](double u, double v) { return Vec3(6 * u, 6 * v, -2 * u - 4 * v); };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) pos.push_back(at(i, j));
  const auto id = [](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      tri.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tri.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      points.push_back(at(i, j));
      points.push_back(at(i + 0.5, j));        // a side (a boundary one when j = 0)
      points.push_back(at(i + 0.5, j + 0.5));  // the diagonal
      points.push_back(at(i + 0.75, j + 0.25));
    }
  }
  for (const double d : distances_to_surface(points, pos, tri)) EXPECT_EQ(d, 0.0);
  // A fan of slivers from (0, 0, 0) to points along x = 1000 in z = 0.
  std::vector<Vec3> fan = {{0, 0, 0}};
  std::vector<Triangle> slivers;
  for (int k = 0; k <= 200; ++k) fan.push_back({1000, k * 0.001, 0});
  for (std::uint32_t k = 1; k <= 200; ++k) slivers.push_back({0, k, k + 1});
  std::vector<Vec3> inside;
  for (int k = 0; k < 200; ++k) inside.push_back({500, k * 0.0005 + 0.00025, 0});
  for (const double d : distances_to_surface(inside, fan, slivers)) EXPECT_EQ(d, 0.0);
}

// Scaling a mesh and its points by a power of two scales every distance by
// it exactly, down to 2^-1000 and up to 2^1000: the squares (and the sixth
// powers inside) would underflow or overflow without the internal scaling.
TEST(DistancesToSurface, PowerOfTwoScalesScaleTheDistancesExactly) {
  const IndexedMesh m = generate(Family::torus_knot, {.seed = 3});
  std::vector<Vec3> points;
  std::vector<std::uint32_t> hints;
  for (std::size_t v = 0; v < m.positions.size(); v += 5) {
    points.push_back(m.positions[v] + Vec3(0.01, -0.02, 0.015));
    hints.push_back(static_cast<std::uint32_t>(v));
  }
  const std::vector<double> unit = distances_to_surface(points, m.positions, m.triangles, hints);
  for (const int e : {-1000, -300, -70, 70, 300, 1000}) {
    SCOPED_TRACE(e);
    const double s = std::ldexp(1.0, e);
    std::vector<Vec3> pos = m.positions, scaled_points = points;
    for (Vec3& p : pos) p *= s;
    for (Vec3& p : scaled_points) p *= s;
    const std::vector<double> d = distances_to_surface(scaled_points, pos, m.triangles, hints);
    const std::vector<double> unhinted = distances_to_surface(scaled_points, pos, m.triangles);
    for (std::size_t i = 0; i < d.size(); ++i) {
      ASSERT_GT(unit[i], 0.0);
      EXPECT_EQ(d[i], unit[i] * s) << i;
      EXPECT_NEAR(unhinted[i] / s, unit[i], 1e-15) << i;
    }
  }
}

namespace adversarial {

// The brute-force oracle: each kept triangle alone (same positions, so the
// same scaling), the smallest distance over them.
std::vector<double> brute(std::span<const Vec3> pos, std::span<const Triangle> tri,
                          std::span<const Vec3> points) {
  std::vector<double> best(points.size(), std::numeric_limits<double>::infinity());
  for (const Triangle& t : tri) {
    if (collinear(pos[t[0]], pos[t[1]], pos[t[2]])) continue;
    const std::vector<Triangle> one = {t};
    const std::vector<double> d = SurfaceDistance(pos, one)(points);
    for (std::size_t i = 0; i < points.size(); ++i) best[i] = std::min(best[i], d[i]);
  }
  return best;
}

struct Case {
  std::vector<Vec3> pos;
  std::vector<Triangle> tri;
  std::vector<Vec3> points;
  std::vector<std::uint32_t> hints;
};

// Points near and far from the surface, each hinted with a vertex that is
// often far from it (a large start: the scan then measures many triangles).
Case make_case(Family family, std::uint64_t seed) {
  const IndexedMesh m = generate(family, {.seed = seed, .target_faces = 2000});
  Case c{m.positions, m.triangles, {}, {}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> w(0.0, 1.0), off(-0.3, 0.3);
  std::uniform_int_distribution<std::size_t> face(0, c.tri.size() - 1);
  const std::size_t n = c.tri.size() / 16;
  for (std::size_t i = 0; i < n; ++i) {
    const Triangle& t = c.tri[face(rng)];
    const double u = w(rng), v = w(rng) * (1 - u);
    Vec3 p = (1 - u - v) * c.pos[t[0]] + u * c.pos[t[1]] + v * c.pos[t[2]];
    switch (i % 6) {
      case 0:
        break;  // on a face
      case 1:
        p = c.pos[t[1]];
        break;  // on a vertex
      case 2:
        p = (c.pos[t[0]] + c.pos[t[1]]) / 2;
        break;  // on a side (rounded)
      default:
        p += Vec3(off(rng), off(rng), off(rng));
        break;
    }
    c.points.push_back(p);
    // A hint far away (another random face's corner), or the face's own.
    c.hints.push_back(i % 2 ? c.tri[face(rng)][0] : t[2]);
  }
  return c;
}

TEST(SurfaceDistanceAdversarial, ScanEqualsTreeAndBruteForceWithFarHints) {
  for (const Family family : {Family::torus_knot, Family::noisy_sphere, Family::planar_random,
                              Family::thin_slab, Family::hemisphere}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(to_string(family)) + " seed " + std::to_string(seed));
      const Case c = make_case(family, seed);
      SurfaceDistance s(c.pos, c.tri, SurfaceDistance::Tree::later);
      ASSERT_TRUE(s.scans(c.points.size(), c.hints));
      // (With starts this far the pass may give up for the tree: the
      // distances are the same either way.)
      const std::vector<double> scanned = s(c.points, c.hints);
      const std::vector<double> searched =
          SurfaceDistance(c.pos, c.tri)(c.points, {});  // no hints: the tree
      const std::vector<double> oracle = brute(c.pos, c.tri, c.points);
      for (std::size_t i = 0; i < c.points.size(); ++i) {
        EXPECT_EQ(scanned[i], searched[i]) << i;
        EXPECT_EQ(scanned[i], oracle[i]) << i;
      }
    }
  }
}

// Power-of-two scales from 2^-1000 to 2^1000 scale every distance exactly,
// scanned or searched; points at 2^150 to 2^199 off (beyond the floats' range
// in the scan's boxes) too.
TEST(SurfaceDistanceAdversarial, ScalesAndFarPointsScanAsTheTreeSearches) {
  Case c = make_case(Family::noisy_sphere, 5);
  for (std::size_t i = 0; i < c.points.size(); i += 5)
    c.points[i] = Vec3(std::ldexp(1.0, 150 + static_cast<int>(i % 49)), -3.0, 1.0);
  c.points.back() = Vec3(std::ldexp(1.9, 199), std::ldexp(-1.9, 199), 0.0);
  const std::vector<double> base = SurfaceDistance(c.pos, c.tri)(c.points, c.hints);
  const std::vector<double> base_tree = SurfaceDistance(c.pos, c.tri)(c.points, {});
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_EQ(base[i], base_tree[i]) << i;
  for (const int e : {-1000, -700, -70, 70, 700, 1000}) {
    SCOPED_TRACE(e);
    std::vector<Vec3> pos = c.pos, points = c.points;
    for (Vec3& p : pos) p *= std::ldexp(1.0, e);
    for (Vec3& p : points) p *= std::ldexp(1.0, e);
    SurfaceDistance s(pos, c.tri, SurfaceDistance::Tree::later);
    ASSERT_TRUE(s.scans(points.size(), c.hints));
    const std::vector<double> d = s(points, c.hints);
    const std::vector<double> t = SurfaceDistance(pos, c.tri)(points, {});
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!std::isfinite(std::ldexp(base[i], e))) continue;
      EXPECT_EQ(d[i], std::ldexp(base[i], e)) << i;
      EXPECT_EQ(t[i], std::ldexp(base[i], e)) << i;
    }
  }
}

// NaN and infinite points, duplicates, and points on other faces than their
// hint's, all in one scanned set.
TEST(SurfaceDistanceAdversarial, NaNsDuplicatesAndPointsOnTheSurfaceInAScan) {
  Case c = make_case(Family::torus_knot, 9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  c.points[3] = Vec3(nan, 0, 0);
  c.points[4] = Vec3(nan, nan, nan);
  c.points[5] = Vec3(inf, 0, 0);
  c.points[6] = Vec3(0, 0, -inf);
  c.points[7] = c.points[8];
  // On a vertex of face 100, hinted at a far vertex.
  c.points[9] = c.pos[c.tri[100][1]];
  c.hints[9] = c.tri[c.tri.size() / 2][0];
  SurfaceDistance s(c.pos, c.tri, SurfaceDistance::Tree::later);
  ASSERT_TRUE(s.scans(c.points.size(), c.hints));
  const std::vector<double> d = s(c.points, c.hints);
  EXPECT_TRUE(std::isnan(d[3]));
  EXPECT_TRUE(std::isnan(d[4]));
  EXPECT_EQ(d[5], inf);
  EXPECT_EQ(d[6], inf);
  EXPECT_EQ(d[7], d[8]);
  EXPECT_EQ(d[9], 0.0);
  const std::vector<double> t = SurfaceDistance(c.pos, c.tri)(c.points, {});
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!std::isnan(t[i])) {
      EXPECT_EQ(d[i], t[i]) << i;
    }
  }
}

// A hinted point with a NaN coordinate other than the first: Eigen's
// maxCoeff() passed the NaN over, and the start's exact predicates handed it
// to GMP (SIGFPE).
TEST(SurfaceDistanceAdversarial, HintedPointWithANaNInItsSecondCoordinate) {
  const Case c = make_case(Family::torus_knot, 9);
  std::vector<Vec3> points = {Vec3(c.pos[0].x(), std::numeric_limits<double>::quiet_NaN(), 0)};
  const std::vector<std::uint32_t> hints = {c.tri[0][0]};
  const std::vector<double> d = SurfaceDistance(c.pos, c.tri)(points, hints);
  EXPECT_TRUE(std::isnan(d[0]));
}

// A surface at subnormal coordinates (largest below 2^-1022): its scale,
// 2^1030, was a double, which overflowed to inf, and the scaled corners went
// to GMP (SIGFPE); `delmesh report` on such a mesh died the same way.
TEST(SurfaceDistanceAdversarial, SubnormalSurface) {
  const Case c = make_case(Family::noisy_sphere, 2);
  const std::vector<double> base = SurfaceDistance(c.pos, c.tri)(c.points, c.hints);
  std::vector<Vec3> pos = c.pos, points = c.points;
  for (Vec3& p : pos) p *= std::ldexp(1.0, -1030);
  for (Vec3& p : points) p *= std::ldexp(1.0, -1030);
  const std::vector<double> d = SurfaceDistance(pos, c.tri)(points, c.hints);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    bad += !(std::abs(d[i] - std::ldexp(base[i], -1030)) <= std::ldexp(1.0, -1060));
  EXPECT_EQ(bad, 0u) << "e.g. " << d[1] << " vs " << std::ldexp(base[1], -1030);
}

}  // namespace adversarial

}  // namespace
}  // namespace delmesh
