// The first pass's swaps in parts (MakeDelaunayOptions::parallel_swaps): on
// meshes large enough for them, every run is checked by run_checked
// (validity, exact input vertices, counts, topology, area, the independent
// Delaunay check), the parts' share of the swaps is reported, the output is
// the same on every run, and a run in one queue gives a Delaunay mesh too.
// threads_test.cpp compares thread counts.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {
namespace {

using test::run_checked;

struct LargeCase {
  Family family;
  std::size_t faces;
  std::uint64_t seed;
};

// Each over 100 000 edges with over 16 384 NLD ones: a third of the torus
// knot's edges are NLD, and the planar-random and bumpy-torus triangulations
// take several swaps per edge.
const std::vector<LargeCase>& large_cases() {
  static const std::vector<LargeCase> cases = {{Family::torus_knot, 70'000, 1},
                                               {Family::planar_random, 70'000, 1},
                                               {Family::bumpy_torus, 70'000, 3}};
  return cases;
}

std::string name(const LargeCase& c) {
  return std::string(to_string(c.family)) + " " + std::to_string(c.faces) + " seed " +
         std::to_string(c.seed);
}

IndexedMesh input(const LargeCase& c) {
  return generate(c.family, {.seed = c.seed, .target_faces = c.faces});
}

struct PlainRun {
  test::MeshWithPositions m;
  MakeDelaunayReport report;
};

// Without run_checked's references (for the repeated runs).
PlainRun run_plain(const IndexedMesh& in, const MakeDelaunayOptions& options = {}) {
  PlainRun run{test::build(in), {}};
  run.report = make_delaunay(run.m.mesh, run.m.positions, options);
  return run;
}

bool same_mesh(const test::MeshWithPositions& a, const test::MeshWithPositions& b) {
  if (a.mesh.triangles() != b.mesh.triangles()) return false;
  if (a.positions.size() != b.positions.size()) return false;
  return std::memcmp(a.positions.raw().data(), b.positions.raw().data(),
                     a.positions.size() * sizeof(Vec3)) == 0;
}

TEST(ParallelSwaps, LargeMeshesConvergeWithMostSwapsOnTheTwoThreads) {
  for (const LargeCase& c : large_cases()) {
    SCOPED_TRACE(name(c));
    const auto run = run_checked(input(c));
    const MakeDelaunayReport& r = run.report;
    EXPECT_TRUE(r.converged());
    ASSERT_GE(r.input.edges, 100'000u);
    ASSERT_GE(r.nld_edges_before, 16'384u);
    EXPECT_LE(r.parallel_swaps, r.swaps);
    // The generators number vertices along the surface, so the parts meet
    // along thin borders and most swaps are made in a part's queue.
    EXPECT_GT(r.parallel_swaps, r.swaps / 2);
  }
}

TEST(ParallelSwaps, TheOutputIsTheSameOnEveryRun) {
  for (const LargeCase& c : large_cases()) {
    SCOPED_TRACE(name(c));
    const IndexedMesh in = input(c);
    const PlainRun first = run_plain(in, {.threads = 2});
    for (int i = 0; i < 3; ++i) {
      const PlainRun again = run_plain(in, {.threads = 2});
      EXPECT_EQ(again.report.swaps, first.report.swaps);
      EXPECT_EQ(again.report.parallel_swaps, first.report.parallel_swaps);
      EXPECT_TRUE(same_mesh(again.m, first.m));
    }
  }
}

// Progress inside a long pass (progress_interval 0: at every chance), on
// the calling thread, consistent with the pass's end report (run_checked).
// On one thread the swap phase reports every 65 536 swaps (the refinement
// phase every 16 steps, with its refinements); on two, after the parts the
// calling thread runs.
TEST(ParallelSwaps, ReportsProgressInsideThePass) {
  const IndexedMesh in = input({Family::planar_random, 70'000, 1});
  for (const bool parallel : {false, true}) {
    SCOPED_TRACE(parallel ? "two threads" : "one thread");
    const test::CheckedRun run =
        run_checked(in, {.parallel_swaps = parallel, .progress_interval = 0.0, .threads = 2});
    ASSERT_TRUE(run.report.converged());
    ASSERT_FALSE(run.passes.empty());
    if (!parallel) {
      // The refinement phase's reports count refinements; the swap phase's none.
      std::size_t in_swaps = 0;
      for (const auto& [p, done_before] : run.running) in_swaps += p.refinements == 0;
      EXPECT_EQ(in_swaps, run.passes[0].swaps >> 16) << "one per 65 536 swaps";
    }
    // Without on_pass nothing is reported, and the mesh is the same.
    PlainRun plain =
        run_plain(in, {.parallel_swaps = parallel, .progress_interval = 0.0, .threads = 2});
    EXPECT_TRUE(same_mesh(plain.m, run.m));
  }
}

TEST(ParallelSwaps, OneThreadGivesADelaunayMeshToo) {
  const auto one = run_checked(input(large_cases()[0]), {.parallel_swaps = false});
  EXPECT_TRUE(one.report.converged());
  EXPECT_EQ(one.report.parallel_swaps, 0u);
  for (const LargeCase& c : large_cases()) {
    SCOPED_TRACE(name(c));
    const PlainRun run = run_plain(input(c), {.parallel_swaps = false});
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.parallel_swaps, 0u);
    EXPECT_EQ(check_delaunay(run.m.mesh, run.m.positions).nld_interior_edges, 0u);
  }
}

TEST(ParallelSwaps, BoundaryKeepOnAPlanarMeshGivesADelaunayTriangulation) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 5, .target_faces = 70'000});
  const auto run = run_checked(in, {.boundary = BoundaryMode::keep});
  EXPECT_TRUE(run.report.converged());
  EXPECT_GT(run.report.parallel_swaps, 0u);
  // Planar and no boundary split: no vertex is added.
  EXPECT_EQ(run.report.vertices_added, 0u);
}

// 1100 copies, side by side, of planar-random (seed 29, 60 faces) rounded
// to 1/64, whose folds hold NLD edges that a swap would turn into a face of
// zero area (folds_test.cpp): the parts refuse those swaps as the one queue
// does, and both runs end Delaunay without a face of zero area.
TEST(ParallelSwaps, FoldedCopiesMakeNoZeroAreaFaceInTheParts) {
  IndexedMesh one = generate(Family::planar_random, {.seed = 29, .target_faces = 60});
  for (Vec3& p : one.positions)
    for (int i = 0; i < 3; ++i) p[i] = std::nearbyint(p[i] * 64) / 64;
  IndexedMesh in;
  for (std::uint32_t k = 0; k < 1100; ++k) {
    const auto base = static_cast<std::uint32_t>(in.positions.size());
    for (const Vec3& p : one.positions) in.positions.push_back(p + Vec3(2.0 * k, 0, 0));
    for (const Triangle& t : one.triangles)
      in.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  auto zero_area = [](const HalfedgeMesh& m, const Positions& pos) {
    std::size_t n = 0;
    for (const Triangle& t : m.triangles())
      n += collinear(pos[Vertex(t[0])], pos[Vertex(t[1])], pos[Vertex(t[2])]);
    return n;
  };
  {
    const test::MeshWithPositions m = test::build(in);
    ASSERT_EQ(zero_area(m.mesh, m.positions), 0u);
  }
  for (const bool parallel : {true, false}) {
    SCOPED_TRACE(parallel ? "parts" : "one queue");
    const auto run = run_checked(in, {.parallel_swaps = parallel});
    const MakeDelaunayReport& r = run.report;
    ASSERT_GE(r.input.edges, 100'000u);
    ASSERT_GE(r.nld_edges_before, 16'384u);
    EXPECT_EQ(r.parallel_swaps > 0, parallel);
    EXPECT_TRUE(r.converged()) << to_string(r.status);
    EXPECT_GT(r.refined.exposed2, 0u);
    EXPECT_EQ(zero_area(run.m.mesh, run.m.positions), 0u);
  }
}

TEST(ParallelSwaps, SmallMeshesAndOtherModesRunOnOneThread) {
  const PlainRun small =
      run_plain(generate(Family::torus_knot, {.seed = 1, .target_faces = 20'000}));
  EXPECT_TRUE(small.report.converged());
  EXPECT_EQ(small.report.parallel_swaps, 0u);
  const PlainRun feature = run_plain(input(large_cases()[0]), {.feature_threshold = 0.9});
  EXPECT_TRUE(feature.report.converged());
  EXPECT_EQ(feature.report.parallel_swaps, 0u);
}

}  // namespace
}  // namespace delmesh
