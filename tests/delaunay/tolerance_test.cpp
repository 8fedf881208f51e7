// make --tolerance (MakeDelaunayOptions::tolerance, issue 25): the preserving
// mode that may move the surface by a stated fraction of the bounding-box
// diagonal. The output's Hausdorff distance to the input, measured
// independently (mesh_distance, which samples, so it can only underestimate),
// stays within it; every run converges; D = 0 is the preserving mode itself.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/stats/distance.h"
#include "support/sanitized.h"

// Under AddressSanitizer fewer seeds, jitters and meshes (test::kSanitized).

namespace delmesh {
namespace {

using test::run_checked;

using test::kSanitized;

IndexedMesh jittered_plane(std::uint64_t seed, int points, double sigma) {
  IndexedMesh m = generate(Family::planar_random, {.seed = seed, .resolution = points});
  std::mt19937_64 rng(seed + 1000);
  std::normal_distribution<double> normal(0.0, sigma);
  for (Vec3& p : m.positions) p.z() += normal(rng);
  return m;
}

// The measured Hausdorff distance of the output to the input, as a fraction
// of the input's bounding-box diagonal.
double hausdorff_fraction(const IndexedMesh& in, const test::CheckedRun& run) {
  const DistanceReport d = mesh_distance(in.positions, in.triangles, run.m.positions.raw(),
                                         run.m.mesh.triangles(),
                                         {.samples = kSanitized ? 10000u : 50000u});
  return d.hausdorff / d.bbox_diagonal;
}

// Runs with the tolerance and checks what holds for every run, converged or
// stopped at the growth bound: the report's bound and the measured distance
// are within the tolerance. Returns the run.
test::CheckedRun expect_within(const IndexedMesh& in, double tolerance, const std::string& what,
                               std::size_t max_vertices = 0) {
  SCOPED_TRACE(what + ", tolerance " + std::to_string(tolerance));
  auto run = run_checked(
      in, {.preserve_geometry = true, .tolerance = tolerance, .max_vertices = max_vertices});
  const MakeDelaunayStatus s = run.report.status;
  EXPECT_TRUE(s == MakeDelaunayStatus::converged || s == MakeDelaunayStatus::max_vertices_reached)
      << to_string(s);
  EXPECT_LE(run.report.surface_error_bound, tolerance);
  EXPECT_LE(hausdorff_fraction(in, run), tolerance);
  if (run.report.surface_swaps == 0) {
    EXPECT_EQ(run.report.surface_error_bound, 0.0);
  }
  return run;
}

// Nearly flat meshes, where the exact mode must conform to every input edge
// (docs/design.md, "Nearly flat input"). At every tolerance the output stays
// within it; a tolerance well above the noise (100 times) converges with
// about the flat mesh's few boundary splits; one near or below the noise is
// the exact mode again, which may stop at the growth bound.
TEST(Tolerance, JitteredPlanesStayWithinTheTolerance) {
  const std::vector<std::uint64_t> seeds = kSanitized ? std::vector<std::uint64_t>{1}
                                                      : std::vector<std::uint64_t>{1, 2};
  const std::vector<double> sigmas =
      kSanitized ? std::vector<double>{1e-15, 1e-6} : std::vector<double>{1e-15, 1e-9, 1e-6, 1e-3};
  const int points = kSanitized ? 100 : 200;
  const std::size_t bound = kSanitized ? 1500 : 4000;
  const std::vector<double> tolerances =
      kSanitized ? std::vector<double>{1e-9, 1e-1} : std::vector<double>{1e-9, 1e-6, 1e-3, 1e-1};
  for (const std::uint64_t seed : seeds) {
    const IndexedMesh flat = generate(Family::planar_random, {.seed = seed, .resolution = points});
    const auto f = run_checked(flat, {.preserve_geometry = true});
    ASSERT_TRUE(f.report.converged());
    for (const double sigma : sigmas) {
      const IndexedMesh in = jittered_plane(seed, points, sigma);
      for (const double tolerance : tolerances) {
        const auto run = expect_within(
            in, tolerance, "seed " + std::to_string(seed) + ", jitter " + std::to_string(sigma),
            bound);
        if (tolerance >= 100 * sigma) {
          EXPECT_TRUE(run.report.converged()) << "jitter " << sigma << ", tolerance " << tolerance;
          EXPECT_LE(run.report.vertices_added, f.report.vertices_added + 10)
              << "jitter " << sigma << ", tolerance " << tolerance;
        }
      }
    }
  }
}

TEST(Tolerance, ZeroIsThePreservingMode) {
  const IndexedMesh in = jittered_plane(3, 60, 1e-9);
  const auto exact = run_checked(in, {.preserve_geometry = true});
  const auto zero = run_checked(in, {.preserve_geometry = true, .tolerance = 0.0});
  EXPECT_EQ(zero.report.surface_swaps, 0u);
  EXPECT_EQ(zero.m.positions.raw(), exact.m.positions.raw());
  EXPECT_EQ(zero.m.mesh.triangles(), exact.m.mesh.triangles());
}

// Generated curved surfaces converge within the tolerance.
TEST(Tolerance, CurvedFamiliesStayWithinIt) {
  const std::vector<Family> families =
      kSanitized ? std::vector<Family>{Family::noisy_sphere}
                 : std::vector<Family>{Family::noisy_sphere, Family::torus_knot, Family::bumpy_torus};
  for (const Family family : families) {
    const IndexedMesh in = generate(family, {.seed = 4});
    for (const double tolerance : {1e-4, 1e-2}) {
      EXPECT_TRUE(expect_within(in, tolerance, to_string(family)).report.converged());
    }
  }
}

TEST(Tolerance, CorpusMeshesStayWithinIt) {
  const auto shared = test::shared_dir();
  if (!shared) GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  for (const char* name : {"horse.ply", "fandisk.off", "plane_holes.obj", "3holes.off"}) {
    const auto path = *shared / "meshes" / name;
    if (!std::filesystem::exists(path) || (kSanitized && std::string(name) == "horse.ply")) continue;
    const IndexedMesh in = read_mesh(path).mesh;
    for (const double tolerance : {1e-5, 1e-3}) {
      EXPECT_TRUE(expect_within(in, tolerance, name).report.converged()) << name;
    }
  }
}

TEST(Tolerance, BadValuesAreRefused) {
  const IndexedMesh in = generate(Family::tetrahedron, {});
  for (const double t : {-1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto m = test::build(in);
    EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, {.preserve_geometry = true, .tolerance = t}),
                 InputError)
        << t;
  }
  auto m = test::build(in);
  EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, {.tolerance = 1e-3}), InputError);
}

}  // namespace
}  // namespace delmesh
