// mesh_distance (Metro): properties with known answers. A mesh against
// itself; a planar patch against its translate; a fine geodesic sphere
// against its inscribed icosahedron (the gap over a face centre is
// 1 - inradius); one-sided cases (a square inside a larger coplanar one, a
// triangle against itself plus a far copy) with the distances worked out
// here; sample counts; determinism; degenerate faces; bad input.

#include "delmesh/stats/distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "delmesh/core/errors.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"
#include "support/sanitized.h"

namespace delmesh {
namespace {

DistanceReport distance(const IndexedMesh& a, const IndexedMesh& b,
                        const DistanceOptions& options = {}) {
  return mesh_distance(a.positions, a.triangles, b.positions, b.triangles, options);
}

// [0, sx] x [0, sy] in the plane z, nx by ny cells, each split along the same
// diagonal.
IndexedMesh grid(int nx, int ny, double sx = 1.0, double sy = 1.0, double z = 0.0) {
  IndexedMesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) m.positions.emplace_back(sx * i / nx, sy * j / ny, z);
  }
  const auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

IndexedMesh translated(IndexedMesh m, const Vec3& t) {
  for (Vec3& p : m.positions) p += t;
  return m;
}

// Regular icosahedron inscribed in the unit sphere, faces outward.
IndexedMesh icosahedron() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  IndexedMesh m;
  for (const double s : {-1.0, 1.0}) {
    for (const double t : {-1.0, 1.0}) {
      m.positions.emplace_back(0.0, s, t * phi);
      m.positions.emplace_back(s, t * phi, 0.0);
      m.positions.emplace_back(t * phi, 0.0, s);
    }
  }
  // Before scaling every edge has length 2; a face is three pairwise
  // adjacent vertices.
  const auto adjacent = [&](std::size_t i, std::size_t j) {
    return std::abs((m.positions[i] - m.positions[j]).norm() - 2.0) < 1e-9;
  };
  for (std::uint32_t i = 0; i < 12; ++i) {
    for (std::uint32_t j = i + 1; j < 12; ++j) {
      for (std::uint32_t k = j + 1; k < 12; ++k) {
        if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
        const Vec3& a = m.positions[i];
        const Vec3 n = (m.positions[j] - a).cross(m.positions[k] - a);
        if (n.dot(a) > 0) {
          m.triangles.push_back({i, j, k});
        } else {
          m.triangles.push_back({i, k, j});
        }
      }
    }
  }
  for (Vec3& p : m.positions) p.normalize();
  return m;
}

// The frequency-n geodesic sphere: every icosahedron face split into n^2
// triangles on the barycentric lattice, lattice points projected to the unit
// sphere. Points on shared edges are computed bit-identically from either
// face (the zero term adds exactly, addition commutes), so they are merged
// by their coordinates. For n a multiple of 3 the face centres are lattice
// points.
IndexedMesh geodesic_sphere(int n) {
  const IndexedMesh ico = icosahedron();
  IndexedMesh m;
  std::map<std::array<double, 3>, std::uint32_t> index;
  const auto vertex = [&](const Vec3& p) {
    const auto [it, inserted] =
        index.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(m.positions.size()));
    if (inserted) m.positions.push_back(p.normalized());
    return it->second;
  };
  for (const Triangle& t : ico.triangles) {
    const Vec3& a = ico.positions[t[0]];
    const Vec3& b = ico.positions[t[1]];
    const Vec3& c = ico.positions[t[2]];
    const auto at = [&](int i, int j) {
      return vertex((static_cast<double>(n - i - j) * a + static_cast<double>(i) * b +
                     static_cast<double>(j) * c) /
                    static_cast<double>(n));
    };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i + j < n; ++i) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 2 <= n) m.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
  return m;
}

double circumradius(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
  return la * lb * lc / (2.0 * (b - a).cross(c - a).norm());
}

constexpr double kIcosahedronInradius = 0.7946544722917661;

// Face samples where any count shows the property: automatic (0, at least
// 10^5), or 10^4 under AddressSanitizer, where CGAL's queries are slow.
constexpr std::size_t kAnySamples = test::kSanitized ? 10000 : 0;

// --- a mesh against itself ---------------------------------------------------

TEST(MeshDistance, MeshAgainstItselfIsZero) {
  for (const IndexedMesh& m : {geodesic_sphere(8), grid(7, 5, 2.0, 1.0)}) {
    const DistanceReport r = distance(m, m, {.samples = kAnySamples});
    EXPECT_LE(r.forward.max, 1e-12 * r.bbox_diagonal);
    EXPECT_LE(r.backward.max, 1e-12 * r.bbox_diagonal);
    EXPECT_LE(r.hausdorff_pct, 1e-10);
    EXPECT_LE(r.mean, 1e-12 * r.bbox_diagonal);
    EXPECT_EQ(r.forward.samples, r.backward.samples);
  }
}

// --- translate along the normal ----------------------------------------------

TEST(MeshDistance, PlanarPatchAgainstItsTranslateAlongTheNormal) {
  const IndexedMesh a = grid(10, 10);
  for (const double d : {0.125, 0.3, 2.5}) {
    const DistanceReport r = distance(a, translated(a, Vec3(0, 0, d)), {.samples = 20000});
    for (const OneSidedDistance& s : {r.forward, r.backward}) {
      EXPECT_NEAR(s.max, d, 1e-9 * d);
      EXPECT_NEAR(s.mean, d, 1e-9 * d);
      EXPECT_NEAR(s.rms, d, 1e-9 * d);
    }
    EXPECT_NEAR(r.hausdorff, d, 1e-9 * d);
    EXPECT_NEAR(r.mean, d, 1e-9 * d);
    EXPECT_NEAR(r.rms, d, 1e-9 * d);
    EXPECT_NEAR(r.bbox_diagonal, std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(r.hausdorff_pct, 100.0 * d / std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(r.mean_pct, 100.0 * d / std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(r.rms_pct, 100.0 * d / std::sqrt(2.0), 1e-9);
  }
}

// --- sphere against its inscribed icosahedron ---------------------------------

TEST(MeshDistance, IcosahedronInradiusIsTheDistanceToItsFacePlanes) {
  const IndexedMesh ico = icosahedron();
  ASSERT_EQ(ico.triangles.size(), 20u);
  for (const Triangle& t : ico.triangles) {
    const Vec3& a = ico.positions[t[0]];
    const Vec3 n = (ico.positions[t[1]] - a).cross(ico.positions[t[2]] - a).normalized();
    EXPECT_NEAR(n.dot(a), kIcosahedronInradius, 1e-15);
  }
}

// A is the geodesic sphere, so it encloses B (its vertices include B's); the
// distance to convex B is largest over the unit ball at the sphere point
// above a face centre: 1 - inradius. For n a multiple of 3 that point is a
// vertex of A, so the forward maximum is exact.
TEST(MeshDistance, GeodesicSphereAgainstInscribedIcosahedronExact) {
  const IndexedMesh sphere = geodesic_sphere(12);
  ASSERT_EQ(sphere.positions.size(), 10u * 144u + 2u);
  ASSERT_EQ(sphere.triangles.size(), 20u * 144u);
  const DistanceReport r = distance(sphere, icosahedron());
  const double gap = 1.0 - kIcosahedronInradius;
  EXPECT_NEAR(r.forward.max, gap, 1e-12);
  EXPECT_NEAR(r.hausdorff, gap, 1e-12);
  EXPECT_GT(r.bbox_diagonal, 2.9);  // at least the icosahedron's box
  EXPECT_LE(r.bbox_diagonal, 2.0 * std::sqrt(3.0));

  // Backward: a point q of B is inside A, whose faces lie between the unit
  // sphere and the sphere of radius rho_min (the smallest distance of a face
  // plane from the origin), so rho_min - |q| <= d(q, A) <= 1 - |q|; |q| >=
  // inradius. The centre of each face carries ~5000 uniform samples, so one
  // lies within 0.02 of it (the distance is 1-Lipschitz).
  double rho_min = 1.0;
  for (const Triangle& t : sphere.triangles) {
    const double rc =
        circumradius(sphere.positions[t[0]], sphere.positions[t[1]], sphere.positions[t[2]]);
    rho_min = std::min(rho_min, std::sqrt(1.0 - rc * rc));
  }
  EXPECT_LE(r.backward.max, gap + 1e-12);
  EXPECT_GE(r.backward.max, rho_min - kIcosahedronInradius - 0.02);
  EXPECT_LT(r.backward.max, r.forward.max);
}

// For n not a multiple of 3 no vertex sits over a face centre. Every point of
// the sphere is within angle 2 rho of a vertex of A (rho = the largest angular
// circumradius asin(R) of a face), and near the centre direction c the gap is
// cos(angle to c) - inradius >= gap - angle^2 / 2, so the sampled maximum is
// within 2 rho^2 below the exact value (and never above it).
TEST(MeshDistance, GeodesicSphereAgainstInscribedIcosahedronWithinDiscretization) {
  for (const int n : {4, 16}) {
    const IndexedMesh sphere = geodesic_sphere(n);
    double rho = 0.0;
    for (const Triangle& t : sphere.triangles) {
      rho = std::max(rho, std::asin(circumradius(sphere.positions[t[0]], sphere.positions[t[1]],
                                                 sphere.positions[t[2]])));
    }
    const DistanceReport r = distance(sphere, icosahedron(), {.samples = kAnySamples});
    const double gap = 1.0 - kIcosahedronInradius;
    EXPECT_LE(r.forward.max, gap + 1e-12) << n;
    EXPECT_GE(r.forward.max, gap - 2.0 * rho * rho) << n;
    EXPECT_GT(r.forward.mean, 0.0);
    EXPECT_LT(r.forward.mean, r.forward.rms);
    EXPECT_LT(r.forward.rms, r.forward.max);
  }
}

// --- one-sided cases -----------------------------------------------------------

// A = [1/4, 3/4]^2 inside B = [0, 1]^2, coplanar. Every point of A is on B;
// the farthest point of B from A is a corner, at sqrt(2) / 4. With face
// samples only, the mean and mean square distance from a uniform point of B
// to A: the inner square contributes 0, the four side strips (1/2 x 1/4, the
// distance uniform on [0, 1/4]) 4 * (1/8) * (1/8) = 1/16 to the mean and
// 4 * (1/8) * (1/48) = 1/96 to the mean square, the four corner squares
// (side s = 1/4, distance |(u, v)|) 4 * s^2 * s (sqrt 2 + asinh 1) / 3 to the
// mean and 4 * s^2 * 2 s^2 / 3 = 1/96 to the mean square.
TEST(MeshDistance, SquareInsideLargerCoplanarSquare) {
  const IndexedMesh small = translated(grid(1, 1, 0.5, 0.5), Vec3(0.25, 0.25, 0.0));
  const IndexedMesh big = grid(3, 3);
  const DistanceReport r = distance(small, big);
  EXPECT_LE(r.forward.max, 1e-15);
  EXPECT_NEAR(r.backward.max, std::sqrt(2.0) / 4.0, 1e-15);
  EXPECT_EQ(r.hausdorff, r.backward.max);
  EXPECT_NEAR(r.bbox_diagonal, std::sqrt(2.0) / 2.0, 1e-15);
  EXPECT_NEAR(r.hausdorff_pct, 50.0, 1e-12);

  const double s = 0.25;
  const double mean = 1.0 / 16.0 + 4.0 * s * s * s * (std::sqrt(2.0) + std::asinh(1.0)) / 3.0;
  const double rms = std::sqrt(1.0 / 48.0);
  const DistanceReport faces =
      distance(small, big, {.samples = 400000, .vertices = false, .edges = false});
  EXPECT_EQ(faces.backward.samples, 400000u);
  EXPECT_NEAR(faces.backward.mean, mean, 1e-3);
  EXPECT_NEAR(faces.backward.rms, rms, 1e-3);
  EXPECT_LE(faces.forward.max, 1e-15);
}

// A = T, B = T plus its copy T' moved by D along T's normal: T' lies at
// distance D from T everywhere (it projects onto T), T is on B. With face
// samples only the two equal faces get half the samples each (up to one).
TEST(MeshDistance, TriangleAgainstItselfPlusAFarCopy) {
  const IndexedMesh t{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.3, 0.8, 0)}, {{0, 1, 2}}};
  const double d = 10.0;
  IndexedMesh b = t;
  for (const Vec3& p : t.positions) b.positions.push_back(p + Vec3(0, 0, d));
  b.triangles.push_back({3, 4, 5});

  const DistanceReport r = distance(t, b);
  EXPECT_LE(r.forward.max, 1e-15);
  EXPECT_NEAR(r.backward.max, d, 1e-12 * d);
  EXPECT_NEAR(r.hausdorff, d, 1e-12 * d);
  EXPECT_EQ(r.backward.vertex_samples, 6u);
  EXPECT_EQ(r.forward.vertex_samples, 3u);

  const std::size_t n = 100000;
  const DistanceReport faces = distance(t, b, {.samples = n, .vertices = false, .edges = false});
  EXPECT_NEAR(faces.backward.mean, d / 2.0, d / static_cast<double>(n) + 1e-12);
  EXPECT_NEAR(faces.backward.rms, d / std::sqrt(2.0), d / static_cast<double>(n));
  EXPECT_NEAR(faces.backward.max, d, 1e-12 * d);
  // Symmetric mean over both directions: n zeros and about n / 2 times d.
  EXPECT_NEAR(faces.mean, d / 4.0, d / static_cast<double>(n));
}

// --- sample counts -------------------------------------------------------------

// 4 x 4 cells of side 1/4 on the unit square with 10000 face samples: the
// linear density is sqrt(10000 / 1) = 100 per unit; the 40 axis edges and 16
// diagonals are 10 + 4 sqrt 2 = 15.657 long, so 1565 edge samples.
TEST(MeshDistance, SampleCountsAsReported) {
  const IndexedMesh a = grid(4, 4);
  const DistanceReport r = distance(a, a, {.samples = 10000});
  EXPECT_EQ(r.forward.vertex_samples, 25u);
  EXPECT_EQ(r.forward.edge_samples, 1565u);
  EXPECT_EQ(r.forward.face_samples, 10000u);
  EXPECT_EQ(r.forward.samples, 25u + 1565u + 10000u);
  EXPECT_EQ(r.backward.samples, r.forward.samples);

  const DistanceReport only_faces =
      distance(a, a, {.samples = 777, .vertices = false, .edges = false});
  EXPECT_EQ(only_faces.forward.samples, 777u);
  EXPECT_EQ(only_faces.forward.vertex_samples, 0u);
  EXPECT_EQ(only_faces.forward.edge_samples, 0u);

  const DistanceReport no_edges = distance(a, a, {.samples = 500, .edges = false});
  EXPECT_EQ(no_edges.forward.samples, 525u);
}

// A fine mesh with few samples: every edge is shorter than the spacing, yet
// the edges get their share, floor(total length * density), in all. 40 x 40
// cells: 2 * 40 * 41 axis edges of 1/40 and 1600 diagonals of sqrt(2) / 40,
// 82 + 40 sqrt 2 = 138.57 long; 400 face samples on area 1: 20 per unit.
TEST(MeshDistance, EdgeSamplesCarryOverShortEdges) {
  const IndexedMesh a = grid(40, 40);
  const DistanceReport r = distance(a, a, {.samples = 400, .vertices = false});
  EXPECT_EQ(r.forward.edge_samples, 2771u);
}

// A needle (area 5e-10, perimeter 2) would get 2 sqrt(100 / 5e-10) = 894427
// edge samples for 100 face samples; the total is capped at max(100, 10 * 3).
TEST(MeshDistance, EdgeSamplesOfANeedleAreCapped) {
  const IndexedMesh needle{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-9, 0)}, {{0, 1, 2}}};
  const DistanceReport r = distance(needle, needle, {.samples = 100});
  EXPECT_LE(r.forward.edge_samples, 100u);
  EXPECT_GE(r.forward.edge_samples, 99u);  // floor of a sum that rounds to 100
  EXPECT_LE(r.forward.max, 1e-12);
}

TEST(MeshDistance, AutomaticSampleCount) {
  const IndexedMesh small = grid(4, 4);    // 32 faces: the minimum, 10^5
  const IndexedMesh large = grid(80, 80);  // 12800 faces: 10 per face
  const DistanceReport r = distance(small, large, {.vertices = false, .edges = false});
  EXPECT_EQ(r.forward.face_samples, 100000u);
  EXPECT_EQ(r.backward.face_samples, 128000u);
  EXPECT_EQ(r.backward.samples, 128000u);
}

// Unused vertices are neither sampled nor in the bounding box.
TEST(MeshDistance, UnusedVerticesAreIgnored) {
  IndexedMesh a = grid(2, 2);
  const DistanceReport plain = distance(a, a, {.samples = 1000});
  a.positions.emplace_back(100.0, 100.0, 100.0);
  const DistanceReport extra = distance(a, a, {.samples = 1000});
  EXPECT_EQ(extra.forward.vertex_samples, 9u);
  EXPECT_EQ(extra.bbox_diagonal, plain.bbox_diagonal);
  EXPECT_EQ(extra.forward.samples, plain.forward.samples);
}

// --- determinism -----------------------------------------------------------------

void expect_same(const OneSidedDistance& x, const OneSidedDistance& y) {
  EXPECT_EQ(x.max, y.max);
  EXPECT_EQ(x.mean, y.mean);
  EXPECT_EQ(x.rms, y.rms);
  EXPECT_EQ(x.samples, y.samples);
}

TEST(MeshDistance, DeterministicForASeed) {
  const IndexedMesh sphere = geodesic_sphere(5);
  const IndexedMesh ico = icosahedron();
  const DistanceReport r1 = distance(sphere, ico, {.samples = 50000, .seed = 42});
  const DistanceReport r2 = distance(sphere, ico, {.samples = 50000, .seed = 42});
  expect_same(r1.forward, r2.forward);
  expect_same(r1.backward, r2.backward);
  EXPECT_EQ(r1.hausdorff, r2.hausdorff);
  EXPECT_EQ(r1.mean, r2.mean);
  EXPECT_EQ(r1.rms, r2.rms);

  const DistanceReport other = distance(sphere, ico, {.samples = 50000, .seed = 43});
  EXPECT_EQ(other.forward.samples, r1.forward.samples);
  EXPECT_NE(other.forward.mean, r1.forward.mean);
  EXPECT_NE(other.backward.mean, r1.backward.mean);
  // Different samples, the same surfaces: the means agree closely.
  EXPECT_NEAR(other.forward.mean, r1.forward.mean, 2e-3);
  EXPECT_NEAR(other.backward.mean, r1.backward.mean, 2e-3);
}

// --- progress ----------------------------------------------------------------------

// The hook sees the samples of both directions in rounds, in order, up to
// their total; it changes no bit of the result; a throw from it ends the call.
TEST(MeshDistance, OnProgressCountsEverySampleAndCanStopTheCall) {
  const IndexedMesh sphere = geodesic_sphere(4);
  const IndexedMesh ico = icosahedron();
  const DistanceOptions plain{.samples = 600000, .seed = 3};
  const DistanceReport without = distance(sphere, ico, plain);
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  DistanceOptions hooked = plain;
  hooked.on_progress = [&](std::size_t done, std::size_t total) { calls.emplace_back(done, total); };
  const DistanceReport with = distance(sphere, ico, hooked);
  expect_same(with.forward, without.forward);
  expect_same(with.backward, without.backward);
  EXPECT_EQ(with.hausdorff, without.hausdorff);
  const std::size_t total = without.forward.samples + without.backward.samples;
  ASSERT_GE(calls.size(), 8u);  // 1.2 million samples in rounds of 2^17
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].second, total);
    if (i > 0) {
      EXPECT_GT(calls[i].first, calls[i - 1].first);
    }
  }
  EXPECT_EQ(calls.back().first, total);
  // The forward direction ends in a call of its own.
  EXPECT_TRUE(std::any_of(calls.begin(), calls.end(),
                          [&](const auto& c) { return c.first == without.forward.samples; }));

  struct Stop {};
  int seen = 0;
  hooked.on_progress = [&](std::size_t, std::size_t) {
    ++seen;
    throw Stop{};
  };
  EXPECT_THROW(distance(sphere, ico, hooked), Stop);
  EXPECT_EQ(seen, 1);
}

// --- the HalfedgeMesh overload -------------------------------------------------

TEST(MeshDistance, HalfedgeOverloadMatchesIndexArrays) {
  const auto a = test::build(geodesic_sphere(3));
  const auto b = test::build(icosahedron());
  const DistanceOptions options{.samples = 20000, .seed = 5};
  const DistanceReport from_mesh = mesh_distance(a.mesh, a.positions, b.mesh, b.positions, options);
  const std::vector<Triangle> ta = a.mesh.triangles(), tb = b.mesh.triangles();
  const DistanceReport from_arrays =
      mesh_distance(a.positions.raw(), ta, b.positions.raw(), tb, options);
  expect_same(from_mesh.forward, from_arrays.forward);
  expect_same(from_mesh.backward, from_arrays.backward);
}

// --- degenerate faces ------------------------------------------------------------

// B is one zero-area triangle covering the segment [0, 2] on the x axis, its
// corners ordered so that a choice of side by the largest signed coordinate
// difference (CGAL's fallback for a degenerate triangle) would take [1, 2].
// A is a tiny triangle over (0.5, 0, 0): its farthest point from [0, 2] is
// (0.5, 1.001, 0), at 1.001 (from [1, 2] it would be sqrt(0.25 + 1.001^2)).
TEST(MeshDistance, CollinearTriangleIsItsLongestEdge) {
  const IndexedMesh a{{Vec3(0.5, 1, 0), Vec3(0.501, 1, 0), Vec3(0.5, 1.001, 0)}, {{0, 1, 2}}};
  const IndexedMesh b{{Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 0, 0)}, {{0, 1, 2}}};
  const DistanceReport r = distance(a, b, {.samples = 1000});
  EXPECT_NEAR(r.forward.max, 1.001, 1e-12);
  EXPECT_GE(r.forward.mean, 1.0);
  // Zero area: face samples are spread over the faces, edges get none.
  EXPECT_EQ(r.backward.edge_samples, 0u);
  EXPECT_EQ(r.backward.face_samples, 1000u);
  EXPECT_EQ(r.backward.vertex_samples, 3u);
  // The far end (2, 0, 0) of B is the farthest from A's corner (0.501, 1, 0).
  EXPECT_NEAR(r.backward.max, std::hypot(1.499, 1.0), 1e-12);
}

TEST(MeshDistance, ZeroAreaEverywhereGivesZeroPercentages) {
  const IndexedMesh point{{Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)}, {{0, 1, 2}}};
  const DistanceReport r = distance(point, point, {.samples = 10});
  EXPECT_EQ(r.bbox_diagonal, 0.0);
  EXPECT_EQ(r.hausdorff, 0.0);
  EXPECT_EQ(r.hausdorff_pct, 0.0);
  EXPECT_EQ(r.mean_pct, 0.0);
}

// --- bad input ---------------------------------------------------------------------

TEST(MeshDistance, RejectsBadInput) {
  const IndexedMesh good = grid(1, 1);
  const IndexedMesh empty;
  EXPECT_THROW(distance(empty, good), InputError);
  EXPECT_THROW(distance(good, empty), InputError);

  IndexedMesh no_faces = good;
  no_faces.triangles.clear();
  EXPECT_THROW(distance(no_faces, good), InputError);

  IndexedMesh nan = good;
  nan.positions[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(distance(nan, good), InputError);
  EXPECT_THROW(distance(good, nan), InputError);

  IndexedMesh inf = good;
  inf.positions[0].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(distance(good, inf), InputError);

  IndexedMesh out_of_range = good;
  out_of_range.triangles[1][2] = 4;
  EXPECT_THROW(distance(out_of_range, good), InputError);

  try {
    distance(good, nan);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh B"), std::string::npos) << e.what();
  }
}

TEST(MeshDistance, PositionCountThrowsNamingTheMesh) {
  const test::MeshWithPositions ok = test::build(test::diamond());
  test::expect_position_count_errors(test::diamond(), [&](HalfedgeMesh& m, Positions& p) {
    (void)mesh_distance(m, p, ok.mesh, ok.positions, {.samples = 16});
  });
  test::expect_position_count_errors(test::diamond(), [&](HalfedgeMesh& m, Positions& p) {
    (void)mesh_distance(ok.mesh, ok.positions, m, p, {.samples = 16});
  });
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Both meshes scaled by 2^±600: distances scale, percentages do not (before,
// the areas and squared distances left the double range).
TEST(mesh_distance, PowerOfTwoScalingScalesTheDistances) {
  const IndexedMesh a = geodesic_sphere(3), b = icosahedron();
  const DistanceOptions o{.samples = kAnySamples};
  const DistanceReport r0 = mesh_distance(a.positions, a.triangles, b.positions, b.triangles, o);
  ASSERT_GT(r0.hausdorff, 0.0);
  for (const int k : {-600, 600}) {
    IndexedMesh sa = a, sb = b;
    for (IndexedMesh* m : {&sa, &sb})
      for (Vec3& p : m->positions)
        for (int i = 0; i < 3; ++i) p[i] = std::ldexp(p[i], k);
    const DistanceReport r =
        mesh_distance(sa.positions, sa.triangles, sb.positions, sb.triangles, o);
    EXPECT_EQ(r.forward.samples, r0.forward.samples) << k;
    EXPECT_EQ(r.hausdorff, std::ldexp(r0.hausdorff, k)) << k;
    EXPECT_EQ(r.mean, std::ldexp(r0.mean, k)) << k;
    EXPECT_EQ(r.rms, std::ldexp(r0.rms, k)) << k;
    EXPECT_EQ(r.hausdorff_pct, r0.hausdorff_pct) << k;
    EXPECT_EQ(r.rms_pct, r0.rms_pct) << k;
  }
}

// Near the top of the double range, with one coordinate so small that no
// power of two scales every coordinate exactly (an unused vertex at 3e-300):
// a mesh against itself is 0, against another the percentages are those at
// unit size; a diagonal beyond the double range is an error, not inf or nan.
TEST(mesh_distance, HugeCoordinatesWithoutAnExactScaling) {
  const IndexedMesh a = geodesic_sphere(3), b = icosahedron();
  const DistanceOptions o{.samples = kAnySamples};
  const DistanceReport r0 = mesh_distance(a.positions, a.triangles, b.positions, b.triangles, o);
  const auto scaled = [](IndexedMesh m, double s) {
    for (Vec3& p : m.positions) p *= s;
    m.positions.emplace_back(3e-300, 0.0, 0.0);
    return m;
  };
  const double s = 4e307;  // the diagonal, about 2 sqrt(3) s, still fits
  const IndexedMesh sa = scaled(a, s), sb = scaled(b, s);
  const DistanceReport self =
      mesh_distance(sa.positions, sa.triangles, sa.positions, sa.triangles, o);
  ASSERT_TRUE(std::isfinite(self.bbox_diagonal));
  EXPECT_NEAR(self.bbox_diagonal, r0.bbox_diagonal * s, 1e-12 * r0.bbox_diagonal * s);
  EXPECT_LE(self.hausdorff, 1e-12 * self.bbox_diagonal);
  EXPECT_LE(self.hausdorff_pct, 1e-10);
  const DistanceReport r = mesh_distance(sa.positions, sa.triangles, sb.positions, sb.triangles, o);
  EXPECT_NEAR(r.hausdorff_pct, r0.hausdorff_pct, 1e-9 * r0.hausdorff_pct);
  EXPECT_NEAR(r.rms_pct, r0.rms_pct, 1e-9 * r0.rms_pct);
  EXPECT_NEAR(r.hausdorff, r0.hausdorff * s, 1e-9 * r0.hausdorff * s);
  const IndexedMesh ta = scaled(a, 1e308), tb = scaled(b, 1e308);  // diagonal 3.5e308
  try {
    (void)mesh_distance(ta.positions, ta.triangles, tb.positions, tb.triangles);
    ADD_FAILURE() << "a diagonal beyond the double range was reported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("double range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace delmesh
