// The fused scan (src/delaunay/scan.cpp) runs the exact predicate only beside
// corners that are not certainly acute. Checked against the predicate on every
// edge, on meshes with exact right angles and with ties one ulp away.

#include "delaunay/scan.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"
#include "stats/face_stats.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

std::vector<std::uint32_t> every_edge(const HalfedgeMesh& m, const Positions& pos,
                                      bool check_boundary) {
  std::vector<std::uint32_t> nld;
  for (std::size_t i = 0; i < m.num_edges(); ++i) {
    const Edge e(static_cast<std::uint32_t>(i));
    if (m.is_boundary(e) && !check_boundary) continue;
    if (!is_locally_delaunay(m, pos, e)) nld.push_back(e.idx());
  }
  return nld;
}

void expect_scan_matches(const IndexedMesh& in) {
  const auto m = test::build(in);
  for (const bool check_boundary : {true, false}) {
    SCOPED_TRACE(check_boundary ? "boundary checked" : "boundary kept");
    const detail::ScanResult scan = detail::scan_mesh(m.mesh, m.positions, {check_boundary, {}});
    EXPECT_EQ(scan.nld, every_edge(m.mesh, m.positions, check_boundary));
    const SurfaceStats plain = surface_stats(m.mesh, m.positions);
    EXPECT_EQ(scan.stats.angles.corners, plain.angles.corners);
    EXPECT_EQ(scan.stats.angles.min_deg, plain.angles.min_deg);
    EXPECT_EQ(scan.stats.angles.max_deg, plain.angles.max_deg);
    EXPECT_EQ(scan.stats.angles.pct_below_30, plain.angles.pct_below_30);
    EXPECT_EQ(scan.stats.angles.pct_above_120, plain.angles.pct_above_120);
    EXPECT_NEAR(scan.stats.area, plain.area, 1e-12 * plain.area);
  }
}

// A planar n x n grid of unit squares, each cut along a diagonal: every corner
// of 90 degrees is an exact tie for its edge's sum. `wiggle` moves every
// interior vertex by that many ulps, alternately, so that sums lie one or two
// ulps either side of pi.
IndexedMesh grid(int n, int wiggle) {
  IndexedMesh g;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      double x = i, y = j;
      if (wiggle != 0 && i > 0 && j > 0 && i < n && j < n) {
        const double dir = ((i + j) % 2 == 0) ? 1.0 : -1.0;
        for (int k = 0; k < wiggle; ++k) x = std::nextafter(x, dir * 1e9);
        if ((i * 7 + j) % 3 == 0) y = std::nextafter(y, -dir * 1e9);
      }
      g.positions.emplace_back(x, y, 0.0);
    }
  }
  auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        g.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        g.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      } else {
        g.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        g.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
  return g;
}

TEST(Scan, MatchesThePredicateOnEveryEdgeOfEveryFamily) {
  for (const Family family : all_families()) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE(::testing::Message() << to_string(family) << " seed " << seed);
      expect_scan_matches(generate(family, {.seed = seed}));
    }
  }
}

TEST(Scan, MatchesThePredicateOnTwoThreads) {
  // Above the size where the scan splits over its workers.
  const IndexedMesh in = generate(Family::planar_random, {.seed = 3, .target_faces = 30000});
  ASSERT_GT(in.triangles.size(), 20000u);
  expect_scan_matches(in);
  // Chunks go to whichever worker is free; the sums must not depend on it.
  const auto m = test::build(in);
  const double area = detail::scan_mesh(m.mesh, m.positions, {}).stats.area;
  detail::Workers two(2);
  detail::ScanOptions opt;
  opt.workers = &two;
  for (int run = 0; run < 10; ++run)
    EXPECT_EQ(detail::scan_mesh(m.mesh, m.positions, opt).stats.area, area);
}

TEST(Scan, RightAnglesAndUlpTies) {
  for (const int wiggle : {0, 1, 2}) {
    SCOPED_TRACE(::testing::Message() << "wiggle " << wiggle);
    const IndexedMesh g = grid(40, wiggle);
    expect_scan_matches(g);
    if (wiggle == 0) {
      // Every diagonal is an exact tie (two right angles): Delaunay.
      const auto m = test::build(g);
      EXPECT_TRUE(detail::scan_mesh(m.mesh, m.positions, {true, {}}).nld.empty());
    }
  }
}

// Faces whose squared side lengths leave the filter's range, alone or in
// products (a side of 1e-162 beside one of 1e117: the squares underflow or
// overflow while some products do not), and whole meshes far from unit scale.
TEST(Scan, MatchesThePredicateAtExtremeMagnitudes) {
  const std::vector<std::array<Vec3, 4>> diamonds = {
      {Vec3(1, 0, 0), Vec3(1, 2.7e-162, 1.5e-162), Vec3(1e117, 3e116, 0), Vec3(-1e117, 1e116, 5)},
      {Vec3(0, 0, 0), Vec3(1e-160, 0, 0), Vec3(5e-161, 1e-161, 0), Vec3(5e-161, -1e-162, 0)},
      {Vec3(0, 0, 0), Vec3(1e150, 0, 0), Vec3(5e149, 1e149, 0), Vec3(5e149, -1e148, 0)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-100, 0), Vec3(0.5, -1e-95, 1e-96)},
  };
  for (std::size_t i = 0; i < diamonds.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "diamond " << i);
    IndexedMesh d;
    d.positions.assign(diamonds[i].begin(), diamonds[i].end());
    d.triangles = {{0, 1, 2}, {1, 0, 3}};
    expect_scan_matches(d);
  }
  // Scaled by powers of two (exactly): the same NLD edges, the same angles,
  // and the area times the square of the scale, where the squared lengths
  // and cross products themselves under- or overflow.
  const IndexedMesh base = generate(Family::planar_random, {.seed = 2});
  const auto mb = test::build(base);
  const detail::ScanResult ref = detail::scan_mesh(mb.mesh, mb.positions, {});
  for (const int exponent : {-540, -500, 480, 510}) {
    SCOPED_TRACE(::testing::Message() << "scale 2^" << exponent);
    IndexedMesh g = base;
    for (Vec3& p : g.positions)
      p = Vec3(std::ldexp(p.x(), exponent), std::ldexp(p.y(), exponent),
               std::ldexp(p.z(), exponent));
    expect_scan_matches(g);
    const auto m = test::build(g);
    const detail::ScanResult scan = detail::scan_mesh(m.mesh, m.positions, {});
    EXPECT_EQ(scan.nld, ref.nld);
    EXPECT_NEAR(scan.stats.angles.min_deg, ref.stats.angles.min_deg, 1e-9);
    EXPECT_NEAR(scan.stats.angles.max_deg, ref.stats.angles.max_deg, 1e-9);
    EXPECT_EQ(scan.stats.angles.pct_below_30, ref.stats.angles.pct_below_30);
    EXPECT_EQ(scan.stats.angles.pct_above_120, ref.stats.angles.pct_above_120);
    if (exponent >= -500) {  // at 2^-540 the area itself is below the double range
      const double area = std::ldexp(scan.stats.area, -2 * exponent);
      EXPECT_NEAR(area, ref.stats.area, 1e-12 * ref.stats.area);
    }
  }
}

// The faces a scan hands to its face check (from both threads).
std::set<std::uint32_t> checked_faces(const test::MeshWithPositions& m) {
  std::mutex lock;
  std::set<std::uint32_t> visited;
  detail::ScanOptions opt;
  opt.check_face = [&](Face f, bool) {
    const std::lock_guard<std::mutex> g(lock);
    visited.insert(f.idx());
  };
  (void)detail::scan_mesh(m.mesh, m.positions, opt);
  return visited;
}

TEST(Scan, VisitsEveryFaceWithACornerNotSurelyAcute) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 5});
  const auto m = test::build(in);
  const std::set<std::uint32_t> visited = checked_faces(m);
  std::size_t needed = 0;
  for (std::size_t i = 0; i < m.mesh.num_faces(); ++i) {
    const Face f(static_cast<std::uint32_t>(i));
    Halfedge h = m.mesh.halfedge(f);
    bool surely_acute = true;
    for (int k = 0; k < 3; ++k, h = m.mesh.next(h))
      surely_acute &= cot_sign(m.positions[m.mesh.tail(h)], m.positions[m.mesh.tip(h)],
                               m.positions[m.mesh.tip(m.mesh.next(h))]) == Sign::positive;
    if (!surely_acute) {
      ++needed;
      EXPECT_TRUE(visited.count(f.idx())) << "face " << i;
    }
  }
  EXPECT_GT(needed, 0u);  // planar_random has obtuse corners
}

// The scan tells its face check which faces its filter certified proper
// (three distinct points, not on a line), so that only the others get the
// exact tests. No degenerate face may be certified, and nearly every other
// face should be, near-degenerate ones an ulp off a line included or not.
bool certified_proper(const Vec3& a, const Vec3& b, const Vec3& c) {
  detail::FaceStatsAccumulator acc;
  const Halfedge h0(0), h1(1), h2(2);
  return (acc.add(h0, h1, h2, a, b, c) & detail::FaceStatsAccumulator::kSurelyProper) != 0;
}

TEST(Scan, CertifiesNoDegenerateFaceAsProper) {
  std::mt19937 rng(3);
  auto small_int = [&] { return double(int(rng() % 41) - 20); };
  std::size_t degenerate = 0, generic = 0, generic_certified = 0, near_lines = 0;
  for (int i = 0; i < 20000; ++i) {
    const int scale = int(rng() % 200) - 100;  // within the filter's range
    auto at = [&](double x, double y, double z) {
      return Vec3(std::ldexp(x, scale), std::ldexp(y, scale), std::ldexp(z, scale));
    };
    const Vec3 o = at(small_int(), small_int(), small_int());
    const Vec3 v = at(small_int(), small_int(), small_int()) * 0.125;
    std::array<Vec3, 3> p;
    switch (i % 4) {
      case 0:  // on a line, exactly: o + s v with small integers s
        p = {o, o + double(1 + rng() % 7) * v, o - double(1 + rng() % 5) * v};
        break;
      case 1:  // two at one point
        p = {o, o, o + v};
        break;
      case 2: {  // an ulp off a line
        p = {o, o + 3.0 * v, o - 2.0 * v};
        const int k = int(rng() % 3);
        p[1][k] = std::nextafter(p[1][k], rng() % 2 ? 1e300 : -1e300);
        break;
      }
      default:  // anything
        p = {o, at(small_int(), small_int(), small_int()),
             at(small_int() * 0.3, small_int() * 0.7, small_int())};
        break;
    }
    std::shuffle(p.begin(), p.end(), rng);
    const bool degenerate_face =
        p[0] == p[1] || p[1] == p[2] || p[0] == p[2] || collinear(p[0], p[1], p[2]);
    const bool proper = certified_proper(p[0], p[1], p[2]);
    if (degenerate_face) {
      ++degenerate;
      EXPECT_FALSE(proper) << "face " << i << ": " << p[0].transpose() << " / "
                           << p[1].transpose() << " / " << p[2].transpose();
    } else if (i % 4 == 3) {
      ++generic;
      generic_certified += proper;
    } else {
      ++near_lines;
    }
  }
  EXPECT_GT(degenerate, 9000u);
  EXPECT_GT(near_lines, 4000u);
  // Generic faces are certified unless nearly flat (a fiftieth at most here).
  EXPECT_GT(generic_certified, generic * 49 / 50);
}

TEST(Scan, HandsACollinearFaceToItsCheckAsNotProper) {
  // Diamond whose upper apex lies on the diagonal [0, 1]: face 0 is collinear.
  const IndexedMesh in{{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.25, 0, 0), Vec3(0, -1, 0)},
                       {{0, 1, 2}, {1, 0, 3}}};
  const auto m = test::build(in);
  std::vector<std::pair<std::uint32_t, bool>> calls;
  detail::ScanOptions opt;
  opt.check_face = [&](Face f, bool proper) { calls.emplace_back(f.idx(), proper); };
  (void)detail::scan_mesh(m.mesh, m.positions, opt);
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.front(), std::make_pair(std::uint32_t{0}, false));
}

TEST(Scan, RethrowsFromTheFaceCheck) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 2, .target_faces = 30000});
  const auto m = test::build(in);
  detail::ScanOptions opt;
  opt.check_face = [](Face, bool) { throw std::runtime_error("refused"); };
  EXPECT_THROW((void)detail::scan_mesh(m.mesh, m.positions, opt), std::runtime_error);
}

TEST(Scan, ReportsTheLowestRefusedFace) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 4, .target_faces = 40000});
  const auto m = test::build(in);
  const std::set<std::uint32_t> visited = checked_faces(m);
  ASSERT_GT(visited.size(), 100u);
  // A face in the last quarter and one in the first: the threads meet them
  // in either order, the report names the lower one.
  const std::uint32_t high =
      *visited.lower_bound(static_cast<std::uint32_t>(in.triangles.size() * 3 / 4));
  const std::uint32_t low =
      *visited.lower_bound(static_cast<std::uint32_t>(in.triangles.size() / 8));
  detail::Workers two(2);
  for (int run = 0; run < 5; ++run) {
    detail::ScanOptions opt;
    opt.workers = run % 2 == 0 ? &two : nullptr;
    opt.check_face = [&](Face f, bool) {
      if (f.idx() == low || f.idx() == high) throw std::runtime_error(std::to_string(f.idx()));
    };
    try {
      (void)detail::scan_mesh(m.mesh, m.positions, opt);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), std::to_string(low));
    }
  }
}

TEST(ScanWorkers, EveryWorkerCountGivesTheSameScan) {
  // Each result equal, bit for bit, to the one-thread scan and to the
  // predicate on every edge, for worker counts below, at and above the
  // machine's; one Workers object serves many scans, as a run uses it.
  const IndexedMesh in = generate(Family::planar_random, {.seed = 5, .target_faces = 30000});
  ASSERT_GT(in.triangles.size(), 2 * detail::kScanParallelMinEdges / 3);
  const auto m = test::build(in);
  const std::vector<std::uint32_t> expected = every_edge(m.mesh, m.positions, true);
  ASSERT_FALSE(expected.empty());
  const detail::ScanResult plain = detail::scan_mesh(m.mesh, m.positions, {});
  for (const int threads : {1, 2, 3, 8, 0}) {
    detail::Workers workers(threads);
    for (int run = 0; run < 3; ++run) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << " run " << run);
      std::mutex mutex;
      std::set<std::uint32_t> checked;
      detail::ScanOptions opt;
      opt.workers = &workers;
      opt.check_face = [&](Face f, bool) {
        const std::lock_guard<std::mutex> lock(mutex);
        checked.insert(f.idx());
      };
      const detail::ScanResult scan = detail::scan_mesh(m.mesh, m.positions, opt);
      EXPECT_EQ(scan.nld, expected);
      EXPECT_EQ(scan.stats.area, plain.stats.area);
      EXPECT_EQ(scan.stats.angles.min_deg, plain.stats.angles.min_deg);
      EXPECT_EQ(scan.stats.angles.max_deg, plain.stats.angles.max_deg);
      EXPECT_EQ(scan.stats.angles.pct_above_120, plain.stats.angles.pct_above_120);
      EXPECT_EQ(checked, checked_faces(m));
    }
  }
}

TEST(ScanWorkers, RethrowsAndStaysUsable) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 6, .target_faces = 30000});
  const auto m = test::build(in);
  detail::Workers workers(3);
  detail::ScanOptions refusing;
  refusing.workers = &workers;
  refusing.check_face = [](Face, bool) { throw std::runtime_error("refused"); };
  EXPECT_THROW((void)detail::scan_mesh(m.mesh, m.positions, refusing), std::runtime_error);
  detail::ScanOptions opt;
  opt.workers = &workers;
  EXPECT_EQ(detail::scan_mesh(m.mesh, m.positions, opt).nld, every_edge(m.mesh, m.positions, true));
}

TEST(Workers, OneThreadRunsItemsInOrderOnTheCaller) {
  detail::Workers one(1);
  EXPECT_EQ(one.count(), 1);
  std::vector<std::size_t> order;
  one.for_each(50, [&](std::size_t i) {
    EXPECT_TRUE(one.on_caller());
    order.push_back(i);
  });
  std::vector<std::size_t> expected(50);
  std::iota(expected.begin(), expected.end(), std::size_t{0});
  EXPECT_EQ(order, expected);
}

TEST(Workers, ManyThreadsRunEveryItemOnce) {
  // More threads than CPUs only where TBB's limit allows them.
  EXPECT_LE(detail::Workers(1000).count(),
            static_cast<int>(tbb::global_control::active_value(
                tbb::global_control::max_allowed_parallelism)));
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  for (const int threads : {2, 3, 8}) {
    detail::Workers workers(threads);
    EXPECT_EQ(workers.count(), threads);
    std::vector<std::atomic<int>> seen(1000);
    workers.for_each(seen.size(), [&](std::size_t i) { seen[i].fetch_add(1); });
    for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
    EXPECT_THROW(workers.for_each(10, [](std::size_t i) {
      if (i == 7) throw std::runtime_error("item 7");
    }),
                 std::runtime_error);
  }
  EXPECT_GE(detail::Workers(0).count(), 1);
}

}  // namespace
}  // namespace delmesh
