// The planar oracle: in the plane, with boundary edges kept, make_delaunay
// must return THE Delaunay triangulation of the points (unique up to
// cocircular ties): no input point strictly inside any output triangle's
// circumcircle, by an exact in-circle test written here (GMP). No refinement
// is needed then (an NLD edge of an embedded planar triangulation has a convex
// quad and no opposing edge; boundary edges are kept; no features), so the
// vertices are exactly the input points.

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/generate/generate.h"

namespace delmesh {
namespace {

using test::run_checked;

// Brute force over every (face, point) pair: the number of points strictly
// inside a circumcircle, and the number of faces not strictly counter-clockwise.
struct EmptyCircleResult {
  std::size_t points_inside = 0;
  std::size_t bad_faces = 0;
};
EmptyCircleResult empty_circles(const HalfedgeMesh& m, const Positions& pos,
                                std::size_t num_points) {
  EmptyCircleResult r;
  for (const Triangle& t : m.triangles()) {
    const Vec3 &a = pos[Vertex(t[0])], &b = pos[Vertex(t[1])], &c = pos[Vertex(t[2])];
    if (test::orient2d_exact(a, b, c) <= 0) {
      ++r.bad_faces;
      continue;
    }
    for (std::uint32_t i = 0; i < num_points; ++i) {
      if (i == t[0] || i == t[1] || i == t[2]) continue;
      if (test::incircle(a, b, c, pos[Vertex(i)]) > 0) ++r.points_inside;
    }
  }
  return r;
}

// Checks the oracle on one planar input with BoundaryMode::keep.
void expect_planar_delaunay(const IndexedMesh& in) {
  const auto run = run_checked(in, {.boundary = BoundaryMode::keep});
  const MakeDelaunayReport& r = run.report;
  EXPECT_TRUE(r.converged());
  EXPECT_EQ(r.refined.total(), 0u);
  EXPECT_EQ(r.vertices_added, 0u);
  EXPECT_EQ(run.m.mesh.num_vertices(), in.positions.size());
  EXPECT_EQ(run.m.mesh.num_faces(), in.triangles.size());
  const auto res = empty_circles(run.m.mesh, run.m.positions, in.positions.size());
  EXPECT_EQ(res.points_inside, 0u) << "not the Delaunay triangulation";
  EXPECT_EQ(res.bad_faces, 0u) << "a flip folded a triangle over";
  // Flips re-triangulate the same domain: the exact total signed area is
  // unchanged.
  const auto input = test::build(in);
  EXPECT_EQ(test::exact_signed_area2(run.m.mesh, run.m.positions),
            test::exact_signed_area2(input.mesh, input.positions));
  for (const Vec3& p : run.m.positions.raw()) EXPECT_EQ(p.z(), 0.0);
}

std::vector<Vec3> random_points(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(unit(rng), unit(rng), 0.0);
  return pts;
}

// The oracle must be able to fail: the bad input itself is not Delaunay.
TEST(PlanarOracle, DetectsTheBadInputTriangulation) {
  const IndexedMesh in = test::sweep_triangulation(random_points(1, 80));
  const auto m = test::build(in);
  EXPECT_GT(empty_circles(m.mesh, m.positions, in.positions.size()).points_inside, 0u);
  EXPECT_EQ(empty_circles(m.mesh, m.positions, in.positions.size()).bad_faces, 0u);
}

TEST(PlanarOracle, RandomPointsSweepTriangulation) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    expect_planar_delaunay(
        test::sweep_triangulation(random_points(seed, 40 + 10 * static_cast<int>(seed))));
  }
}

TEST(PlanarOracle, RandomPointsScrambledByRandomFlips) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    const IndexedMesh sweep = test::sweep_triangulation(random_points(100 + seed, 80));
    expect_planar_delaunay(test::scramble_planar(sweep, seed, 2000));
  }
}

// Clustered points (a narrow band and a dense blob) with large offsets:
// near-degenerate circumcircles everywhere.
TEST(PlanarOracle, ClusteredPointsAtAnOffset) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Vec3> pts;
    const Vec3 offset(1e6, -3e6, 0.0);
    for (int i = 0; i < 40; ++i) pts.push_back(offset + Vec3(unit(rng), 1e-3 * unit(rng), 0.0));
    for (int i = 0; i < 40; ++i)
      pts.push_back(offset + Vec3(0.5 + 0.01 * unit(rng), 0.5 + 0.01 * unit(rng), 0.0));
    expect_planar_delaunay(test::scramble_planar(test::sweep_triangulation(pts), seed, 1500));
  }
}

// A square lattice: every lattice square is cocircular, so the Delaunay
// triangulation is far from unique and most edges are exact ties. Flips must
// stop at ties (no endless planar swapping) and leave no point strictly
// inside a circumcircle.
TEST(PlanarOracle, LatticeWithCocircularTies) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    IndexedMesh grid;
    const int n = 8;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) grid.positions.emplace_back(0.125 * i, 0.125 * j, 0.0);
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        grid.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        grid.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    const IndexedMesh in = test::scramble_planar(grid, seed, 3000);
    {
      const auto m = test::build(in);
      ASSERT_GT(empty_circles(m.mesh, m.positions, in.positions.size()).points_inside, 0u)
          << "scrambling should have made it non-Delaunay";
    }
    expect_planar_delaunay(in);
  }
}

// With boundary splitting the result is still planar Delaunay, now of the
// enlarged point set (the split points lie on the convex hull's edges), and
// no boundary angle is obtuse.
TEST(PlanarOracle, BoundarySplitKeepsThePlaneAndEmptyCircles) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const IndexedMesh in = test::sweep_triangulation(random_points(200 + seed, 60));
    const auto run = run_checked(in);
    ASSERT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.refined.total(), run.report.refined.boundary);
    const auto res = empty_circles(run.m.mesh, run.m.positions, run.m.mesh.num_vertices());
    EXPECT_EQ(res.points_inside, 0u);
    EXPECT_EQ(res.bad_faces, 0u);
    EXPECT_EQ(test::independent_check(run.m.mesh, run.m.positions).obtuse_boundary, 0u);
    test::expect_surface_preserved(in, run.m.mesh, run.m.positions);
  }
}

// The planar-random generator family.
TEST(PlanarOracle, PlanarRandomFamily) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    const IndexedMesh in = generate(Family::planar_random, {.seed = seed});
    for (const Vec3& p : in.positions) ASSERT_EQ(p.z(), 0.0);
    expect_planar_delaunay(in);
  }
}

}  // namespace
}  // namespace delmesh
