// The flip loop of intrinsic_delaunay() decides most edges by a rounded filter
// on the stored lengths and records each edge's sign instead of rescanning at
// the end. Oracles: the exact predicates themselves (delaunay_sign on the
// positions for an input quad, delaunay_sign_from_lengths otherwise), on
// near-ties a few ulps from cocircular, slivers and scales from 2^-900 to
// 2^900; and a full scan with intrinsic_delaunay_sign() after runs stopped by
// max_flips, resumed, or on lengths alone.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

// Two triangles (a, b, c) and (b, a, d) on the edge [a, b].
IndexedMesh quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  IndexedMesh m;
  m.positions = {a, b, c, d};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  return m;
}

Edge interior_edge(const HalfedgeMesh& m) {
  for (std::uint32_t i = 0; i < m.num_edges(); ++i)
    if (!m.is_boundary(Edge(i))) return Edge(i);
  ADD_FAILURE() << "no interior edge";
  return Edge(0);
}

double nudge(double x, int ulps) {
  for (; ulps > 0; --ulps) x = std::nextafter(x, HUGE_VAL);
  for (; ulps < 0; ++ulps) x = std::nextafter(x, -HUGE_VAL);
  return x;
}

// The decision on one quad, three ways: on the positions (an input quad), on
// its rounded lengths alone, and with positions and marks but lengths one ulp
// off theirs (then the positions must decide). Each against its exact oracle.
void expect_exact_decision(const IndexedMesh& in, const std::string& what) {
  const test::MeshWithPositions m = test::build(in);
  const Edge e = interior_edge(m.mesh);
  const Halfedge h = HalfedgeMesh::halfedge(e), t = HalfedgeMesh::twin(h);
  const Positions& p = m.positions;
  const Sign by_positions = delaunay_sign(p[m.mesh.tail(h)], p[m.mesh.tip(h)],
                                          p[m.mesh.tip(m.mesh.next(h))],
                                          p[m.mesh.tip(m.mesh.next(t))]);
  const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
  EXPECT_EQ(r.flips, by_positions == Sign::negative ? 1u : 0u) << what;
  if (by_positions != Sign::negative) {
    EXPECT_EQ(r.ties, by_positions == Sign::zero ? 1u : 0u) << what;
  }

  const EdgeData<double> len = edge_lengths(m.mesh, m.positions);
  const Sign by_lengths = intrinsic_delaunay_sign(m.mesh, len, e);
  const IntrinsicReport rl = intrinsic_delaunay(IntrinsicTriangulation{m.mesh, len});
  EXPECT_EQ(rl.flips, by_lengths == Sign::negative ? 1u : 0u) << what << " (lengths)";
  if (by_lengths != Sign::negative) {
    EXPECT_EQ(rl.ties, by_lengths == Sign::zero ? 1u : 0u) << what;
  }

  EdgeData<double> off = len;
  off[e] = std::nextafter(off[e], HUGE_VAL);
  const IntrinsicReport ro = intrinsic_delaunay(
      IntrinsicTriangulation{m.mesh, off, m.positions, EdgeData<char>(m.mesh.num_edges(), 1)});
  EXPECT_EQ(ro.flips, by_positions == Sign::negative ? 1u : 0u) << what << " (lengths off)";
}

// The fourth point of a cocircular quad moved by a few ulps either way, flat
// and lifted out of the plane, at scales 2^-900 ... 2^900: the band where the
// filter must hand over to the exact predicates.
TEST(FlipLoop, NearTiesAreDecidedExactly) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> angle(0.2, 2.9);
  for (const int k : {0, -60, 60, -300, 300, -900, 900}) {
    for (int trial = 0; trial < 40; ++trial) {
      const double u = angle(rng), v = angle(rng);
      const double s = std::ldexp(1.0, k);
      const Vec3 a(-s, 0, 0), b(s, 0, 0);
      const Vec3 c(s * std::cos(u), s * std::sin(u), 0);
      for (const int ulps : {-16, -3, -1, 0, 1, 3, 16}) {
        for (const double lift : {0.0, 0.25}) {
          Vec3 d(s * std::cos(v), -s * std::sin(v), s * lift);
          d.y() = nudge(d.y(), ulps);
          expect_exact_decision(quad(a, b, c, d), "2^" + std::to_string(k) + " trial " +
                                                      std::to_string(trial) + " ulps " +
                                                      std::to_string(ulps));
        }
      }
    }
  }
}

// Pythagorean points on a circle of radius 5: exact ties, and their neighbours.
TEST(FlipLoop, ExactTiesAndTheirNeighbours) {
  for (const int k : {0, -500, 500}) {
    const double s = std::ldexp(1.0, k);
    for (const int ulps : {-2, -1, 0, 1, 2}) {
      const Vec3 d(-4 * s, nudge(-3 * s, ulps), 0);
      expect_exact_decision(quad(Vec3(-5 * s, 0, 0), Vec3(5 * s, 0, 0), Vec3(3 * s, 4 * s, 0), d),
                            "radius 5, 2^" + std::to_string(k) + " ulps " + std::to_string(ulps));
    }
  }
}

// An exact right angle at c (Thales: c on the circle over [a, b]) against an
// acute, an obtuse and a near-right angle at d, flat and lifted: the rounded
// d at c is no help, the other angle decides.
TEST(FlipLoop, ARightAngleAgainstTheOtherSide) {
  for (const int k : {0, -200, 200, -700, 700}) {
    const double s = std::ldexp(1.0, k);
    const Vec3 a(-5 * s, 0, 0), b(5 * s, 0, 0), c(3 * s, 4 * s, 0);
    for (const Vec3& d : {Vec3(0, -20 * s, 0), Vec3(0, -1 * s, 0), Vec3(1 * s, -3 * s, 4 * s),
                          Vec3(-4 * s, nudge(-3 * s, 1), 0), Vec3(0, -5 * s, nudge(0.0, 1)),
                          Vec3(0.5 * s, -0.5 * s, 6 * s)}) {
      expect_exact_decision(quad(a, b, c, d), "right angle, 2^" + std::to_string(k) + " d " +
                                                  std::to_string(d.y() / s));
    }
  }
}

// Both angles near 90 degrees, c's in a thin triangle (near a on the circle
// over [a, b]) and d's in a fat one: c's term d_c sqrt(Q_d) weighs more than
// its rounded d suggests, so the second stage must not let d's side decide
// unless it truly outweighs c's.
TEST(FlipLoop, NearRightAnglesInAThinAndAFatTriangle) {
  const double pi = std::acos(-1.0);
  for (const double gap : {1e-2, 1e-4, 1e-6}) {
    const Vec3 a(-1, 0, 0), b(1, 0, 0), c(std::cos(pi - gap), std::sin(pi - gap), 0);
    for (int ulps = -64; ulps <= 64; ++ulps) {
      for (const double x : {0.0, 0.3}) {
        const Vec3 d(x, nudge(-std::sqrt(1 - x * x), ulps), 0);
        expect_exact_decision(quad(a, b, c, d), "gap " + std::to_string(gap) + " x " +
                                                    std::to_string(x) + " ulps " +
                                                    std::to_string(ulps));
      }
    }
  }
}

// A sliver: c at height eps over [a, b] (an angle near pi) against d near the
// circle's far side at -1/eps (an angle near 0), for eps down to 1e-12.
TEST(FlipLoop, SliversAgainstTheFarSideOfTheirCircle) {
  for (const double eps : {1e-3, 1e-6, 1e-9, 1e-12}) {
    for (const int ulps : {-8, -1, 0, 1, 8}) {
      const Vec3 d(0, nudge(-1 / eps, ulps), 0);
      expect_exact_decision(quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, eps, 0), d),
                            "sliver " + std::to_string(eps) + " ulps " + std::to_string(ulps));
      expect_exact_decision(quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.5, eps, 0), d),
                            "off-centre sliver " + std::to_string(eps));
    }
  }
}

// The counts of the report against a full exact scan of the result: after a
// complete run, after one stopped by max_flips (edges still queued), after
// resuming it, and on lengths alone (no positions).
void expect_counts_match_full_scan(const IntrinsicReport& r, const std::string& what) {
  std::size_t nld = 0, ties = 0;
  const IntrinsicTriangulation& tri = r.triangulation;
  for (std::uint32_t i = 0; i < tri.mesh.num_edges(); ++i) {
    const Sign s = intrinsic_delaunay_sign(tri, Edge(i));
    nld += s == Sign::negative;
    ties += s == Sign::zero;
  }
  EXPECT_EQ(r.nld_edges_remaining, nld) << what;
  EXPECT_EQ(r.ties, ties) << what;
  EXPECT_GE(r.seconds_setup, 0.0) << what;
  EXPECT_GE(r.seconds_flips, 0.0) << what;
  EXPECT_GE(r.seconds_verify, 0.0) << what;
  EXPECT_LE(r.seconds_setup + r.seconds_flips + r.seconds_verify, r.seconds_total) << what;
}

TEST(FlipLoop, CountsEqualAFullExactScan) {
  for (const Family f : all_families()) {
    for (const std::uint64_t seed : {1u, 2u}) {
      const auto in = test::build(generate(f, {.seed = seed}));
      const std::string what = std::string(to_string(f)) + " seed " + std::to_string(seed);
      const IntrinsicReport full = intrinsic_delaunay(in.mesh, in.positions);
      expect_counts_match_full_scan(full, what);
      for (const std::size_t max_flips : {std::size_t{1}, std::size_t{7}, full.flips / 2}) {
        if (max_flips == 0 || max_flips >= full.flips) continue;
        const IntrinsicReport part = intrinsic_delaunay(in.mesh, in.positions, {.max_flips = max_flips});
        EXPECT_EQ(part.status, IntrinsicStatus::max_flips_reached) << what;
        expect_counts_match_full_scan(part, what + " stopped");
        const IntrinsicReport rest = intrinsic_delaunay(part.triangulation);
        expect_counts_match_full_scan(rest, what + " resumed");
      }
      const IntrinsicReport lengths_only =
          intrinsic_delaunay(IntrinsicTriangulation{in.mesh, edge_lengths(in.mesh, in.positions)});
      expect_counts_match_full_scan(lengths_only, what + " lengths only");
    }
  }
}

// Every edge of the input that no flip touched keeps the length
// edge_length() gives, bit for bit (the lengths of the set-up are the
// function's, computed without a call per edge).
TEST(FlipLoop, UnflippedEdgesKeepTheirPositionLengths) {
  for (const Family f : all_families()) {
    const auto in = test::build(generate(f, {.seed = 3}));
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    const IntrinsicTriangulation& tri = r.triangulation;
    for (std::uint32_t i = 0; i < tri.mesh.num_edges(); ++i) {
      if (!tri.is_input_edge[Edge(i)]) continue;
      EXPECT_EQ(tri.lengths[Edge(i)], edge_length(in.mesh, in.positions, Edge(i)))
          << to_string(f) << " edge " << i;
    }
  }
}

// edge_lengths() takes the squares outside (1e-290, 1e290) to edge_length()'s
// scaled path after its loop: on a fan whose edges range from 7e-200 to
// 1e160 (squares that underflow to 0 and overflow to infinity) and on one
// with a single such edge, every length is edge_length()'s, bit for bit, and
// finite and positive.
TEST(FlipLoop, EdgeLengthsAtEveryScaleAreEdgeLengths) {
  for (const bool all_scales : {true, false}) {
    IndexedMesh in;
    in.positions.push_back({0, 0, 0});
    const double radii[] = {1e-160, 1.0, 1e160, 3e-155, 2.0, 1e150, 0.5, 7e-200};
    const int spokes = all_scales ? 8 : 6;
    for (int k = 0; k < spokes; ++k) {
      const double r = all_scales ? radii[k] : (k == 3 ? 1e-160 : 1.0 + k);
      const double a = 2 * std::numbers::pi * k / spokes;
      in.positions.push_back({r * std::cos(a), r * std::sin(a), 0});
    }
    for (int k = 0; k < spokes; ++k)
      in.triangles.push_back({0, static_cast<std::uint32_t>(1 + k),
                              static_cast<std::uint32_t>(1 + (k + 1) % spokes)});
    const auto m = test::build(in);
    const EdgeData<double> len = edge_lengths(m.mesh, m.positions);
    ASSERT_EQ(len.size(), m.mesh.num_edges());
    for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
      const double expected = edge_length(m.mesh, m.positions, Edge(i));
      EXPECT_EQ(len[Edge(i)], expected) << "edge " << i;
      EXPECT_TRUE(std::isfinite(len[Edge(i)]) && len[Edge(i)] > 0) << "edge " << i;
    }
  }
}

}  // namespace
}  // namespace delmesh
