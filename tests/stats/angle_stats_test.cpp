// surface_stats against a brute-force oracle: every corner's angle by atan2 in
// long double, the area by Heron's formula.

#include "delmesh/stats/angle_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

struct Oracle {
  long double min_deg = 1000, max_deg = -1, area = 0;
  std::size_t below = 0, above = 0, corners = 0;
};

Oracle brute_force(const IndexedMesh& in) {
  Oracle o;
  for (const Triangle& t : in.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = in.positions[t[k]];
      const Vec3& b = in.positions[t[(k + 1) % 3]];
      const Vec3& c = in.positions[t[(k + 2) % 3]];
      const long double ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
      const long double vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
      const long double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      const long double deg =
          std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ux * vx + uy * vy + uz * vz) * 180.0L /
          std::numbers::pi_v<long double>;
      o.min_deg = std::min(o.min_deg, deg);
      o.max_deg = std::max(o.max_deg, deg);
      o.below += deg < 30;
      o.above += deg > 120;
      ++o.corners;
      if (k == 0) o.area += 0.5L * std::sqrt(cx * cx + cy * cy + cz * cz);
    }
  }
  return o;
}

// The callers' meshes have no corner within rounding of 30 or 120 degrees,
// so the percentages are exact.
void expect_matches_brute_force(const IndexedMesh& in) {
  const auto m = test::build(in);
  const SurfaceStats s = surface_stats(m.mesh, m.positions);
  const Oracle o = brute_force(in);
  EXPECT_EQ(s.angles.corners, o.corners);
  // Relative: a sliver's smallest angle can be below 1e-190 degrees.
  EXPECT_NEAR(s.angles.min_deg, static_cast<double>(o.min_deg),
              1e-12 * static_cast<double>(o.min_deg));
  EXPECT_NEAR(s.angles.max_deg, static_cast<double>(o.max_deg), 1e-9);
  EXPECT_EQ(s.angles.pct_below_30,
            100.0 * static_cast<double>(o.below) / static_cast<double>(o.corners));
  EXPECT_EQ(s.angles.pct_above_120,
            100.0 * static_cast<double>(o.above) / static_cast<double>(o.corners));
  EXPECT_NEAR(s.area, static_cast<double>(o.area), 1e-12 * static_cast<double>(o.area));
}

TEST(SurfaceStats, MatchesBruteForceOnEveryFamily) {
  for (const Family family :
       {Family::torus_knot, Family::noisy_sphere, Family::thin_slab, Family::cylinder,
        Family::planar_random, Family::hemisphere, Family::bumpy_torus, Family::tetrahedron}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const IndexedMesh in = generate(family, {.seed = seed});
      SCOPED_TRACE(::testing::Message() << to_string(family) << " seed " << seed);
      expect_matches_brute_force(in);
    }
  }
}

// Degenerate corners: a zero-length side gives angle 0, a straight angle 180.
TEST(SurfaceStats, CollinearFaceHasAStraightAngle) {
  IndexedMesh in;
  in.positions = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  in.triangles = {{0, 1, 3}, {0, 2, 1}};  // the second face is flat: 180 degrees at vertex 2
  const auto m = test::build(in);
  const SurfaceStats s = surface_stats(m.mesh, m.positions);
  EXPECT_DOUBLE_EQ(s.angles.max_deg, 180.0);
  EXPECT_DOUBLE_EQ(s.angles.min_deg, 0.0);
  EXPECT_NEAR(s.area, 1.0, 1e-15);
}


// Slivers whose sides differ by factors beyond 1e150: squared, the short side
// vanishes beside the long one, so the angles and the area must not come from
// squares of sides scaled together. The brute force's long double has the
// range for them. No corner is near 30 or 120 degrees.
TEST(SurfaceStats, SliversWithSidesFarApartKeepTheirAnglesAndArea) {
  const Vec3 dir_b(0.3, 0.5, 0.7), dir_c(0.9, -0.2, 0.1);
  for (const auto& [eps, scale] : std::vector<std::pair<double, double>>{{1e-100, 1},
                                                                         {1e-160, 1},
                                                                         {1e-200, 1},
                                                                         {1e-300, 1},
                                                                         {1e-150, 1e150},
                                                                         {1e-200, 1e100},
                                                                         {1e-100, 1e-190},
                                                                         {1e-250, 1e250}}) {
    SCOPED_TRACE(::testing::Message() << "short side " << eps << ", long side " << scale);
    IndexedMesh in;
    in.positions = {{0, 0, 0}, eps * scale * dir_b, scale * dir_c};
    in.triangles = {{0, 1, 2}};
    expect_matches_brute_force(in);
    // The right triangle of legs eps and 1, in the axes.
    in.positions = {{0, 0, 0}, {eps * scale, 0, 0}, {0, scale, 0}};
    expect_matches_brute_force(in);
  }
  // A fan whose rim alternates between radii 1e-200, 1e100, 1e150 and
  // 1e-150: its faces mix sides whose squares underflow and overflow.
  IndexedMesh fan;
  fan.positions = {{0, 0, 0}};
  const double radii[] = {1e-200, 1e100, 1e150, 1e-150};
  for (int k = 0; k < 16; ++k) {
    const double t = 0.35 * k, r = radii[k % 4] * (1 + 0.1 * k);
    fan.positions.push_back(r * Vec3(std::cos(t), std::sin(t), 0.05 * k));
  }
  for (std::uint32_t k = 1; k < 16; ++k) fan.triangles.push_back({0, k, k + 1});
  SCOPED_TRACE("fan");
  expect_matches_brute_force(fan);
}

// On any number of threads the faces go in the same chunks and are merged
// in the same order: the same bits as the one-thread pass, on meshes of many
// chunks with areas of every size (the area is a compensated sum, whose last
// bits depend on the order), and the brute force's figures.
TEST(SurfaceStats, EveryThreadCountGivesTheSameBits) {
  for (const Family family : {Family::noisy_sphere, Family::planar_random, Family::bumpy_torus}) {
    const IndexedMesh in = generate(family, {.seed = 4, .target_faces = 60000});
    SCOPED_TRACE(to_string(family));
    const auto m = test::build(in);
    const SurfaceStats one = surface_stats(m.mesh, m.positions);
    const Oracle o = brute_force(in);
    EXPECT_EQ(one.angles.corners, o.corners);
    EXPECT_NEAR(one.area, static_cast<double>(o.area), 1e-12 * static_cast<double>(o.area));
    for (const int threads : {0, 1, 2, 3, 8}) {
      const SurfaceStats s = surface_stats(m.mesh, m.positions, threads);
      EXPECT_EQ(s.area, one.area) << threads << " threads";
      EXPECT_EQ(s.angles.min_deg, one.angles.min_deg) << threads << " threads";
      EXPECT_EQ(s.angles.max_deg, one.angles.max_deg) << threads << " threads";
      EXPECT_EQ(s.angles.pct_below_30, one.angles.pct_below_30) << threads << " threads";
      EXPECT_EQ(s.angles.pct_above_120, one.angles.pct_above_120) << threads << " threads";
      EXPECT_EQ(s.angles.corners, one.angles.corners) << threads << " threads";
    }
  }
}

TEST(AngleStats, PositionCountThrows) {
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { (void)angle_stats(m, p); });
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { (void)surface_stats(m, p); });
  test::expect_position_count_errors(
      test::diamond(), [](HalfedgeMesh& m, Positions& p) { (void)surface_stats(m, p, 2); });
  const auto d = test::build(test::diamond());
  EXPECT_THROW((void)surface_stats(d.mesh, d.positions, -1), InputError);
}

}  // namespace
}  // namespace delmesh
