// Properties of make_delaunay over every generator family and many seeds, each
// run through run_checked (validity, exact input vertices, counts, topology,
// area never increasing, the independent Delaunay check, honest status), plus:
// convergence and idempotence with the defaults, BoundaryMode::keep, the
// Section 5 threshold 0.9, and thresholds above 1, where no non-planar swap
// may happen and the output surface must coincide with the input.

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/generate/generate.h"

namespace delmesh {
namespace {

using test::run_checked;

class FamilyProperties : public ::testing::TestWithParam<Family> {};

// Defaults (split boundaries, no features): Algorithm 1 converges on every
// family (Section 5: "we have not found a single case where Algorithm 1
// failed to terminate"), and the output is a fixed point.
TEST_P(FamilyProperties, DefaultOptionsConvergeToADelaunayMesh) {
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    SCOPED_TRACE(std::string(to_string(GetParam())) + " seed " + std::to_string(seed));
    const IndexedMesh in = generate(GetParam(), {.seed = seed});
    const auto run = run_checked(in);
    ASSERT_TRUE(run.report.converged()) << to_string(run.report.status);
    const auto c = test::independent_check(run.m.mesh, run.m.positions);
    EXPECT_EQ(c.nld_interior, 0u);
    EXPECT_EQ(c.obtuse_boundary, 0u);
    if (seed <= 5) {
      const IndexedMesh out{run.m.positions.raw(), run.m.mesh.triangles()};
      const auto again = run_checked(out);
      EXPECT_EQ(again.report.swaps + again.report.refined.total(), 0u)
          << "output is not a fixed point";
    }
  }
}

TEST_P(FamilyProperties, KeepBoundaryConvergesWithoutBoundarySplits) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(std::string(to_string(GetParam())) + " seed " + std::to_string(seed));
    const auto run =
        run_checked(generate(GetParam(), {.seed = seed}), {.boundary = BoundaryMode::keep});
    ASSERT_TRUE(run.report.converged());
    EXPECT_EQ(test::independent_check(run.m.mesh, run.m.positions).nld_interior, 0u);
  }
}

// Section 5's threshold 0.9: feature edges split instead of swapped.
TEST_P(FamilyProperties, FeatureThresholdPointNineConverges) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(std::string(to_string(GetParam())) + " seed " + std::to_string(seed));
    const auto run = run_checked(generate(GetParam(), {.seed = seed}), {.feature_threshold = 0.9});
    EXPECT_TRUE(run.report.converged()) << to_string(run.report.status);
  }
}

// Threshold above 1: only exactly planar quads may be swapped, so the output
// surface is the input surface. Section 5 warns that with thresholds close to
// 1 "the algorithm often does not terminate"; the operation count is bounded
// here, and on a run that stops early only the surface and the honesty of the
// report are asserted (run_checked: status converged exactly when the
// independent check finds nothing).
TEST_P(FamilyProperties, ThresholdAboveOneNeverMovesTheSurface) {
  const Family f = GetParam();
  std::size_t converged = 0, runs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(std::string(to_string(f)) + " seed " + std::to_string(seed));
    const IndexedMesh in = generate(f, {.seed = seed});
    const auto run = run_checked(in, {.feature_threshold = 1.5, .max_operations = 4000});
    test::expect_surface_preserved(in, run.m.mesh, run.m.positions);
    ++runs;
    if (run.report.converged()) {
      ++converged;
      EXPECT_EQ(test::independent_violations(run.m.mesh, run.m.positions, BoundaryMode::split), 0u);
    } else {
      EXPECT_EQ(run.report.status, MakeDelaunayStatus::max_operations_reached);
    }
  }
  // The families whose refinement terminates here (observed, and cheap): the
  // full property holds on every seed.
  if (f == Family::noisy_sphere || f == Family::cylinder || f == Family::planar_random ||
      f == Family::tetrahedron || f == Family::hemisphere || f == Family::bumpy_torus) {
    EXPECT_EQ(converged, runs) << "expected to converge with threshold 1.5";
  }
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, FamilyProperties, ::testing::ValuesIn(all_families()),
                         [](const ::testing::TestParamInfo<Family>& param_info) {
                           std::string n = to_string(param_info.param);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// Surface preservation is a real check: a non-planar swap fails it.
TEST(SurfacePreservedCheck, DetectsANonPlanarSwap) {
  const IndexedMesh in = test::folded_diamond(0.5, 0.3);
  const auto run = run_checked(in);
  ASSERT_EQ(run.report.swaps, 1u);
  EXPECT_GT(test::count_off_surface(in, run.m.mesh, run.m.positions, false), 0u);
}

// The generator families deliver the cases they promise (otherwise the tests
// above would not exercise TetRefine): checked on the input, independently.
TEST(FamilyInputs, ContainTheAdvertisedSwapTets) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto classify = [&](Family f) {
      const auto m = test::build(generate(f, {.seed = seed}));
      return test::classify_nld_edges(m.mesh, m.positions);
    };
    EXPECT_GE(classify(Family::torus_knot).exposed2, 1u);
    EXPECT_GE(classify(Family::thin_slab).exposed2, 1u);
    EXPECT_GE(classify(Family::noisy_sphere).exposed3, 1u);
    EXPECT_GE(classify(Family::tetrahedron).exposed4, 1u);
    EXPECT_GE(classify(Family::cylinder).swappable, 1u);
    const auto hemi = test::build(generate(Family::hemisphere, {.seed = seed}));
    EXPECT_GE(test::independent_check(hemi.mesh, hemi.positions).obtuse_boundary, 1u);
  }
}

// The repairs really run on those families.
TEST(FamilyInputs, DefaultRunsUseEveryRepair) {
  RefinementCounts sum;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (Family f : all_families()) {
      const auto m = run_checked(generate(f, {.seed = seed}));
      sum.exposed2 += m.report.refined.exposed2;
      sum.exposed3 += m.report.refined.exposed3;
      sum.exposed4 += m.report.refined.exposed4;
      sum.boundary += m.report.refined.boundary;
    }
  EXPECT_GT(sum.exposed2, 0u);
  EXPECT_GT(sum.exposed3, 0u);
  EXPECT_GT(sum.exposed4, 0u);
  EXPECT_GT(sum.boundary, 0u);
}

}  // namespace
}  // namespace delmesh
