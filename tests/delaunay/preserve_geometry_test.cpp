// The geometry-preserving mode (MakeDelaunayOptions::preserve_geometry) and
// the feature threshold that falls back to it: on every generator family with
// 50 seeds and on every corpus mesh, the run terminates, the output is a
// Delaunay mesh by the independent exact check (run_checked), input vertices
// keep their bits, every output face lies on the input surface within 1e-12
// of the bounding-box diagonal, and the Metro distance between input and
// output is zero up to rounding. Under AddressSanitizer fewer seeds and only
// the corpus meshes below 20000 faces (test::kSanitized): the main stage runs
// them all, the sanitizer needs each code path once.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/stats/distance.h"
#include "support/sanitized.h"

namespace delmesh {
namespace {

using test::kSanitized;
using test::run_checked;

constexpr double kSurfaceTolerance = 1e-12;  // of the bounding-box diagonal

// Seeds per family (of 50, 10, 10 and 5 in the main stage) and the largest
// corpus mesh under AddressSanitizer.
constexpr std::uint64_t kSeeds50 = kSanitized ? 5 : 50, kSeeds10 = kSanitized ? 3 : 10,
                        kSeeds5 = kSanitized ? 2 : 5;
constexpr std::size_t kSanitizedMaxFaces = 20000;

double diagonal(const IndexedMesh& in) {
  Vec3 lo = in.positions[0], hi = in.positions[0];
  for (const Vec3& p : in.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// Checks a preserving run's output against its input: on the surface, and
// Hausdorff distance zero up to rounding (both directions, Metro sampling).
void expect_same_surface(const IndexedMesh& in, const test::CheckedRun& run,
                         std::size_t samples = 2000) {
  EXPECT_EQ(test::count_off_surface(in, run.m.mesh, run.m.positions, true, kSurfaceTolerance), 0u);
  const std::vector<Triangle> out_tris = run.m.mesh.triangles();
  const DistanceReport d = mesh_distance(in.positions, in.triangles, run.m.positions.raw(), out_tris,
                                         {.samples = samples, .seed = 3});
  EXPECT_LE(d.hausdorff, kSurfaceTolerance * diagonal(in))
      << "forward " << d.forward.max << " backward " << d.backward.max;
}

void expect_preserving_run(const IndexedMesh& in, const test::CheckedRun& run) {
  const MakeDelaunayReport& r = run.report;
  EXPECT_TRUE(r.converged()) << to_string(r.status);
  EXPECT_TRUE(r.conforming);
  EXPECT_EQ(r.surface_swaps, 0u);
  EXPECT_EQ(r.refined.exposed3 + r.refined.exposed4, 0u);
  EXPECT_EQ(r.split_points.total(), r.refined.total());
  expect_same_surface(in, run);
}

class PreserveFamily : public ::testing::TestWithParam<Family> {};

TEST_P(PreserveFamily, FiftySeedsTerminateDelaunayOnTheSurface) {
  for (std::uint64_t seed = 1; seed <= kSeeds50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh in = generate(GetParam(), {.seed = seed});
    const auto run = run_checked(in, {.preserve_geometry = true});
    expect_preserving_run(in, run);
    if (testing::Test::HasFailure()) return;
  }
}

TEST_P(PreserveFamily, ShellRuleAlsoTerminatesAndAddsAtLeastAsManyVerticesOnAverage) {
  std::size_t lens = 0, shell = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh in = generate(GetParam(), {.seed = seed});
    const auto run = run_checked(in, {.preserve_geometry = true, .split_rule = SplitRule::shell});
    expect_preserving_run(in, run);
    EXPECT_EQ(run.report.split_points.lens_shell + run.report.split_points.lens_free, 0u);
    shell += run.report.vertices_added;
    lens += run_checked(in, {.preserve_geometry = true}).report.vertices_added;
    if (testing::Test::HasFailure()) return;
  }
  EXPECT_LE(lens, shell);
}

// Pruning runs after the same refinement and only takes added vertices away:
// the pruned output's vertices are a subset of the unpruned output's, bit for
// bit, and it is a Delaunay mesh on the surface (run_checked, above).
TEST_P(PreserveFamily, PruningOnlyRemovesAddedVertices) {
  for (std::uint64_t seed = 1; seed <= kSeeds10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh in = generate(GetParam(), {.seed = seed});
    const auto kept = run_checked(in, {.preserve_geometry = true, .prune = false});
    const auto pruned = run_checked(in, {.preserve_geometry = true});
    expect_preserving_run(in, pruned);
    EXPECT_EQ(kept.report.vertices_removed, 0u);
    EXPECT_EQ(pruned.report.refined.total(), kept.report.refined.total());
    EXPECT_EQ(pruned.report.vertices_added + pruned.report.vertices_removed,
              kept.report.vertices_added);
    std::vector<std::array<double, 3>> all;
    for (const Vec3& p : kept.m.positions.raw()) all.push_back({p.x(), p.y(), p.z()});
    std::sort(all.begin(), all.end());
    for (const Vec3& p : pruned.m.positions.raw()) {
      ASSERT_TRUE(
          std::binary_search(all.begin(), all.end(), std::array<double, 3>{p.x(), p.y(), p.z()}))
          << "a vertex the unpruned run does not have";
    }
    if (testing::Test::HasFailure()) return;
  }
}

// Item 4 of issue 3: every threshold terminates; above 1 the surface stays.
TEST_P(PreserveFamily, EveryFeatureThresholdTerminates) {
  for (double t : {-1.0, 0.0, 0.5, 0.9, 0.99, 1.0, 1.5}) {
    for (std::uint64_t seed = 1; seed <= kSeeds5; ++seed) {
      SCOPED_TRACE("threshold " + std::to_string(t) + " seed " + std::to_string(seed));
      const IndexedMesh in = generate(GetParam(), {.seed = seed});
      const auto run = run_checked(in, {.feature_threshold = t});
      EXPECT_TRUE(run.report.converged()) << to_string(run.report.status);
      EXPECT_TRUE(run.report.conforming);
      if (t > 1.0) {
        EXPECT_EQ(run.report.surface_swaps, 0u);
        expect_same_surface(in, run);
      }
      if (testing::Test::HasFailure()) return;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, PreserveFamily,
                         ::testing::Values(Family::torus_knot, Family::noisy_sphere,
                                           Family::thin_slab, Family::cylinder,
                                           Family::planar_random, Family::tetrahedron,
                                           Family::hemisphere, Family::bumpy_torus),
                         [](const auto& param_info) {
                           std::string s = to_string(param_info.param);
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

// The budget of surface-moving swaps is respected; the run still converges.
// Pruning does remove vertices (the family test above would pass if it
// never did): over the families' first seeds.
TEST(PreserveGeometry, PruningRemovesSomeVertices) {
  std::size_t removed = 0;
  for (const Family f : all_families())
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
      removed += run_checked(generate(f, {.seed = seed}), {.preserve_geometry = true})
                     .report.vertices_removed;
  EXPECT_GT(removed, 0u);
}

TEST(PreserveGeometry, SurfaceSwapBudgetIsRespected) {
  const IndexedMesh in = generate(Family::torus_knot);
  const auto run = run_checked(in, {.feature_threshold = 0.5, .max_surface_swaps = 1});
  EXPECT_TRUE(run.report.converged());
  EXPECT_LE(run.report.surface_swaps, 1u);
  EXPECT_TRUE(run.report.surface_swaps_exhausted);
}

// Planar input: every edge is coplanar, so the mode is Lawson's flip algorithm
// plus boundary splits; the result must be the Delaunay triangulation of its
// vertices (empty circumcircles, brute force) and cover the same area.
TEST(PreserveGeometry, PlanarInputBecomesEmptyCircleTriangulation) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh in = generate(Family::planar_random, {.seed = seed});
    const auto run = run_checked(in, {.preserve_geometry = true});
    ASSERT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.refined.feature, 0u) << "a planar mesh has no crease";
    const Positions& pos = run.m.positions;
    std::size_t violations = 0;
    for (const Triangle& t : run.m.mesh.triangles()) {
      Vec3 a = pos[Vertex(t[0])], b = pos[Vertex(t[1])], c = pos[Vertex(t[2])];
      if (test::orient2d_exact(a, b, c) < 0) std::swap(b, c);
      for (std::size_t v = 0; v < pos.size(); ++v) {
        if (v == t[0] || v == t[1] || v == t[2]) continue;
        violations += test::incircle(a, b, c, pos.raw()[v]) > 0;
      }
    }
    EXPECT_EQ(violations, 0u);
    const test::MeshWithPositions input = test::build(in);
    EXPECT_EQ(test::exact_signed_area2(run.m.mesh, pos),
              test::exact_signed_area2(input.mesh, input.positions));
  }
}

// --- corpus ----------------------------------------------------------------------------

class PreserveCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(PreserveCorpus, TerminatesDelaunayOnTheSurface) {
  const auto shared = test::shared_dir();
  if (!shared || GetParam() == "none") GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  const IndexedMesh in = read_mesh(*shared / "meshes" / GetParam()).mesh;
  if (kSanitized && in.triangles.size() > kSanitizedMaxFaces)
    GTEST_SKIP() << "over " << kSanitizedMaxFaces << " faces: main stage only";
  const auto run = run_checked(in, {.preserve_geometry = true});
  expect_preserving_run(in, run);
}

// The two meshes where plain crossing splits cascade without end near T = 1.
TEST_P(PreserveCorpus, FeatureThresholdNearOneTerminates) {
  const auto shared = test::shared_dir();
  if (!shared || GetParam() == "none") GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  if (GetParam() != "coarse/knot_coarse.off" && GetParam() != "beetle.off" &&
      GetParam() != "coarse/horse_coarse.off")
    GTEST_SKIP() << "thresholds are exercised on knot_coarse, horse_coarse and beetle";
  if (kSanitized && GetParam() == "beetle.off") GTEST_SKIP() << "beetle: main stage only";
  const IndexedMesh in = read_mesh(*shared / "meshes" / GetParam()).mesh;
  for (double t : {0.9, 0.99, 1.0, 1.5}) {
    SCOPED_TRACE("threshold " + std::to_string(t));
    const auto run = run_checked(in, {.feature_threshold = t});
    EXPECT_TRUE(run.report.converged()) << to_string(run.report.status);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, PreserveCorpus, ::testing::ValuesIn(test::corpus_names()),
                         test::corpus_param_name);

}  // namespace
}  // namespace delmesh
