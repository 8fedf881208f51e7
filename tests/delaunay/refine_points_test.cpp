// The swap mode's split points (src/delaunay/refine_points.h) on hand-made
// triangles: Definition 4's point keeps the new boundary edges non-obtuse,
// and the 3-exposed points lie on their edges at half the shortest length.

#include "delaunay/refine_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace delmesh::detail {
namespace {

constexpr double kRight = std::numbers::pi / 2;

// The angle at y between the directions to x and z.
double angle(const Vec3& x, const Vec3& y, const Vec3& z) {
  const Vec3 u = x - y, v = z - y;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Parameter of x on [a, b], and its distance from that line.
double parameter(const Vec3& a, const Vec3& b, const Vec3& x, double& off) {
  const double t = (x - a).dot(b - a) / (b - a).squaredNorm();
  off = (a + t * (b - a) - x).norm();
  return t;
}

TEST(BoundarySplitPoint, NewBoundaryEdgesAreNotObtuse) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> cx(-0.2, 1.2), cy(0.01, 0.49);
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  int obtuse = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 c(cx(rng), cy(rng), 0);
    if (!(angle(a, c, b) > kRight)) continue;  // only obtuse boundary edges are split
    ++obtuse;
    for (const BoundarySplit rule : {BoundarySplit::interval, BoundarySplit::bisector}) {
      const Vec3 x = boundary_split_point(a, b, c, false, false, rule);
      double off = 0;
      const double t = parameter(a, b, x, off);
      EXPECT_GT(t, 0.0);
      EXPECT_LT(t, 1.0);
      EXPECT_LT(off, 1e-12);
      // [a, x] and [x, b] see c at no more than a right angle.
      EXPECT_LE(angle(a, c, x), kRight + 1e-9) << trial;
      EXPECT_LE(angle(x, c, b), kRight + 1e-9) << trial;
      if (rule == BoundarySplit::bisector) {
        EXPECT_NEAR(angle(a, c, x), angle(x, c, b), 1e-9);  // the paper's bisector
      }
    }
  }
  EXPECT_GT(obtuse, 500);
}

TEST(BoundarySplitPoint, BoundaryNeighbourStaysNonObtuseWhereItCan) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> cx(-0.2, 1.2), cy(0.01, 0.49);
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 c(cx(rng), cy(rng), 0);
    if (!(angle(a, c, b) > kRight)) continue;
    // [c, a] is a boundary edge too: in (a, x, c) its opposite angle, at x,
    // must stay at most a right angle as well, if some point allows it.
    bool possible = false;
    for (int i = 1; i < 2000 && !possible; ++i) {
      const Vec3 y = a + (i / 2000.0) * (b - a);
      possible = angle(a, c, y) < kRight - 1e-6 && angle(y, c, b) < kRight - 1e-6 &&
                 angle(a, y, c) < kRight - 1e-6;
    }
    if (!possible) continue;
    ++checked;
    const Vec3 x = boundary_split_point(a, b, c, true, false, BoundarySplit::interval);
    EXPECT_LE(angle(a, c, x), kRight + 1e-9) << trial;
    EXPECT_LE(angle(x, c, b), kRight + 1e-9) << trial;
    EXPECT_LE(angle(a, x, c), kRight + 1e-9) << trial;
  }
  EXPECT_GT(checked, 100);
}

TEST(Exposed3SplitPoints, OnEachEdgeAtHalfTheShortestLength) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> coord(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 w(coord(rng), coord(rng), coord(rng));
    std::array<Vec3, 3> ends;
    for (Vec3& e : ends) e = Vec3(coord(rng), coord(rng), coord(rng));
    const std::array<Vec3, 3> pts = exposed3_split_points(w, ends);
    const double shortest =
        std::min({(ends[0] - w).norm(), (ends[1] - w).norm(), (ends[2] - w).norm()});
    for (int i = 0; i < 3; ++i) {
      double off = 0;
      const double t = parameter(w, ends[i], pts[i], off);
      EXPECT_GT(t, 0.0);
      EXPECT_LE(t, 0.5 + 1e-12);  // never past the middle of its edge
      EXPECT_LT(off, 1e-12);
      EXPECT_NEAR((pts[i] - w).norm(), 0.5 * shortest, 1e-12);
    }
  }
}

}  // namespace
}  // namespace delmesh::detail
