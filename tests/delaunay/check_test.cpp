// check_delaunay against the independent check (squared lengths in GMP) on
// random inputs: every count, the verdict per boundary mode, and the worst
// edge (angles recomputed here by the law of cosines in long double).

#include "delmesh/delaunay/check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/generate/generate.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

// Angle at `apex` in triangle (apex, p, q), law of cosines.
long double corner_angle(const Vec3& apex, const Vec3& p, const Vec3& q) {
  auto d2 = [](const Vec3& a, const Vec3& b) {
    long double s = 0;
    for (int i = 0; i < 3; ++i) {
      const long double d = static_cast<long double>(a[i]) - static_cast<long double>(b[i]);
      s += d * d;
    }
    return s;
  };
  const long double a = d2(apex, p), b = d2(apex, q), c = d2(p, q);
  return std::acos(std::clamp<long double>((a + b - c) / (2 * std::sqrt(a * b)), -1, 1));
}

long double reference_excess(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3 &p = pos[m.tail(h)], &q = pos[m.tip(h)];
  if (m.is_boundary(e)) {
    const Halfedge in = m.is_boundary(h) ? t : h;
    return corner_angle(pos[m.tip(m.next(in))], p, q) - std::numbers::pi_v<long double> / 2;
  }
  return corner_angle(pos[m.tip(m.next(h))], p, q) + corner_angle(pos[m.tip(m.next(t))], p, q) -
         std::numbers::pi_v<long double>;
}

void expect_check_agrees(const IndexedMesh& in) {
  const auto m = test::build(in);
  std::size_t interior = 0, boundary = 0, ties = 0, nld = 0, obtuse = 0;
  std::vector<int> sign(m.mesh.num_edges());
  for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
    const Edge e(i);
    sign[i] = test::independent_delaunay_sign(m.mesh, m.positions, e);
    const bool b = m.mesh.is_boundary(e);
    (b ? boundary : interior) += 1;
    ties += sign[i] == 0;
    if (sign[i] < 0) (b ? obtuse : nld) += 1;
  }
  for (BoundaryMode mode : {BoundaryMode::split, BoundaryMode::keep}) {
    SCOPED_TRACE(mode == BoundaryMode::split ? "split" : "keep");
    const CheckReport r = check_delaunay(m.mesh, m.positions, mode);
    EXPECT_EQ(r.interior_edges, interior);
    EXPECT_EQ(r.boundary_edges, boundary);
    EXPECT_EQ(r.nld_interior_edges, nld);
    EXPECT_EQ(r.obtuse_boundary_edges, obtuse);
    EXPECT_EQ(r.ties, ties);
    const bool fails = nld > 0 || (mode == BoundaryMode::split && obtuse > 0);
    EXPECT_EQ(r.is_delaunay, !fails);
    if (!fails) {
      EXPECT_FALSE(r.worst_edge.is_valid());
      EXPECT_EQ(r.max_excess_rad, 0.0);
      continue;
    }
    long double worst = -1;
    for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
      const bool counts =
          sign[i] < 0 && (mode == BoundaryMode::split || !m.mesh.is_boundary(Edge(i)));
      if (counts) worst = std::max(worst, reference_excess(m.mesh, m.positions, Edge(i)));
    }
    ASSERT_TRUE(r.worst_edge.is_valid());
    const std::uint32_t w = r.worst_edge.idx();
    EXPECT_LT(sign[w], 0) << "the worst edge is not a failing edge";
    if (mode == BoundaryMode::keep) {
      EXPECT_FALSE(m.mesh.is_boundary(r.worst_edge));
    }
    EXPECT_NEAR(r.max_excess_rad, static_cast<double>(worst), 1e-7);
    EXPECT_NEAR(static_cast<double>(reference_excess(m.mesh, m.positions, r.worst_edge)),
                static_cast<double>(worst), 1e-7);
  }
}

TEST(CheckDelaunay, WrongPositionCountThrows) {
  test::expect_position_count_errors(test::diamond(), [](HalfedgeMesh& m, Positions& p) {
    (void)check_delaunay(m, p, BoundaryMode::split);
  });
}

TEST(CheckDelaunay, AgreesWithIndependentCheckOnGeneratedMeshes) {
  for (Family f : all_families())
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(std::string(to_string(f)) + " seed " + std::to_string(seed));
      const IndexedMesh in = generate(f, {.seed = seed});
      expect_check_agrees(in);
      // And on the output, where most edges are close to the limit.
      const auto run = test::run_checked(in);
      expect_check_agrees({run.m.positions.raw(), run.m.mesh.triangles()});
    }
}

// Random height fields over a jittered grid with random diagonals (open, with
// boundary), some exactly planar, and a lattice where every diagonal is a tie.
TEST(CheckDelaunay, AgreesWithIndependentCheckOnRandomSurfaces) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(trial);
    IndexedMesh in;
    const int n = 7;
    const double jitter = trial % 3 == 0 ? 0.0 : 0.4, height = trial % 2 ? 0.0 : 0.5;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        in.positions.emplace_back(i + jitter * unit(rng), j + jitter * unit(rng),
                                  height * unit(rng));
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
    expect_check_agrees(in);
    if (jitter == 0.0 && height == 0.0) {
      // The unit lattice: every diagonal is a tie and so is every boundary
      // edge of a right-angled corner.
      const auto m = test::build(in);
      EXPECT_GE(check_delaunay(m.mesh, m.positions).ties, static_cast<std::size_t>(n * n));
    }
  }
}

TEST(CheckDelaunay, FixturesAndTheirRepairs) {
  for (const IndexedMesh& in :
       {test::diamond(0.5), test::diamond(1.0), test::fan(5), test::regular_tetrahedron(),
        test::spike(), test::thin_slab(), test::obtuse_triangle(), test::flat_tetrahedron(),
        test::cylinder_quad(), test::folded_diamond(0.5, 0.3)}) {
    expect_check_agrees(in);
    const auto run = test::run_checked(in);
    expect_check_agrees({run.m.positions.raw(), run.m.mesh.triangles()});
  }
}

}  // namespace
}  // namespace delmesh
