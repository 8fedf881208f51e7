// make_delaunay at the ends of the double range: meshes scaled by powers of
// two give the same mesh scaled, and an edge too short to split stops the run
// with a status instead of a NaN.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"

namespace delmesh {
namespace {

IndexedMesh scaled(IndexedMesh m, int k) {
  for (Vec3& p : m.positions)
    for (int i = 0; i < 3; ++i) p[i] = std::ldexp(p[i], k);
  return m;
}

struct ModeCase {
  const char* name;
  MakeDelaunayOptions options;
};

std::vector<ModeCase> modes() {
  MakeDelaunayOptions swap;
  swap.statistics = true;  // the areas are compared too
  MakeDelaunayOptions preserve = swap;
  preserve.preserve_geometry = true;
  MakeDelaunayOptions feature = swap;
  feature.feature_threshold = 0.9;
  return {{"swap", swap}, {"preserve", preserve}, {"feature 0.9", feature}};
}

// Coordinates near 2^±900 overflow or underflow every squared length; those
// near 2^±500 their products. Scaled by a power of two, the run must make the
// same decisions and the same split points: the output is the unscaled
// output, scaled, bit for bit.
TEST(MakeDelaunayScale, PowerOfTwoScalingGivesTheSameMeshScaled) {
  for (const Family f : all_families()) {
    const IndexedMesh base = generate(f, {.seed = 3});
    for (const ModeCase& mode : modes()) {
      auto ref = test::build(base);
      const MakeDelaunayReport r0 = make_delaunay(ref.mesh, ref.positions, mode.options);
      ASSERT_TRUE(r0.converged()) << to_string(f) << " " << mode.name;
      for (const int k : {-900, -500, 500, 900}) {
        SCOPED_TRACE(std::string(to_string(f)) + " " + mode.name + " 2^" + std::to_string(k));
        auto run = test::build(scaled(base, k));
        const MakeDelaunayReport r = make_delaunay(run.mesh, run.positions, mode.options);
        EXPECT_EQ(test::validation_problems(run.mesh), "");
        EXPECT_EQ(r.status, r0.status);
        EXPECT_EQ(r.swaps, r0.swaps);
        EXPECT_EQ(r.vertices_added, r0.vertices_added);
        ASSERT_EQ(run.mesh.triangles(), ref.mesh.triangles());
        ASSERT_EQ(run.positions.size(), ref.positions.size());
        std::size_t moved = 0;
        for (std::size_t i = 0; i < ref.positions.size(); ++i)
          for (int c = 0; c < 3; ++c)
            moved += run.positions.raw()[i][c] != std::ldexp(ref.positions.raw()[i][c], k);
        EXPECT_EQ(moved, 0u) << "coordinates that are not the unscaled ones, scaled";
        EXPECT_TRUE(check_delaunay(run.mesh, run.positions, mode.options.boundary).is_delaunay);
        if (std::abs(k) <= 500) {  // areas of 2^(2k) are representable
          EXPECT_EQ(r.area_before, std::ldexp(r0.area_before, 2 * k));
          EXPECT_EQ(r.area_after, std::ldexp(r0.area_after, 2 * k));
        }
      }
    }
  }
}

// Coordinates that no power of two brings near 1 exactly (huge ones beside
// ones at the bottom of the range): the geometry-preserving refinement would
// overflow its constructions (the soak's crashes, docs/reliability.md), so it
// refuses with an InputError and changes nothing; Algorithm 1 runs.
TEST(MakeDelaunayScale, UnscalableCoordinatesAreRefusedByTheRefinementOnly) {
  std::vector<IndexedMesh> meshes;
  for (const Family f : {Family::noisy_sphere, Family::cylinder, Family::planar_random}) {
    IndexedMesh m = scaled(generate(f, {.seed = 3}), 600);
    m.positions[1].x() = 5e-324;  // ulp-sized: 2^-600 would lose it
    meshes.push_back(m);
  }
  // fuzz_arrays' input: one triangle from the subnormals to DBL_MAX.
  meshes.push_back({{{0, 5e-324, 1e-300}, {3.875, 0, 0}, {0, 1.7976931348623157e308, 0}}, {{0, 1, 2}}});
  for (const IndexedMesh& m : meshes) {
    for (const ModeCase& mode : modes()) {
      SCOPED_TRACE(std::string(mode.name) + " " + std::to_string(m.triangles.size()) + " faces");
      auto run = test::build(m);
      const std::vector<Triangle> before = run.mesh.triangles();
      if (mode.options.preserve_geometry || mode.options.feature_threshold > -1) {
        EXPECT_THROW((void)make_delaunay(run.mesh, run.positions, mode.options), InputError);
        EXPECT_EQ(run.mesh.triangles(), before);
        EXPECT_EQ(run.positions.raw(), m.positions);
        continue;
      }
      const MakeDelaunayReport r = make_delaunay(run.mesh, run.positions, mode.options);
      EXPECT_EQ(test::validation_problems(run.mesh), "");
      for (std::size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_EQ(run.positions.raw()[i], m.positions[i]);
      }
      if (r.converged()) {
        EXPECT_TRUE(check_delaunay(run.mesh, run.positions, mode.options.boundary).is_delaunay);
      }
    }
  }
}

// A unit-sized mesh with an obtuse boundary corner a few subnormals wide at
// the origin: the split point's lengths underflow to zero there. The run
// must end (converged, or split_not_representable naming an edge of the
// mesh) with every property of a checked run, and no NaN in the output.
TEST(MakeDelaunayScale, EdgeTooShortToSplitEndsTheRunCleanly) {
  const double d = std::ldexp(1.0, -1074);  // the smallest subnormal
  IndexedMesh in;
  in.positions = {{0, 0, 0}, {3 * d, 0, 0}, {d, d, 0}, {-1, 1, 0}, {0, -1, 0}};
  in.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  for (const ModeCase& mode : modes()) {
    SCOPED_TRACE(mode.name);
    const test::CheckedRun run = test::run_checked(in, mode.options);
    const MakeDelaunayReport& r = run.report;
    if (r.status == MakeDelaunayStatus::split_not_representable) {
      const Halfedge h = run.m.mesh.find_halfedge(r.unsplittable[0], r.unsplittable[1]);
      EXPECT_TRUE(h.is_valid()) << "the unsplittable edge is not an edge of the mesh";
      EXPECT_GT(r.nld_edges_remaining, 0u);
      EXPECT_NE(r.unsplittable_reason, UnsplittableReason::none);
    } else {
      EXPECT_TRUE(r.converged()) << to_string(r.status);
      EXPECT_EQ(r.unsplittable_reason, UnsplittableReason::none);
    }
  }
}

TEST(MakeDelaunayScale, StatusName) {
  EXPECT_STREQ(to_string(MakeDelaunayStatus::split_not_representable), "split_not_representable");
  EXPECT_STREQ(to_string(UnsplittableReason::zero_area_face), "zero_area_face");
}

// Subnormal coordinates: the run scales them up exactly, but a split point
// made there may round when scaled back, even onto a vertex (a review found
// make "converged" where check found an NLD edge, and at 2^-1072 a
// degenerate face). A mesh whose every coordinate is subnormal is refused,
// unchanged; near the bottom of the normal doubles, where only coordinates
// near 0 round, make's verdict is check's on every mesh.
TEST(MakeDelaunayScale, SubnormalOutputsAreJudgedOnTheirOwnCoordinates) {
  for (const Family f : all_families()) {
    for (const std::size_t faces : {500u, 2000u}) {
      const IndexedMesh base = generate(f, {.seed = 3, .target_faces = faces});
      for (const int k : {-1074 + 60, -1060, -1021, -1018, -1010}) {
        for (const ModeCase& mode : modes()) {
          SCOPED_TRACE(std::string(to_string(f)) + " " + std::to_string(faces) + " " + mode.name +
                       " 2^" + std::to_string(k));
          const IndexedMesh in = scaled(base, k);
          auto run = test::build(in);
          MakeDelaunayReport r;
          try {
            r = make_delaunay(run.mesh, run.positions, mode.options);
          } catch (const InputError& e) {
            // Refused before anything changed: every coordinate subnormal,
            // or (the refinement) coordinates no power of two scales exactly.
            EXPECT_EQ(run.positions.raw(), in.positions);
            EXPECT_EQ(run.mesh.triangles(), in.triangles);
            if (k <= -1060) {
              EXPECT_NE(std::string(e.what()).find("subnormal"), std::string::npos);
            }
            continue;
          }
          EXPECT_GT(k, -1060) << "an all-subnormal mesh must be refused";
          EXPECT_EQ(test::validation_problems(run.mesh), "");
          EXPECT_NO_THROW(validate_input(run.mesh, run.positions));
          const CheckReport c = check_delaunay(run.mesh, run.positions, mode.options.boundary);
          const std::size_t left =
              c.nld_interior_edges +
              (mode.options.boundary == BoundaryMode::split ? c.obtuse_boundary_edges : 0);
          EXPECT_EQ(r.converged(), c.is_delaunay) << to_string(r.status);
          EXPECT_EQ(r.nld_edges_remaining, left);
        }
      }
    }
  }
}

}  // namespace
}  // namespace delmesh
