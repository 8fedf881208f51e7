// Ear clipping (src/repair/triangulate.cpp), against what a triangulation
// of a simple polygon is: n - 2 triangles, each turning the polygon's way,
// every side of the polygon used once and every diagonal twice (once each
// way), so a disk whose triangles do not overlap; and n - 2 triangles of the
// loop's corners for polygons that are not simple.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "delmesh/geometry/predicates.h"
#include "repair/soup.h"

namespace delmesh {
namespace {

using Tris = std::vector<std::array<std::uint32_t, 3>>;

// Corners in the (x, y) plane (z = 0, or the small bumps of `z`), turned
// into the plane x = 0 and reversed when `other_plane` (the normal then
// points along -x).
std::vector<Vec3> place(const std::vector<std::array<double, 2>>& xy, bool other_plane,
                        double bump = 0.0) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    const double z = bump * std::sin(7.0 * static_cast<double>(i));
    out.push_back(other_plane ? Vec3(z, xy[i][1], xy[i][0]) : Vec3(xy[i][0], xy[i][1], z));
  }
  return out;
}

// The loop's orientation in the plane its corners were placed in.
Sign turn(const std::vector<Vec3>& p, bool other_plane, std::uint32_t a, std::uint32_t b,
          std::uint32_t c) {
  // In the plane x = 0 the corners are (z, y): (y, z) is the mirror image.
  const auto u = [&](std::uint32_t i) { return other_plane ? p[i].z() : p[i].x(); };
  return orient2d(u(a), p[a].y(), u(b), p[b].y(), u(c), p[c].y());
}

void expect_triangulated_disk(const std::vector<Vec3>& p, bool other_plane, const Tris& t) {
  const auto n = static_cast<std::uint32_t>(p.size());
  ASSERT_EQ(t.size(), n - 2);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> used;
  for (const auto& [a, b, c] : t) {
    ASSERT_LT(std::max({a, b, c}), n);
    EXPECT_EQ(turn(p, other_plane, a, b, c), Sign::positive) << a << ' ' << b << ' ' << c;
    ++used[{a, b}];
    ++used[{b, c}];
    ++used[{c, a}];
  }
  for (const auto& [e, count] : used) {
    EXPECT_EQ(count, 1) << e.first << '-' << e.second;
    const bool side = e.second == (e.first + 1) % n;
    // A side once, in the loop's direction; a diagonal also the other way.
    EXPECT_EQ(used.count({e.second, e.first}), side ? 0u : 1u) << e.first << '-' << e.second;
  }
  for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(used.count({i, (i + 1) % n}), 1u) << i;
}

void expect_corner_triangles(std::size_t n, const Tris& t) {
  ASSERT_EQ(t.size(), n - 2);
  for (const auto& [a, b, c] : t) {
    EXPECT_LT(std::max({a, b, c}), n);
    EXPECT_TRUE(a != b && b != c && c != a);
  }
}

// A star-shaped polygon: random angles, random radii (reflex corners).
std::vector<std::array<double, 2>> star(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> r(0.2, 1.0);
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double rad = i % 2 == 0 ? 1.0 : r(rng);
    out.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  return out;
}

// A comb: teeth of height 1 along the x axis, on a spine at y = -1.
std::vector<std::array<double, 2>> comb(std::size_t teeth) {
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < teeth; ++i) {
    const double x = 2.0 * static_cast<double>(i);
    out.push_back({x, 0.0});
    out.push_back({x + 0.5, 1.0});
    out.push_back({x + 1.0, 0.0});
  }
  out.push_back({2.0 * static_cast<double>(teeth), -1.0});
  out.push_back({0.0, -1.0});
  // Counter-clockwise: the spine first.
  std::reverse(out.begin(), out.end());
  return out;
}

TEST(EarClip, SimplePolygonsBecomeDisksOfTrianglesThatDoNotOverlap) {
  std::mt19937_64 rng(29);
  for (const bool other_plane : {false, true})
    for (const std::size_t n : {4u, 5u, 6u, 9u, 40u, 257u}) {
      const std::vector<Vec3> p = place(star(n, rng), other_plane, 1e-3);
      expect_triangulated_disk(p, other_plane, repair_detail::ear_clip(p));
    }
  for (const bool other_plane : {false, true})
    for (const std::size_t teeth : {1u, 2u, 17u, 200u}) {
      const std::vector<Vec3> p = place(comb(teeth), other_plane);
      expect_triangulated_disk(p, other_plane, repair_detail::ear_clip(p));
    }
}

TEST(EarClip, CornersOnTheSidesAreNeverCutOff) {
  // A square with corners along its sides (T-junctions): every triangle
  // still turns left, so none of those corners is inside or on another's.
  std::vector<std::array<double, 2>> sq;
  const int k = 25;
  for (int i = 0; i < k; ++i) sq.push_back({static_cast<double>(i) / k, 0.0});
  for (int i = 0; i < k; ++i) sq.push_back({1.0, static_cast<double>(i) / k});
  for (int i = 0; i < k; ++i) sq.push_back({1.0 - static_cast<double>(i) / k, 1.0});
  for (int i = 0; i < k; ++i) sq.push_back({0.0, 1.0 - static_cast<double>(i) / k});
  const std::vector<Vec3> p = place(sq, false);
  expect_triangulated_disk(p, false, repair_detail::ear_clip(p));
}

TEST(EarClip, AHoleJoinedByABridgeIsCoveredOnce) {
  // A ring as one polygon (as exporters write faces with holes): the outer
  // circle, the bridge, the inner circle the other way, the bridge back; the
  // bridge's ends are two corners each. Covered once, the triangles' areas
  // add up to the ring's, and each turns left.
  for (const int k : {8, 13, 40}) {
    std::vector<std::array<double, 2>> xy;
    for (int i = 0; i < k; ++i) {
      const double a = 2 * std::numbers::pi * i / k;
      xy.push_back({2 * std::cos(a), 2 * std::sin(a)});
    }
    xy.push_back({2, 0});
    for (int i = 0; i < k; ++i) {
      const double a = -2 * std::numbers::pi * i / k;
      xy.push_back({std::cos(a), std::sin(a)});
    }
    xy.push_back({1, 0});
    const std::vector<Vec3> p = place(xy, false);
    SCOPED_TRACE(k);
    const Tris t = repair_detail::ear_clip(p);
    expect_triangulated_disk(p, false, t);
    double ring = 0, covered = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& u = p[i];
      const Vec3& v = p[(i + 1) % p.size()];
      ring += 0.5 * (u.x() * v.y() - v.x() * u.y());
    }
    for (const auto& [a, b, c] : t) covered += 0.5 * std::abs((p[b] - p[a]).cross(p[c] - p[a]).z());
    EXPECT_NEAR(covered, ring, 1e-12 * ring);
  }
}

// A polygon that touches itself at a corner (from a review): the ear the
// other copy of that corner blocked is found again once a clip elsewhere
// unblocks it (the earlier fallback clipped blindly: 7 of area for 3).
// Covered once: no triangle turns the wrong way, and the areas add up to
// the polygon's.
TEST(EarClip, APolygonThatTouchesItselfIsCoveredOnce) {
  const std::vector<std::vector<std::array<double, 2>>> loops = {
      {{2, 4}, {2, -1}, {3, -1}, {2, 4}, {3, 3}, {2, 5}}};
  for (const auto& xy : loops) {
    const std::vector<Vec3> p = place(xy, false);
    SCOPED_TRACE(p.size());
    const Tris t = repair_detail::ear_clip(p);
    expect_corner_triangles(p.size(), t);
    double area = 0, covered = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& u = p[i];
      const Vec3& v = p[(i + 1) % p.size()];
      area += 0.5 * (u.x() * v.y() - v.x() * u.y());
    }
    for (const auto& [a, b, c] : t) {
      EXPECT_NE(turn(p, false, a, b, c), Sign::negative) << a << ' ' << b << ' ' << c;
      covered += 0.5 * std::abs((p[b] - p[a]).cross(p[c] - p[a]).z());
    }
    EXPECT_EQ(covered, area);
  }
}

// An L of six corners, either way round, at the ends of the double range:
// near 1e-300 the plane's normal underflowed (every corner on one line) and
// the turns of tiny differences were called collinear; near 1e160 the
// normal was inf - inf.
TEST(EarClip, PolygonsAtEveryScaleBecomeDisks) {
  for (const double s : {1e-300, 1e-200, 1.0, 1e160, 1e300})
    for (const bool other_plane : {false, true}) {
      SCOPED_TRACE(s);
      std::vector<std::array<double, 2>> xy = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
      for (auto& [x, y] : xy) {
        x *= s;
        y *= s;
      }
      const std::vector<Vec3> p = place(xy, other_plane);
      expect_triangulated_disk(p, other_plane, repair_detail::ear_clip(p));
    }
}

TEST(EarClip, PolygonsThatAreNotSimpleStillGiveTheirTriangles) {
  // A bow tie, a figure of eight of 40 corners, every corner on one line,
  // and a loop through one point twice.
  const std::vector<std::vector<std::array<double, 2>>> loops = {
      {{0, 0}, {1, 1}, {1, 0}, {0, 1}},
      {},
      {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}},
      {{0, 0}, {1, 0}, {1, 1}, {0.5, 0.5}, {0, 1}, {-1, 1}, {-1, 0}, {0.5, 0.5}}};
  for (std::size_t i = 0; i < loops.size(); ++i) {
    std::vector<std::array<double, 2>> xy = loops[i];
    if (i == 1)
      for (int j = 0; j < 40; ++j) {
        const double a = 2 * std::numbers::pi * j / 40.0;
        xy.push_back({std::sin(a), std::sin(a) * std::cos(a)});
      }
    const std::vector<Vec3> p = place(xy, false);
    SCOPED_TRACE(i);
    expect_corner_triangles(p.size(), repair_detail::ear_clip(p));
  }
}

TEST(EarClip, PolygonsOfTensOfThousandsOfCornersAreTriangulated) {
  // A vector of corners scanned in full for every ear took 71 s on 10^5.
  std::mt19937_64 rng(30);
  const std::vector<Vec3> s = place(star(30000, rng), false);
  expect_triangulated_disk(s, false, repair_detail::ear_clip(s));
  const std::vector<Vec3> c = place(comb(33333), true);
  expect_triangulated_disk(c, true, repair_detail::ear_clip(c));
  std::vector<std::array<double, 2>> line;
  for (int i = 0; i < 100000; ++i) line.push_back({static_cast<double>(i), 0.0});
  const std::vector<Vec3> l = place(line, false);
  expect_corner_triangles(l.size(), repair_detail::ear_clip(l));
}

}  // namespace
}  // namespace delmesh
