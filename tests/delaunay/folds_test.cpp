// Flat and nearly flat meshes whose coordinates are rounded to coarse grids,
// so that faces fold over each other and points fall exactly on lines: a
// swap there can make a face of zero area (its opposing edge passes through
// an endpoint of the edge), which Algorithm 1 must count as unswappable
// (docs/design.md, "Swaps that would make a zero-area face").

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {
namespace {

using test::run_checked;

// Faces of exactly zero area (two corners at one position or three on one
// line), by the exact predicate.
std::size_t zero_area_faces(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris) {
  std::size_t n = 0;
  for (const Triangle& t : tris) n += collinear(pos[t[0]], pos[t[1]], pos[t[2]]);
  return n;
}

std::size_t zero_area_faces(const HalfedgeMesh& m, const Positions& pos) {
  return zero_area_faces(pos.raw(), m.triangles());
}

// Every coordinate rounded to a multiple of 1 / grid (a power of two), ties
// to even as numpy's round does (the report's reproduction).
IndexedMesh rounded(IndexedMesh m, double grid) {
  for (Vec3& p : m.positions)
    for (int i = 0; i < 3; ++i) p[i] = std::nearbyint(p[i] * grid) / grid;
  return m;
}

// The folds rounding makes: interior edges whose two faces turn opposite
// ways seen from +z (exact 2D orientation).
std::size_t folded_edges(const IndexedMesh& in) {
  const auto m = test::build(in);
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.mesh.num_edges(); ++i) {
    const Edge e(static_cast<std::uint32_t>(i));
    if (m.mesh.is_boundary(e)) continue;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const Vec3 &p = m.positions[m.mesh.tail(h)], &q = m.positions[m.mesh.tip(h)];
    const int su = test::orient2d_exact(p, q, m.positions[m.mesh.tip(m.mesh.next(h))]);
    const int sv = test::orient2d_exact(q, p, m.positions[m.mesh.tip(m.mesh.next(t))]);
    n += su * sv < 0;
  }
  return n;
}

// What a run on a rounded mesh must give: no face of zero area, a valid
// mesh, and a Delaunay mesh by the independent checks (run_checked asserts
// the rest of every run's postconditions). Returns false, after reporting
// through gtest, on any violation.
bool expect_made_without_flat_faces(const IndexedMesh& in,
                                    const MakeDelaunayOptions& options = {}) {
  const auto run = run_checked(in, options);
  const std::size_t flat = zero_area_faces(run.m.mesh, run.m.positions);
  EXPECT_EQ(flat, 0u) << "the run made faces of zero area";
  const bool valid = validate(run.m.mesh).ok();
  EXPECT_TRUE(valid) << test::validation_problems(run.m.mesh);
  EXPECT_NO_THROW(validate_input(run.m.mesh, run.m.positions));
  EXPECT_EQ(run.report.status, MakeDelaunayStatus::converged)
      << to_string(run.report.status) << ", " << to_string(run.report.unsplittable_reason);
  const CheckReport check = check_delaunay(run.m.mesh, run.m.positions);
  EXPECT_TRUE(check.is_delaunay);
  EXPECT_EQ(test::independent_violations(run.m.mesh, run.m.positions, BoundaryMode::split), 0u);
  return flat == 0 && valid && run.report.converged() && check.is_delaunay;
}

// Two faces folded onto each other across [p, q] (vertices 0 and 1), both
// apexes on one side: the angles at u and v sum to more than pi (about 206
// degrees), and the opposing edge [u, v] runs through p, so the swap would
// make the face (v, u, p) of zero area. The edge is split where the
// unfolded diagonal crosses it instead (Figure 6), once, and every edge is
// then LD.
TEST(Folds, SwapIntoAZeroAreaFaceIsRefinedAsTwoExposed) {
  const IndexedMesh in{{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1, 1, 0), Vec3(2, 2, 0)},
                       {{0, 1, 2}, {1, 0, 3}}};
  ASSERT_TRUE(collinear(in.positions[3], in.positions[2], in.positions[0]));
  ASSERT_EQ(zero_area_faces(in.positions, in.triangles), 0u);
  const auto run = run_checked(in, {.boundary = BoundaryMode::keep});
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.swaps, 0u);
  EXPECT_EQ(run.report.refined.exposed2, 1u);
  EXPECT_EQ(zero_area_faces(run.m.mesh, run.m.positions), 0u);
  // The new vertex lies on [p, q], strictly inside.
  ASSERT_EQ(run.m.positions.size(), 5u);
  const Vec3& x = run.m.positions[Vertex(4)];
  EXPECT_TRUE(collinear(x, in.positions[0], in.positions[1]));
  EXPECT_GT(x.x(), 0.0);
  EXPECT_LT(x.x(), 4.0);
}

// The same fold lifted off the plane z = 0 along a line through p: still
// exactly coplanar and collinear, decided on the exact coordinates.
TEST(Folds, TiltedFoldIsDecidedExactly) {
  auto lift = [](double x, double y) { return Vec3(x, y, 0.5 * x + 0.25 * y); };
  const IndexedMesh in{{lift(0, 0), lift(4, 0), lift(1, 1), lift(2, 2)}, {{0, 1, 2}, {1, 0, 3}}};
  ASSERT_TRUE(collinear(in.positions[3], in.positions[2], in.positions[0]));
  const auto run = run_checked(in, {.boundary = BoundaryMode::keep});
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.swaps, 0u);
  EXPECT_EQ(zero_area_faces(run.m.mesh, run.m.positions), 0u);
}

// The report's case: planar-random (seed 29, 60 faces) rounded to 1/64
// folds several edges; make swapped until a face was exactly flat and
// stopped (split_not_representable, zero_area_face) with it in the output.
TEST(Folds, RoundedPlanarRandomSeed29) {
  const IndexedMesh in =
      rounded(generate(Family::planar_random, {.seed = 29, .target_faces = 60}), 64);
  ASSERT_EQ(zero_area_faces(in.positions, in.triangles), 0u);
  ASSERT_GT(folded_edges(in), 0u);
  EXPECT_TRUE(expect_made_without_flat_faces(in));
}

// The adversary family: planar-random and planes jittered in z (by 0.5 and
// 2 grid steps), rounded to grids of 1/8 to 1/1024, at sizes where most
// inputs keep every face (more points than a coarse grid can separate
// collapse faces). An input the rounding gave a face of zero area is refused
// (InputError) and skipped; every other one must come out Delaunay with no
// face of zero area. At least `min_cases` inputs must be accepted, and
// `min_folded` of them folded, for the family to exercise the case.
void expect_rounded_planes_made(const MakeDelaunayOptions& options, std::size_t min_cases,
                                std::size_t min_folded,
                                const std::vector<double>& jitters = {0.0, 0.5, 2.0}) {
  struct Grid {
    double steps;  // per unit
    std::vector<std::size_t> faces;
  };
  const std::vector<Grid> grids{
      {8, {20, 40}}, {16, {20, 40, 60}}, {64, {40, 60, 120, 200}}, {1024, {120, 200, 400}}};
  std::vector<std::string> failed;
  std::size_t cases = 0, refused = 0, with_folds = 0;
  for (const Grid& grid : grids) {
    for (const std::size_t faces : grid.faces) {
      for (const double jitter : jitters) {  // z deviation, in grid steps
        for (std::uint64_t seed = 1; seed <= 40; ++seed) {
          IndexedMesh base = generate(Family::planar_random, {.seed = seed, .target_faces = faces});
          if (jitter > 0) test::jitter_z(base, jitter / grid.steps, seed);
          const IndexedMesh in = rounded(base, grid.steps);
          const std::string name = "grid 1/" + std::to_string(static_cast<int>(grid.steps)) + ", " +
                                   std::to_string(faces) + " faces, jitter " +
                                   std::to_string(jitter) + ", seed " + std::to_string(seed);
          SCOPED_TRACE(name);
          if (zero_area_faces(in.positions, in.triangles) != 0) {
            auto m = test::build(in);
            EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, options), InputError);
            ++refused;
            continue;
          }
          ++cases;
          with_folds += folded_edges(in) > 0;
          if (!expect_made_without_flat_faces(in, options)) failed.push_back(name);
        }
      }
    }
  }
  EXPECT_GE(cases, min_cases);
  EXPECT_GE(with_folds, min_folded);
  std::string list;
  for (const std::string& f : failed) list += "\n  " + f;
  EXPECT_TRUE(failed.empty()) << failed.size() << " of " << cases << " runs failed (" << refused
                              << " inputs refused):" << list;
}

TEST(Folds, RoundedPlanesAreMadeWithoutZeroAreaFaces) {
  expect_rounded_planes_made({}, 600, 300);
}

// The geometry-preserving runner with surface swaps wherever Algorithm 1
// would swap (a feature threshold of -1: every dot product passes) asks the
// same test before a surface swap; its planar flips join faces of one
// region and cannot fold.
TEST(Folds, RoundedPlanesWithSurfaceSwapsOfTheRefinement) {
  expect_rounded_planes_made({.feature_threshold = -1.0}, 600, 300);
}

// Preserving the geometry, on the exactly flat inputs only: jittered, every
// face is a region of its own, and the run, a conforming triangulation of
// every edge, can pass the growth bound (docs/design.md, "Nearly flat
// input"; 64 of the 740 do).
TEST(Folds, RoundedFlatPlanesPreservingTheGeometry) {
  expect_rounded_planes_made({.preserve_geometry = true}, 100, 50, {0.0});
}

}  // namespace
}  // namespace delmesh
