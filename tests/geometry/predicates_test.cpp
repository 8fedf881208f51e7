// The exact predicates against references that share no code with them:
// test::independent_delaunay_sign (squared edge lengths in GMP rationals) for
// delaunay_sign and cot_sign, and determinants / Heron's formula in GMP
// rationals written here for orient3d and collinear. Random inputs cover the
// filtered path; lattice points on circles, planes and lines nudged by one ulp
// cover the exact path, where a rounded evaluation cannot decide.

#include "delmesh/geometry/predicates.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int as_int(Sign s) {
  return static_cast<int>(s);
}

// --- references -------------------------------------------------------------

// A two-face mesh whose edge [0, 1] has opposite vertices 2 and 3; its
// positions are overwritten per query, so the reference is
// test::independent_delaunay_sign on exactly the four given points.
class QuadReference {
 public:
  QuadReference() : m_(test::build(test::diamond(0.5))) {
    const Halfedge h = m_.mesh.find_halfedge(Vertex(0), Vertex(1));
    edge_ = HalfedgeMesh::edge(h);
  }
  int delaunay(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
    m_.positions[Vertex(0)] = p;
    m_.positions[Vertex(1)] = q;
    m_.positions[Vertex(2)] = u;
    m_.positions[Vertex(3)] = v;
    return test::independent_delaunay_sign(m_.mesh, m_.positions, edge_);
  }

 private:
  test::MeshWithPositions m_;
  Edge edge_;
};

// One triangle: its edge [0, 1] is a boundary edge with apex 2, for which the
// independent sign is that of cot(angle at the apex).
class CornerReference {
 public:
  CornerReference()
      : m_(test::build(IndexedMesh{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}}})) {
    edge_ = HalfedgeMesh::edge(m_.mesh.find_halfedge(Vertex(0), Vertex(1)));
  }
  int cot(const Vec3& p, const Vec3& q, const Vec3& u) {
    m_.positions[Vertex(0)] = p;
    m_.positions[Vertex(1)] = q;
    m_.positions[Vertex(2)] = u;
    return test::independent_delaunay_sign(m_.mesh, m_.positions, edge_);
  }

 private:
  test::MeshWithPositions m_;
  Edge edge_;
};

using Q3 = std::array<mpq_class, 3>;
Q3 exact(const Vec3& a) {
  return {mpq_class(a.x()), mpq_class(a.y()), mpq_class(a.z())};
}
Q3 sub(const Q3& a, const Q3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
mpq_class sq_dist(const Vec3& a, const Vec3& b) {
  const Q3 d = sub(exact(a), exact(b));
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

// det[b - a, c - a, d - a] by the Leibniz formula (cofactors along the first
// column, not the library's cross-then-dot).
int reference_orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Q3 qa = exact(a);
  const Q3 r0 = sub(exact(b), qa), r1 = sub(exact(c), qa), r2 = sub(exact(d), qa);
  // Matrix with rows r0, r1, r2.
  const mpq_class det = r0[0] * r1[1] * r2[2] + r0[1] * r1[2] * r2[0] + r0[2] * r1[0] * r2[1] -
                        r0[2] * r1[1] * r2[0] - r0[1] * r1[0] * r2[2] - r0[0] * r1[2] * r2[1];
  return sgn(det);
}

// Collinear (or coincident) exactly when 16 area^2 = 4AB - (A + B - C)^2 = 0
// for the squared side lengths A, B, C (Heron), not through a cross product.
bool reference_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  const mpq_class sa = sq_dist(a, b), sb = sq_dist(a, c), sc = sq_dist(b, c);
  const mpq_class k = sa + sb - sc;
  return sgn(4 * sa * sb - k * k) == 0;
}

// Exact sign of |x - centre|^2 - r2 in the plane z = const: +1 outside.
int outside_circle(const Vec3& x, const mpq_class& cx, const mpq_class& cy, const mpq_class& r2) {
  const mpq_class dx = mpq_class(x.x()) - cx, dy = mpq_class(x.y()) - cy;
  return sgn(dx * dx + dy * dy - r2);
}

// --- input families -----------------------------------------------------------

// Integer points (x, y) with x^2 + y^2 = r^2.
std::vector<std::pair<int, int>> lattice_circle(int r) {
  std::vector<std::pair<int, int>> pts;
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y)
      if (x * x + y * y == r * r) pts.emplace_back(x, y);
  return pts;
}

// Exact 2D orientation of integer points.
long long orient2(std::pair<int, int> a, std::pair<int, int> b, std::pair<int, int> c) {
  return static_cast<long long>(b.first - a.first) * (c.second - a.second) -
         static_cast<long long>(b.second - a.second) * (c.first - a.first);
}

Vec3 nudged(Vec3 x, int coord, double towards) {
  x[coord] = std::nextafter(x[coord], towards);
  return x;
}

struct Quad {
  Vec3 p, q, u, v;
};

// Random quads of several kinds: uniform, on a small integer grid (ties and
// degenerate triangles everywhere), near-cocircular, huge and tiny magnitudes
// (outside the filter's range), large offsets.
std::vector<Quad> random_quads(std::uint32_t seed, int per_kind) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> grid(-2, 2);
  auto uniform = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
  auto lattice = [&] { return Vec3(grid(rng), grid(rng), grid(rng)); };
  std::vector<Quad> out;
  for (int i = 0; i < per_kind; ++i) out.push_back({uniform(), uniform(), uniform(), uniform()});
  for (int i = 0; i < per_kind; ++i) out.push_back({lattice(), lattice(), lattice(), lattice()});
  // Planar lattice quads in the plane z = 0 (degenerate triangles and ties).
  for (int i = 0; i < per_kind; ++i) {
    auto g2 = [&] { return Vec3(grid(rng), grid(rng), 0); };
    out.push_back({g2(), g2(), g2(), g2()});
  }
  // Near-cocircular: four points of a circle through random rounded angles.
  for (int i = 0; i < per_kind; ++i) {
    std::array<Vec3, 4> pts;
    for (auto& x : pts) {
      const double a = unit(rng) * std::numbers::pi;
      x = Vec3(std::cos(a), std::sin(a), 0.0);
    }
    out.push_back({pts[0], pts[1], pts[2], pts[3]});
  }
  // Magnitudes: 1e-200 (underflows in products), 1e150 (overflows), 1e6 offset.
  for (double scale : {1e-200, 1e150}) {
    for (int i = 0; i < per_kind / 4; ++i)
      out.push_back({scale * uniform(), scale * uniform(), scale * uniform(), scale * uniform()});
  }
  const Vec3 offset(1e6, -1e6, 1e6);
  for (int i = 0; i < per_kind; ++i)
    out.push_back({offset + uniform(), offset + uniform(), offset + uniform(), offset + uniform()});
  return out;
}

// --- delaunay_sign and cot_sign vs the independent check ----------------------

TEST(DelaunaySign, AgreesWithIndependentExactCheckOnRandomQuads) {
  QuadReference ref;
  int checked = 0;
  for (const Quad& k : random_quads(20240601, 2000)) {
    const int expected = ref.delaunay(k.p, k.q, k.u, k.v);
    ASSERT_EQ(as_int(delaunay_sign(k.p, k.q, k.u, k.v)), expected)
        << "p=" << k.p.transpose() << " q=" << k.q.transpose() << " u=" << k.u.transpose()
        << " v=" << k.v.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 10000);
}

TEST(CotSign, AgreesWithIndependentExactCheckOnRandomTriangles) {
  CornerReference ref;
  for (const Quad& k : random_quads(777, 2000)) {
    ASSERT_EQ(as_int(cot_sign(k.p, k.q, k.u)), ref.cot(k.p, k.q, k.u))
        << "p=" << k.p.transpose() << " q=" << k.q.transpose() << " u=" << k.u.transpose();
    ASSERT_EQ(as_int(cot_sign(k.v, k.u, k.q)), ref.cot(k.v, k.u, k.q));
  }
}

TEST(DelaunaySign, SymmetricInBothPairsAndInvariantUnderPowerOfTwoScaling) {
  for (const Quad& k : random_quads(99, 500)) {
    const Sign s = delaunay_sign(k.p, k.q, k.u, k.v);
    ASSERT_EQ(delaunay_sign(k.q, k.p, k.u, k.v), s);
    ASSERT_EQ(delaunay_sign(k.p, k.q, k.v, k.u), s);
    // Multiplying by 2^-20 is exact for these magnitudes except the tiny ones.
    if (k.p.norm() > 1e-100) {
      const double f = 0x1p-20;
      ASSERT_EQ(delaunay_sign(f * k.p, f * k.q, f * k.u, f * k.v), s);
    }
  }
}

// --- near-ties ------------------------------------------------------------------

struct CircleCase {
  double scale;
  Vec3 offset;
};

// Every quad of lattice points on the circle of radius 5 (a Pythagorean
// circle with 12 lattice points), scaled by a power of two and offset by an
// exactly representable vector, with u and v on opposite sides of [p, q]:
// a planar cocircular quad, so exactly a tie. Nudging v by one ulp along a
// coordinate axis moves it strictly inside or outside the circle, which
// decides the sign: inside means NLD (negative), outside LD (positive).
TEST(DelaunaySign, CocircularQuadsAreTiesAndOneUlpDecides) {
  QuadReference ref;
  const auto pts = lattice_circle(5);
  ASSERT_EQ(pts.size(), 12u);  // (±5, 0), (0, ±5), (±3, ±4), (±4, ±3)
  const std::vector<CircleCase> cases = {{1.0, Vec3(0, 0, 0)},
                                         {0x1p-7, Vec3(0, 0, 0.5)},
                                         {1.0, Vec3(1e6, 1e6, 3)},
                                         {0x1p20, Vec3(0, 0, 0)}};
  int ties = 0, flips = 0;
  for (const CircleCase& cc : cases) {
    auto at = [&](std::pair<int, int> t) {
      return Vec3(cc.offset.x() + cc.scale * t.first, cc.offset.y() + cc.scale * t.second,
                  cc.offset.z());
    };
    const mpq_class cx(cc.offset.x()), cy(cc.offset.y());
    const mpq_class r2 = mpq_class(cc.scale * 5) * mpq_class(cc.scale * 5);
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = 0; j < pts.size(); ++j)
        for (std::size_t k = 0; k < pts.size(); ++k)
          for (std::size_t l = 0; l < pts.size(); ++l) {
            if (i == j || orient2(pts[i], pts[j], pts[k]) <= 0 ||
                orient2(pts[i], pts[j], pts[l]) >= 0)
              continue;
            const Vec3 p = at(pts[i]), q = at(pts[j]), u = at(pts[k]), v = at(pts[l]);
            ASSERT_EQ(outside_circle(v, cx, cy, r2), 0);  // the construction is exact
            ASSERT_EQ(delaunay_sign(p, q, u, v), Sign::zero) << i << j << k << l;
            ++ties;
            for (int coord = 0; coord < 2; ++coord)
              for (double towards : {-kInf, kInf}) {
                const Vec3 w = nudged(v, coord, towards);
                const int side = outside_circle(w, cx, cy, r2);
                ASSERT_NE(side, 0);
                const int expected = side > 0 ? 1 : -1;
                ASSERT_EQ(as_int(delaunay_sign(p, q, u, w)), expected)
                    << "scale " << cc.scale << " v nudged in coordinate " << coord;
                ASSERT_EQ(ref.delaunay(p, q, u, w), expected);
                // The same nudge on u (the other opposite vertex) instead.
                const Vec3 x = nudged(u, coord, towards);
                const int expected_u = outside_circle(x, cx, cy, r2) > 0 ? 1 : -1;
                ASSERT_EQ(as_int(delaunay_sign(p, q, x, v)), expected_u);
                ++flips;
              }
          }
  }
  EXPECT_GT(ties, 100);
  EXPECT_GT(flips, 400);
}

// The same cocircular quads on a tilted plane: an integer orthogonal matrix
// (three times a rotation) keeps them exactly cocircular in 3D.
TEST(DelaunaySign, TiltedCocircularQuadsAreTies) {
  QuadReference ref;
  const auto pts = lattice_circle(5);
  auto at = [](std::pair<int, int> t) {
    const double x = t.first, y = t.second;
    return Vec3(2 * x - y + 1e3, 2 * x + 2 * y - 7, -x + 2 * y + 0.25);  // columns of M, z = 0
  };
  int ties = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      for (std::size_t k = 0; k < pts.size(); ++k)
        for (std::size_t l = 0; l < pts.size(); ++l) {
          if (i == j || orient2(pts[i], pts[j], pts[k]) <= 0 ||
              orient2(pts[i], pts[j], pts[l]) >= 0)
            continue;
          const Vec3 p = at(pts[i]), q = at(pts[j]), u = at(pts[k]), v = at(pts[l]);
          ASSERT_EQ(delaunay_sign(p, q, u, v), Sign::zero);
          ASSERT_EQ(ref.delaunay(p, q, u, v), 0);
          ++ties;
          for (int coord = 0; coord < 3; ++coord)
            for (double towards : {-kInf, kInf}) {
              const Vec3 w = nudged(v, coord, towards);
              const int expected = ref.delaunay(p, q, u, w);
              ASSERT_EQ(as_int(delaunay_sign(p, q, u, w)), expected);
            }
        }
  EXPECT_GT(ties, 100);
}

// A naive evaluation of the same quantity in doubles, cot(alpha) + cot(beta)
// from dot products and cross-product norms: the obvious implementation.
double naive_cot_sum(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  const Vec3 a1 = p - u, b1 = q - u, a2 = p - v, b2 = q - v;
  return a1.dot(b1) / a1.cross(b1).norm() + a2.dot(b2) / a2.cross(b2).norm();
}
// The textbook planar in-circle determinant on absolute coordinates (lifted
// to the paraboloid), positive when v is inside the circle through p, q, u.
double naive_incircle(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  const std::array<const Vec3*, 4> pts = {&p, &q, &u, &v};
  double m[4][4];
  for (int i = 0; i < 4; ++i) {
    const Vec3& x = *pts[i];
    m[i][0] = x.x();
    m[i][1] = x.y();
    m[i][2] = x.x() * x.x() + x.y() * x.y();
    m[i][3] = 1.0;
  }
  auto minor3 = [&](int skip) {
    int r[3], n = 0;
    for (int i = 0; i < 4; ++i)
      if (i != skip) r[n++] = i;
    return m[r[0]][0] * (m[r[1]][1] * m[r[2]][2] - m[r[1]][2] * m[r[2]][1]) -
           m[r[0]][1] * (m[r[1]][0] * m[r[2]][2] - m[r[1]][2] * m[r[2]][0]) +
           m[r[0]][2] * (m[r[1]][0] * m[r[2]][1] - m[r[1]][1] * m[r[2]][0]);
  };
  // Expansion along the last column (all ones).
  return -minor3(0) + minor3(1) - minor3(2) + minor3(3);
}
int sign_of(double x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}

// Points 1e6 + small: lattice points on the circle of radius 5 around
// (1e6, 1e6), v nudged one ulp (about 1.2e-10) in or out. Naive doubles get
// some of these signs wrong; the predicate gets every one right.
TEST(DelaunaySign, LargeOffsetsWhereNaiveDoublesFail) {
  QuadReference ref;
  const auto pts = lattice_circle(5);
  const Vec3 centre(1e6, 1e6, 0.0);
  const mpq_class cx(centre.x()), cy(centre.y()), r2(25);
  auto at = [&](std::pair<int, int> t) {
    return Vec3(centre.x() + t.first, centre.y() + t.second, 0.0);
  };
  int cases = 0, naive_cot_wrong = 0, naive_incircle_wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      for (std::size_t k = 0; k < pts.size(); ++k)
        for (std::size_t l = 0; l < pts.size(); ++l) {
          if (i == j || orient2(pts[i], pts[j], pts[k]) <= 0 ||
              orient2(pts[i], pts[j], pts[l]) >= 0)
            continue;
          const Vec3 p = at(pts[i]), q = at(pts[j]), u = at(pts[k]);
          for (int coord = 0; coord < 2; ++coord)
            for (double towards : {-kInf, kInf}) {
              const Vec3 v = nudged(at(pts[l]), coord, towards);
              const int expected = outside_circle(v, cx, cy, r2) > 0 ? 1 : -1;
              ASSERT_EQ(ref.delaunay(p, q, u, v), expected);
              ASSERT_EQ(as_int(delaunay_sign(p, q, u, v)), expected);
              naive_cot_wrong += sign_of(naive_cot_sum(p, q, u, v)) != expected;
              // (p, q, u) is counter-clockwise: inside (positive) means NLD.
              naive_incircle_wrong += -sign_of(naive_incircle(p, q, u, v)) != expected;
              ++cases;
            }
        }
  EXPECT_GT(cases, 400);
  EXPECT_GT(naive_cot_wrong, 0) << "the construction should defeat naive doubles";
  EXPECT_GT(naive_incircle_wrong, 0) << "the construction should defeat naive doubles";
}

// --- right angles and degenerate triangles ----------------------------------------

// (p - u) . (q - u) = 3 * (-4) + 4 * 3 = 0 for u at an offset: a right angle.
TEST(CotSign, RightAngleIsZeroAndOneUlpOffDecides) {
  CornerReference ref;
  for (const Vec3& o : {Vec3(0, 0, 0), Vec3(1e6, 1e6, 5), Vec3(-3.5, 2e9, 0.125)}) {
    const Vec3 u = o, p = o + Vec3(3, 4, 0), q = o + Vec3(-4, 3, 0);
    ASSERT_EQ(ref.cot(p, q, u), 0);
    EXPECT_EQ(cot_sign(p, q, u), Sign::zero);
    // Growing q.x by delta adds 3 * delta to the dot product: acute; shrinking
    // makes it obtuse. Likewise p.y by delta adds 3 * delta.
    EXPECT_EQ(cot_sign(p, nudged(q, 0, kInf), u), Sign::positive);
    EXPECT_EQ(cot_sign(p, nudged(q, 0, -kInf), u), Sign::negative);
    EXPECT_EQ(cot_sign(nudged(p, 1, kInf), q, u), Sign::positive);
    EXPECT_EQ(cot_sign(nudged(p, 1, -kInf), q, u), Sign::negative);
    // A 3D right angle: (1, 2, 2) . (2, 1, -2) = 0.
    const Vec3 p3 = o + Vec3(1, 2, 2), q3 = o + Vec3(2, 1, -2);
    EXPECT_EQ(cot_sign(p3, q3, o), Sign::zero);
    EXPECT_EQ(as_int(cot_sign(p3, nudged(q3, 2, kInf), o)), ref.cot(p3, nudged(q3, 2, kInf), o));
    EXPECT_EQ(cot_sign(p3, nudged(q3, 2, kInf), o), Sign::positive);  // + 2 * delta
    EXPECT_EQ(cot_sign(p3, nudged(q3, 2, -kInf), o), Sign::negative);
  }
  // The smallest possible nudge: a subnormal offset of the apex.
  const Vec3 p(1, 0, 0), q(0, 1, 0);
  EXPECT_EQ(cot_sign(p, q, Vec3(0, 0, 0)), Sign::zero);
  const double tiny = std::numeric_limits<double>::denorm_min();
  // u = (tiny, 0, 0): (1 - tiny) * (-tiny) + 0 < 0.
  EXPECT_EQ(cot_sign(p, q, Vec3(tiny, 0, 0)), Sign::negative);
  EXPECT_EQ(cot_sign(p, q, Vec3(-tiny, 0, 0)), Sign::positive);
}

// Thales: [p, q] a diameter, u and v on the circle: two right angles, a tie
// decided by whether each term is exactly zero.
TEST(DelaunaySign, TwoRightAnglesAreATie) {
  const Vec3 p(-5, 0, 0), q(5, 0, 0), u(3, 4, 0), v(-4, -3, 0);
  EXPECT_EQ(cot_sign(p, q, u), Sign::zero);
  EXPECT_EQ(delaunay_sign(p, q, u, v), Sign::zero);
  // Folded out of the plane, both angles stay right: still a tie.
  const Vec3 vz(0, -3, 4);  // (p - vz) . (q - vz) = -25 + 9 + 16 = 0
  EXPECT_EQ(delaunay_sign(p, q, u, vz), Sign::zero);
  EXPECT_EQ(delaunay_sign(p, q, u, nudged(vz, 2, kInf)), Sign::positive);  // leaves the sphere
  EXPECT_EQ(delaunay_sign(p, q, u, nudged(vz, 2, -kInf)), Sign::negative);
}

// predicates.h: a degenerate triangle contributes +infinity when its apex is
// on the line outside [p, q] (angle 0) and -infinity when it is strictly
// between p and q (straight angle); +inf - inf is a tie.
TEST(DelaunaySign, CollinearTrianglesFollowTheDocumentedInfinities) {
  const Vec3 p(0, 0, 0), q(4, 0, 0);
  const Vec3 outside(6, 0, 0), inside(1, 0, 0);
  const Vec3 very_obtuse(2, 1e-3, 0);  // alone would make [p, q] NLD
  const Vec3 very_acute(2, -1e3, 0);   // alone would make [p, q] LD
  EXPECT_EQ(delaunay_sign(p, q, outside, very_obtuse), Sign::positive);
  EXPECT_EQ(delaunay_sign(p, q, very_obtuse, outside), Sign::positive);
  EXPECT_EQ(delaunay_sign(p, q, inside, very_acute), Sign::negative);
  EXPECT_EQ(delaunay_sign(p, q, very_acute, inside), Sign::negative);
  EXPECT_EQ(delaunay_sign(p, q, outside, inside), Sign::zero);
  EXPECT_EQ(delaunay_sign(p, q, inside, outside), Sign::zero);
  EXPECT_EQ(delaunay_sign(p, q, outside, Vec3(-3, 0, 0)), Sign::positive);
  EXPECT_EQ(delaunay_sign(p, q, inside, Vec3(3, 0, 0)), Sign::negative);
  // A subnormal distance off the line the triangle is no longer degenerate,
  // but its cotangent is of the order of -1e323 (inside) or +1e323 (outside),
  // and still dominates.
  EXPECT_EQ(delaunay_sign(p, q, nudged(inside, 1, kInf), very_acute), Sign::negative);
  EXPECT_EQ(delaunay_sign(p, q, nudged(outside, 1, kInf), very_obtuse), Sign::positive);
  // The same in 3D, at an offset and on a skew line.
  const Vec3 o(1e6, -2e6, 3e6), d(1, 2, -2);
  EXPECT_EQ(delaunay_sign(o, o + 4 * d, o + 7 * d, o + Vec3(2, 2.001, -4)), Sign::positive);
  EXPECT_EQ(delaunay_sign(o, o + 4 * d, o + 3 * d, o + Vec3(100, 0, 0)), Sign::negative);
  // cot_sign on the same degenerate corners.
  EXPECT_EQ(cot_sign(p, q, outside), Sign::positive);
  EXPECT_EQ(cot_sign(p, q, inside), Sign::negative);
  EXPECT_EQ(cot_sign(p, q, p), Sign::zero);  // apex on an endpoint: dot product 0
}

// Right angles whose dot products cannot be evaluated exactly in doubles:
// a and r random integers below 2^25, b = a x r computed exactly in 64-bit
// integers (entries below 2^51, exact as doubles), so a . b = 0 exactly while
// each product a_i b_i needs up to 76 bits. The rectangle u = 0, p = a, q = b,
// v = a + b has exact right angles at u and v: two ties that only an exact
// evaluation sees. One ulp off, the sign comes from the independent check.
TEST(DelaunaySign, RightAnglesWithInexactProducts) {
  QuadReference quad;
  CornerReference corner;
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<long long> big(-(1LL << 25), 1LL << 25);
  int zero_doubles_wrong = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const long long a[3] = {big(rng), big(rng), big(rng)}, r[3] = {big(rng), big(rng), big(rng)};
    const long long b[3] = {a[1] * r[2] - a[2] * r[1], a[2] * r[0] - a[0] * r[2],
                            a[0] * r[1] - a[1] * r[0]};
    const Vec3 u(0, 0, 0),
        p(static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2]));
    const Vec3 q(static_cast<double>(b[0]), static_cast<double>(b[1]), static_cast<double>(b[2]));
    if (q.isZero()) continue;
    const Vec3 v = p + q;  // exact: integers below 2^53
    ASSERT_EQ(corner.cot(p, q, u), 0);
    ASSERT_EQ(quad.delaunay(p, q, u, v), 0);
    EXPECT_EQ(cot_sign(p, q, u), Sign::zero);
    EXPECT_EQ(cot_sign(p, q, v), Sign::zero);
    EXPECT_EQ(delaunay_sign(p, q, u, v), Sign::zero);
    zero_doubles_wrong += (p - u).dot(q - u) != 0.0;
    for (int coord = 0; coord < 3; ++coord)
      for (double towards : {-kInf, kInf}) {
        const Vec3 pp = nudged(p, coord, towards);
        ASSERT_EQ(as_int(cot_sign(pp, q, u)), corner.cot(pp, q, u));
        ASSERT_EQ(as_int(delaunay_sign(pp, q, u, v)), quad.delaunay(pp, q, u, v));
      }
  }
  EXPECT_GT(zero_doubles_wrong, 0) << "the construction should defeat a plain dot product";
}

// --- orient3d -------------------------------------------------------------------------

TEST(Orient3d, CoplanarIsZeroAndOneUlpOffTakesTheSignOfTheNormal) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> small(-50, 50);
  for (const Vec3& o : {Vec3(0, 0, 0), Vec3(1e6, -1e6, 1e6), Vec3(0.5, 0.25, -0.125)}) {
    for (int trial = 0; trial < 200; ++trial) {
      const std::array<long long, 3> e1 = {small(rng), small(rng), small(rng)};
      const std::array<long long, 3> e2 = {small(rng), small(rng), small(rng)};
      const std::array<long long, 3> n = {e1[1] * e2[2] - e1[2] * e2[1],
                                          e1[2] * e2[0] - e1[0] * e2[2],
                                          e1[0] * e2[1] - e1[1] * e2[0]};
      if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
      const int i = small(rng) % 5, j = small(rng) % 5;
      const Vec3 a = o;
      const Vec3 b = o + Vec3(static_cast<double>(e1[0]), static_cast<double>(e1[1]),
                              static_cast<double>(e1[2]));
      const Vec3 c = o + Vec3(static_cast<double>(e2[0]), static_cast<double>(e2[1]),
                              static_cast<double>(e2[2]));
      const Vec3 d = o + static_cast<double>(i) * (b - o) + static_cast<double>(j) * (c - o);
      ASSERT_EQ(reference_orient3d(a, b, c, d), 0);
      ASSERT_EQ(orient3d(a, b, c, d), Sign::zero);
      for (int coord = 0; coord < 3; ++coord) {
        if (n[coord] == 0) continue;
        for (double towards : {-kInf, kInf}) {
          // det changes by delta * n[coord], delta of the sign of `towards`.
          const int expected = (n[coord] > 0 ? 1 : -1) * (towards > 0 ? 1 : -1);
          const Vec3 dd = nudged(d, coord, towards);
          ASSERT_EQ(reference_orient3d(a, b, c, dd), expected);
          ASSERT_EQ(as_int(orient3d(a, b, c, dd)), expected);
          ASSERT_EQ(as_int(orient3d(b, a, c, dd)), -expected);  // odd permutation
        }
      }
    }
  }
}

TEST(Orient3d, AgreesWithLeibnizDeterminantOnRandomPoints) {
  for (const Quad& k : random_quads(31337, 2000)) {
    ASSERT_EQ(as_int(orient3d(k.p, k.q, k.u, k.v)), reference_orient3d(k.p, k.q, k.u, k.v))
        << k.p.transpose() << " | " << k.q.transpose() << " | " << k.u.transpose() << " | "
        << k.v.transpose();
  }
  EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), Sign::positive);
  EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, -1)), Sign::negative);
}

// --- collinear ------------------------------------------------------------------------

TEST(Collinear, ExactLinesAndOneUlpOff) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> small(-40, 40);
  for (const Vec3& o : {Vec3(0, 0, 0), Vec3(1e6, 1e6, -1e6), Vec3(0.375, -7, 0x1p-10)}) {
    for (int trial = 0; trial < 300; ++trial) {
      const Vec3 d(small(rng), small(rng), small(rng));
      if (d.isZero()) continue;
      const int k = small(rng);
      const Vec3 a = o, b = o + d, c = o + static_cast<double>(k) * d;
      ASSERT_TRUE(reference_collinear(a, b, c));
      ASSERT_TRUE(collinear(a, b, c)) << d.transpose() << " k=" << k;
      ASSERT_TRUE(collinear(c, a, b));
      for (int coord = 0; coord < 3; ++coord) {
        // Off the line unless d is parallel to this axis.
        const Vec3 cc = nudged(c, coord, kInf);
        const bool expected = reference_collinear(a, b, cc);
        ASSERT_EQ(collinear(a, b, cc), expected);
        if (d[(coord + 1) % 3] != 0 || d[(coord + 2) % 3] != 0) {
          ASSERT_FALSE(collinear(a, b, cc));
        }
      }
    }
  }
  // Coincident points count as collinear.
  EXPECT_TRUE(collinear(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(-5, 0, 1)));
  EXPECT_TRUE(collinear(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3)));
  EXPECT_FALSE(collinear(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)));
  // Tiny and huge magnitudes are outside the filter's range.
  const double t = 1e-200, h = 1e200;
  EXPECT_TRUE(collinear(Vec3(0, 0, 0), Vec3(t, t, t), Vec3(3 * t, 3 * t, 3 * t)));
  EXPECT_FALSE(collinear(Vec3(0, 0, 0), Vec3(t, t, t), Vec3(3 * t, 3 * t, 2 * t)));
  EXPECT_TRUE(collinear(Vec3(0, 0, 0), Vec3(h, h, 0), Vec3(-2 * h, -2 * h, 0)));
  EXPECT_FALSE(collinear(Vec3(0, 0, 0), Vec3(h, h, 0), Vec3(-2 * h, -2 * h, h)));
}

// Exactly collinear points whose differences are not exact in doubles: all
// three are multiples s w of a small integer direction w, with s a large power
// of two for a and a 49-bit number near 1 for b, so b - a rounds differently
// per component and a plain cross product of the differences is not zero.
TEST(Collinear, ExactLinesWithInexactDifferences) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> small(-7, 7);
  std::uniform_int_distribution<long long> bits(0, (1LL << 48) - 1);
  std::uniform_int_distribution<int> power(30, 60);
  int doubles_wrong = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 w(small(rng), small(rng), small(rng));
    if (w.isZero()) continue;
    const double sa = std::ldexp(1.0, power(rng));
    const double sb = 1.0 + std::ldexp(static_cast<double>(bits(rng)), -48);  // 49 significant bits
    const Vec3 a = sa * w, b = sb * w, c = -3.0 * w;                          // all exact
    ASSERT_TRUE(reference_collinear(a, b, c));
    EXPECT_TRUE(collinear(a, b, c));
    EXPECT_TRUE(collinear(b, a, c));
    doubles_wrong += !(b - a).cross(c - a).isZero();
    for (int coord = 0; coord < 3; ++coord) {
      const Vec3 bb = nudged(b, coord, kInf);
      ASSERT_EQ(collinear(a, bb, c), reference_collinear(a, bb, c));
    }
  }
  EXPECT_GT(doubles_wrong, 0) << "the construction should defeat a plain cross product";
}

TEST(Collinear, AgreesWithHeronOnRandomTriples) {
  for (const Quad& k : random_quads(4242, 2000)) {
    ASSERT_EQ(collinear(k.p, k.q, k.u), reference_collinear(k.p, k.q, k.u))
        << k.p.transpose() << " | " << k.q.transpose() << " | " << k.u.transpose();
  }
}

// --- counters ---------------------------------------------------------------------------

// A tie cannot be decided by a rounded evaluation: the exact path must run.
// A clear case must not pay for it.
TEST(PredicateCounters, TiesTakeTheExactPathAndClearCasesDoNot) {
  PredicateCounters& c = predicate_counters();
  const Vec3 p(-25, 0, 0), q(24, 7, 0), u(7, 24, 0), v(15, -20, 0);  // cocircular, r = 25
  struct Probe {
    const char* name;
    std::function<Sign()> call;
    Sign expected;
    bool tie;
  };
  const std::vector<Probe> probes = {
      {"delaunay_sign tie", [&] { return delaunay_sign(p, q, u, v); }, Sign::zero, true},
      {"cot_sign tie", [&] { return cot_sign(Vec3(3, 4, 0), Vec3(-4, 3, 0), Vec3(0, 0, 0)); },
       Sign::zero, true},
      {"orient3d tie", [&] { return orient3d(p, q, u, v); }, Sign::zero, true},
      {"delaunay_sign clear",
       [&] {
         return delaunay_sign(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0));
       },
       Sign::negative, false},
      {"cot_sign clear", [&] { return cot_sign(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, -1, 0)); },
       Sign::positive, false},
      {"orient3d clear",
       [&] { return orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)); },
       Sign::positive, false},
  };
  for (const Probe& probe : probes) {
    c = PredicateCounters{};
    EXPECT_EQ(probe.call(), probe.expected) << probe.name;
    if (probe.tie) {
      EXPECT_GE(c.exact, 1u) << probe.name;
    } else {
      EXPECT_EQ(c.exact, 0u) << probe.name;
      EXPECT_GE(c.filtered, 1u) << probe.name;
    }
  }
  c = PredicateCounters{};
  EXPECT_TRUE(collinear(Vec3(1, 1, 1), Vec3(2, 3, 4), Vec3(3, 5, 7)));
  EXPECT_GE(c.exact, 1u);
}

// Counters are thread-local: work on another thread does not show up here.
TEST(PredicateCounters, AreThreadLocal) {
  PredicateCounters& c = predicate_counters();
  c = PredicateCounters{};
  std::thread worker([] {
    for (int i = 0; i < 10; ++i) (void)cot_sign(Vec3(3, 4, 0), Vec3(-4, 3, 0), Vec3(0, 0, 0));
  });
  worker.join();
  EXPECT_EQ(c.exact, 0u);
  EXPECT_EQ(c.filtered, 0u);
}

// --- delaunay_sign_from_lengths ---------------------------------------------

// Reference: cot(alpha) + cot(beta) summed in 4096-bit floating point, each
// cotangent as (x + y - z) / sqrt(4xy - (x + y - z)^2) with a rounded square
// root; nullopt where that sum is too close to zero to trust, or a triangle is
// degenerate.
std::optional<int> lengths_reference(double e, double a, double b, double c, double d) {
  constexpr unsigned kBits = 4096;
  auto cot = [&](double z0, double x0, double y0) -> std::optional<mpf_class> {
    const mpf_class z(z0 * 1.0, kBits), x(x0, kBits), y(y0, kBits);
    const mpf_class dd(x * x + y * y - z * z, kBits);
    const mpf_class q(4 * x * x * y * y - dd * dd, kBits);
    if (sgn(q) <= 0) return std::nullopt;
    return mpf_class(dd / sqrt(q), kBits);
  };
  const auto c1 = cot(e, a, b), c2 = cot(e, c, d);
  if (!c1 || !c2) return std::nullopt;
  const mpf_class sum(*c1 + *c2, kBits);
  const mpf_class scale(abs(*c1) + abs(*c2) + 1, kBits);
  if (abs(sum) <= scale * mpf_class(std::ldexp(1.0, -3000), kBits)) return std::nullopt;
  return sgn(sum);
}

TEST(DelaunaySignFromLengths, AgreesWithHighPrecisionSumOnRandomQuads) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> len(0.1, 10.0);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const double e = len(rng), a = len(rng), b = len(rng), c = len(rng), d = len(rng);
    const std::optional<int> expected = lengths_reference(e, a, b, c, d);
    if (!expected) continue;
    ASSERT_EQ(as_int(delaunay_sign_from_lengths(e, a, b, c, d)), *expected)
        << e << " " << a << " " << b << " " << c << " " << d;
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

// Sides 3, 4, 5 have exact squares and a right angle opposite 5; a side moved
// by an ulp or two decides. With f(b) = cot of the angle opposite 5 in the
// triangle (5, 3, b): f(4) = 0, f'(4) = 1/3 > 0 and f''(4) = -1/6 < 0, so
// f(4 + 2u) + f(4 - u) > 0 (first order), f(4 + u) + f(4 - 2u) < 0, and
// f(4 + u) + f(4 - u) = f''(4) u^2 + ... < 0 (second order: about 1e-31).
TEST(DelaunaySignFromLengths, RightAnglesAreTiesAndUlpsDecide) {
  const double u = std::ldexp(1.0, -50);  // one ulp of 4 upwards, two downwards
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, 4, 3, 4), Sign::zero);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 4, 3, 3, 4), Sign::zero);
  EXPECT_EQ(delaunay_sign_from_lengths(std::nextafter(5.0, 6.0), 3, 4, 3, 4), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(std::nextafter(5.0, 4.0), 3, 4, 3, 4), Sign::positive);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, std::nextafter(4.0, 5.0), 3, 4), Sign::positive);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, 4, 3, std::nextafter(4.0, 3.0)), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, 4 + 2 * u, 3, 4 - u), Sign::positive);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, 4 + u, 3, 4 - 2 * u), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 3, 4 + u, 3, 4 - u), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 4 - u, 3, 4 + u, 3), Sign::negative);
  // The same quads at 2^-300 and 2^300: outside the filter's range, exact.
  for (const int k : {-300, 300}) {
    const auto s = [k](double x) { return std::ldexp(x, k); };
    EXPECT_EQ(delaunay_sign_from_lengths(s(5), s(3), s(4), s(3), s(4)), Sign::zero);
    EXPECT_EQ(delaunay_sign_from_lengths(s(5), s(3), s(4 + u), s(3), s(4 - u)), Sign::negative);
    EXPECT_EQ(delaunay_sign_from_lengths(s(5), s(3), s(4 + 2 * u), s(3), s(4 - u)), Sign::positive);
  }
}

TEST(DelaunaySignFromLengths, DegenerateTrianglesFollowTheDocumentedInfinities) {
  // (3; 1, 2): straight angle opposite 3 (-inf); (1; 2, 3): zero angle (+inf).
  EXPECT_EQ(delaunay_sign_from_lengths(3, 1, 2, 3, 3), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(3, 3, 3, 1, 2), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(1, 2, 3, 1, 1), Sign::positive);
  EXPECT_EQ(delaunay_sign_from_lengths(3, 1, 2, 1, 2), Sign::negative);  // -inf - inf
  EXPECT_EQ(delaunay_sign_from_lengths(1, 2, 3, 2, 3), Sign::positive);  // +inf + inf
  EXPECT_EQ(delaunay_sign_from_lengths(2, 1, 3, 1, 1), Sign::zero);      // +inf - inf
  // Sides that break the triangle inequality (rounded lengths can): as the
  // degenerate triangle with the same sign of x + y - z.
  EXPECT_EQ(delaunay_sign_from_lengths(2, 1, 4, 2, 2), Sign::positive);
  EXPECT_EQ(delaunay_sign_from_lengths(5, 1, 2, 4, 4), Sign::negative);
  // One ulp short of straight: a needle, still a huge negative cotangent.
  EXPECT_EQ(delaunay_sign_from_lengths(std::nextafter(3.0, 2.0), 1, 2, 3, 3), Sign::negative);
  EXPECT_EQ(delaunay_sign_from_lengths(kInf, 1, 2, 3, 3), Sign::zero);
  EXPECT_EQ(delaunay_sign_from_lengths(3, 1, 2, std::nan(""), 3), Sign::zero);
}

// --- normals_dot_sign ----------------------------------------------------------

// Reference: the two normals as exact cross products, then their dot product
// (not Lagrange's identity).
int normals_reference(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  auto diff = [](const Vec3& a, const Vec3& b) {
    return std::array<mpq_class, 3>{mpq_class(a.x()) - b.x(), mpq_class(a.y()) - b.y(),
                                    mpq_class(a.z()) - b.z()};
  };
  auto cross = [](const std::array<mpq_class, 3>& a, const std::array<mpq_class, 3>& b) {
    return std::array<mpq_class, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                    a[0] * b[1] - a[1] * b[0]};
  };
  const auto n0 = cross(diff(q, p), diff(u, p));  // face (p, q, u)
  const auto n1 = cross(diff(p, q), diff(v, q));  // face (q, p, v)
  return sgn(mpq_class(n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]));
}

TEST(NormalsDotSign, AgreesWithExactCrossProductsOnRandomQuads) {
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> x(-1.0, 1.0);
  auto point = [&] { return Vec3(x(rng), x(rng), x(rng)); };
  for (int i = 0; i < 4000; ++i) {
    const Vec3 p = point(), q = point(), u = point(), v = point();
    ASSERT_EQ(as_int(normals_dot_sign(p, q, u, v)), normals_reference(p, q, u, v));
  }
}

// Faces (p, q, u) and (q, p, v) at exactly 90 degrees, around (1, 1, 1) so
// that an ulp of a coordinate is an ulp of 1: v moved by an ulp in y tilts the
// second face towards the first (a fold) or away from it.
TEST(NormalsDotSign, RightDihedralIsZeroAndOneUlpDecides) {
  const Vec3 p(1, 1, 1), q(2, 1, 1), u(1, 2, 1);
  const double up = std::nextafter(1.0, 2.0), down = std::nextafter(1.0, 0.0);
  EXPECT_EQ(normals_dot_sign(p, q, u, Vec3(1, 1, 2)), Sign::zero);
  EXPECT_EQ(normals_reference(p, q, u, Vec3(1, up, 2)), -1);  // the hand derivation, checked
  EXPECT_EQ(normals_dot_sign(p, q, u, Vec3(1, up, 2)), Sign::negative);
  EXPECT_EQ(normals_dot_sign(p, q, u, Vec3(1, down, 2)), Sign::positive);
  // Flat (dihedral 180 degrees) and folded flat (0 degrees).
  EXPECT_EQ(normals_dot_sign(p, q, u, Vec3(1, 0, 1)), Sign::positive);
  EXPECT_EQ(normals_dot_sign(p, q, u, Vec3(1, 3, 1)), Sign::negative);
  // A degenerate face (u on the line pq) has a zero normal.
  EXPECT_EQ(normals_dot_sign(p, q, Vec3(3, 1, 1), Vec3(1, 1, 2)), Sign::zero);
  // Far out of the filter's range: exact, same answers.
  for (const int k : {-400, 400}) {
    const auto s = [k](const Vec3& a) {
      return Vec3(std::ldexp(a.x(), k), std::ldexp(a.y(), k), std::ldexp(a.z(), k));
    };
    EXPECT_EQ(normals_dot_sign(s(p), s(q), s(u), s(Vec3(1, up, 2))), Sign::negative);
    EXPECT_EQ(normals_dot_sign(s(p), s(q), s(u), s(Vec3(1, down, 2))), Sign::positive);
  }
}

// The squared distance to a triangle's plane against det^2 / |n|^2 in
// rationals (the Leibniz determinant, the cross product written out): caps
// (the third corner 1e-4 to 1e-14 off the middle of the long side, where no
// corner gives the normal in floating point: the exact path) within 1e-15
// relative, ordinary triangles within some 50 ulps of the distance to the
// corner.
TEST(SquaredDistanceToPlane, MatchesRationalsOnCapsAndOrdinaryTriangles) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const bool cap = k % 2 == 0;
    const Vec3 c =
        cap ? Vec3(0.5 * (a + b) + std::pow(10.0, -4.0 - k % 11) * Vec3(u(rng), u(rng), u(rng)))
            : Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = (a + b + c) / 3.0 + std::pow(10.0, -1.0 - k % 9) * Vec3(u(rng), u(rng), u(rng));
    const Q3 qa = exact(a), r0 = sub(exact(b), qa), r1 = sub(exact(c), qa), r2 = sub(exact(d), qa);
    const Q3 n = {r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2],
                  r0[0] * r1[1] - r0[1] * r1[0]};
    const mpq_class nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (sgn(nn) == 0) continue;
    const mpq_class det = r0[0] * r1[1] * r2[2] + r0[1] * r1[2] * r2[0] + r0[2] * r1[0] * r2[1] -
                          r0[2] * r1[1] * r2[0] - r0[1] * r1[0] * r2[2] - r0[0] * r1[2] * r2[1];
    const double want = std::sqrt(mpq_class(det * det / nn).get_d());
    const double got = std::sqrt(squared_distance_to_plane(a, b, c, d));
    const double reach =
        std::sqrt(std::max({sq_dist(d, a).get_d(), sq_dist(d, b).get_d(), sq_dist(d, c).get_d()}));
    EXPECT_NEAR(got, want, cap ? 1e-15 * want : 64 * 2.3e-16 * reach) << k;
  }
}

// orient2d against GMP on the same doubles, at every scale: products of
// tiny differences underflow (1e-200 * 1e-200 is 0 in doubles), which made a
// clear turn collinear; and random triples, and exact collinear ones.
TEST(Orient2d, AgreesWithExactArithmeticAtEveryScale) {
  const auto exact = [](double ax, double ay, double bx, double by, double cx, double cy) {
    const mpq_class e = (mpq_class(bx) - mpq_class(ax)) * (mpq_class(cy) - mpq_class(ay)) -
                        (mpq_class(by) - mpq_class(ay)) * (mpq_class(cx) - mpq_class(ax));
    return sgn(e);
  };
  for (const double s : {1.0, 1e-150, 1e-200, 1e-300, 1e-310, 4.9e-324, 1e150, 1e300}) {
    SCOPED_TRACE(s);
    EXPECT_EQ(orient2d(0, 0, 2 * s, 0, 2 * s, s), Sign::positive);
    EXPECT_EQ(orient2d(0, 0, 2 * s, s, 2 * s, 0), Sign::negative);
    EXPECT_EQ(orient2d(0, 0, s, s, 2 * s, 2 * s), Sign::zero);
  }
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> exponent(-1070, 1000);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, exponent(rng));
    std::array<double, 6> c{};
    for (double& x : c) x = unit(rng) * scale;
    if (i % 3 == 0) {  // collinear in exact arithmetic: c = a + 2 (b - a) where exact
      c[4] = c[0];
      c[5] = c[1];
    }
    EXPECT_EQ(as_int(orient2d(c[0], c[1], c[2], c[3], c[4], c[5])),
              exact(c[0], c[1], c[2], c[3], c[4], c[5]))
        << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3] << ' ' << c[4] << ' ' << c[5];
  }
}

}  // namespace
}  // namespace delmesh
