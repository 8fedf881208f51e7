// Termination without the operation guard (issue 25): the growth bound
// (MakeDelaunayOptions::max_vertices), progress inside long refinement
// passes, nearly flat meshes and coordinates of wildly different scales.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/generate/generate.h"
#include "support/sanitized.h"

namespace delmesh {
namespace {

using test::run_checked;

// planar-random with every z moved by a normal deviate of `sigma`: no four
// points are coplanar any more (for sigma > 0), so with preserve_geometry
// every face is its own region and every edge a crease.
IndexedMesh jittered_planar(std::uint64_t seed, int points, double sigma) {
  IndexedMesh m = generate(Family::planar_random, {.seed = seed, .resolution = points});
  if (sigma > 0) test::jitter_z(m, sigma, seed);
  return m;
}

// A generic tetrahedron with x multiplied by 1e150 and y by 1e-150: faces of
// sides 1e150 and 1, with angles of 1e-146 degrees.
IndexedMesh wild_scale_tetrahedron() {
  IndexedMesh m;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.866, 0), Vec3(0.5, 0.289, 0.816)})
    m.positions.push_back(Vec3(p.x() * 1e150, p.y() * 1e-150, p.z()));
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return m;
}

TEST(GrowthBound, DefaultIsSixteenTimesTheInputPlusTenThousand) {
  const IndexedMesh in = generate(Family::torus_knot, {});
  const auto run = run_checked(in);
  ASSERT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.max_vertices, 16 * in.positions.size() + 10'000);
  const auto set = run_checked(in, {.preserve_geometry = true, .max_vertices = 123'456});
  EXPECT_EQ(set.report.max_vertices, 123'456u);
  EXPECT_STREQ(to_string(MakeDelaunayStatus::max_vertices_reached), "max_vertices_reached");
}

// The near-flat runaway of issue 25: where the exactly flat mesh is one
// region and needs only its boundary splits, the jittered one is a
// conforming Delaunay triangulation of every input edge (docs/design.md,
// "Nearly flat input"). The growth bound stops it with a status, the mesh
// valid, its input vertices exact and every split on the surface.
TEST(GrowthBound, NearlyFlatPreservingRunStopsAtTheBound) {
  // Under AddressSanitizer a smaller mesh (400 points need some 65 000
  // vertices, still far past their bound of 16 400).
  const int points = test::kSanitized ? 400 : 1500;
  const IndexedMesh flat = jittered_planar(1, points, 0.0);
  const auto f = run_checked(flat, {.preserve_geometry = true});
  ASSERT_TRUE(f.report.converged());
  EXPECT_LT(f.report.vertices_added, 200u);

  const IndexedMesh in = jittered_planar(1, points, 1e-15);
  const auto run = run_checked(in, {.preserve_geometry = true});
  EXPECT_EQ(run.report.status, MakeDelaunayStatus::max_vertices_reached);
  EXPECT_EQ(run.report.max_vertices, 16 * in.positions.size() + 10'000);
  // No split passes the bound; the run stops at the first one that would.
  EXPECT_EQ(run.report.output.vertices, run.report.max_vertices);
  EXPECT_LT(run.report.swaps + run.report.refined.total(), run.report.max_operations / 10);
  test::expect_surface_preserved(in, run.m.mesh, run.m.positions);
}

// Small nearly flat meshes converge, at every jitter, in a number of added
// vertices that does not depend on the jitter's size (the regions are the
// faces whatever it is), far above the flat mesh's.
TEST(GrowthBound, SmallNearlyFlatMeshesConvergeAtEveryJitter) {
  for (const double sigma : {1e-15, 1e-9, 1e-3}) {
    SCOPED_TRACE(sigma);
    const IndexedMesh in = jittered_planar(2, 40, sigma);
    const auto run = run_checked(in, {.preserve_geometry = true});
    ASSERT_TRUE(run.report.converged()) << to_string(run.report.status);
    EXPECT_LE(run.report.output.vertices, run.report.max_vertices);
    test::expect_surface_preserved(in, run.m.mesh, run.m.positions);
  }
}

// On the wild-scale tetrahedron run_checked's references themselves fail
// (Heron's formula on sides of 1e150 and 1, angles of 1e-146 degrees), so
// this checks what needs no rounded reference: a valid mesh, the input
// vertices bit for bit, the counts, and the reports inside passes.
struct WildRun {
  test::MeshWithPositions m;
  MakeDelaunayReport report;
  std::vector<PassProgress> running, done;
};
WildRun run_wild(const IndexedMesh& in, MakeDelaunayOptions options = {}) {
  WildRun run{test::build(in), {}, {}, {}};
  options.on_pass = [&run](const PassProgress& p) { (p.done ? run.done : run.running).push_back(p); };
  run.report = make_delaunay(run.m.mesh, run.m.positions, options);
  EXPECT_EQ(test::validation_problems(run.m.mesh), "");
  EXPECT_EQ(run.m.positions.size(), run.m.mesh.num_vertices());
  for (std::size_t i = 0; i < in.positions.size(); ++i)
    EXPECT_EQ(std::memcmp(&run.m.positions[Vertex(static_cast<std::uint32_t>(i))],
                          &in.positions[i], sizeof(Vec3)),
              0);
  EXPECT_EQ(run.report.output.vertices, run.m.mesh.num_vertices());
  EXPECT_EQ(run.report.vertices_added,
            run.report.refined.total() + 2 * (run.report.refined.exposed3 +
                                              run.report.refined.exposed4) -
                run.report.vertices_removed);
  std::size_t refinements = 0;
  for (const PassProgress& p : run.done) refinements += p.refinements;
  EXPECT_EQ(refinements, run.report.refined.total());
  return run;
}

// The swap mode's 4-exposed repairs doubled this tetrahedron's vertices on
// every pass, to the growth bound, while the norms of cross products of its
// sides (1e150 and 1) underflowed in the careful paths of the geometry
// (docs/design.md, "Wild scales"); with those paths fixed every mode
// converges on it, to an exactly checked Delaunay mesh.
TEST(WildScale, TetrahedronConvergesInEveryMode) {
  const IndexedMesh in = wild_scale_tetrahedron();
  for (const MakeDelaunayOptions& o :
       {MakeDelaunayOptions{}, MakeDelaunayOptions{.preserve_geometry = true},
        MakeDelaunayOptions{.feature_threshold = 0.9}}) {
    const auto p = run_wild(in, o);
    EXPECT_TRUE(p.report.converged()) << to_string(p.report.status);
    EXPECT_EQ(check_delaunay(p.m.mesh, p.m.positions).nld_interior_edges, 0u);
    EXPECT_LT(p.report.output.vertices, 100u);
  }
  // A bound below what the swap mode needs (11 vertices) stops it there.
  const auto small = run_wild(in, {.max_vertices = 8});
  EXPECT_EQ(small.report.status, MakeDelaunayStatus::max_vertices_reached);
  EXPECT_LE(small.report.output.vertices, 8u);
  EXPECT_GT(small.report.output.vertices, 4u);
}

// Every long pass reports inside itself (progress_interval 0: at every
// chance), refinement phases too: run_checked checks that the reports add
// up to the pass's end.
TEST(Progress, LongRefinementPassesReportMoreThanOnce) {
  {
    SCOPED_TRACE("swap mode, the 2-exposed repairs of a thin slab");
    const auto run = run_wild(generate(Family::thin_slab, {.target_faces = 2000}),
                              {.progress_interval = 0.0});
    ASSERT_TRUE(run.report.converged()) << to_string(run.report.status);
    ASSERT_GT(run.report.refined.total(), 1000u);
    std::size_t with_refinements = 0, last = 0;
    int last_pass = 0;
    for (const PassProgress& p : run.running) {
      with_refinements += p.refinements > 0;
      ASSERT_GE(p.pass, 1);
      ASSERT_LE(p.pass, run.report.passes);
      if (p.pass != last_pass) last = 0;
      EXPECT_GE(p.refinements, last);
      EXPECT_LE(p.refinements, run.done[static_cast<std::size_t>(p.pass - 1)].refinements);
      last = p.refinements;
      last_pass = p.pass;
    }
    EXPECT_GT(with_refinements, 1u);
  }
  {
    SCOPED_TRACE("preserving, a nearly flat mesh");
    const auto run = run_checked(jittered_planar(3, 80, 1e-12),
                                 {.preserve_geometry = true, .progress_interval = 0.0});
    ASSERT_TRUE(run.report.converged());
    ASSERT_EQ(run.report.passes, 1);
    std::size_t with_refinements = 0;
    for (const auto& [p, done_before] : run.running) with_refinements += p.refinements > 0;
    EXPECT_GT(with_refinements, 1u);
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// One vertex at DBL_MAX, three at unit size: the long edges' split points
// round onto each other (1 is lost against 1e308), which once gave 52 faces
// with two vertices at one point. A run may stop there, but never writes a
// face of zero area, in any mode.
TEST(ExtremeRange, NoZeroAreaFaceInAnyMode) {
  const double big = std::numeric_limits<double>::max();
  IndexedMesh in;
  in.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(big, big, big)};
  in.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::vector<MakeDelaunayOptions> modes = {
      {}, {.preserve_geometry = true}, {.preserve_geometry = true, .split_rule = SplitRule::shell},
      {.feature_threshold = 0.9}};
  for (std::size_t k = 0; k < modes.size(); ++k) {
    SCOPED_TRACE(k);
    test::MeshWithPositions m = test::build(in);
    const MakeDelaunayReport r = make_delaunay(m.mesh, m.positions, modes[k]);
    EXPECT_EQ(test::validation_problems(m.mesh), "");
    EXPECT_EQ(std::memcmp(m.positions.raw().data(), in.positions.data(), 4 * sizeof(Vec3)), 0);
    std::size_t zero_area = 0;
    for (const Triangle& t : m.mesh.triangles())
      zero_area += collinear(m.positions[Vertex(t[0])], m.positions[Vertex(t[1])],
                             m.positions[Vertex(t[2])]);
    EXPECT_EQ(zero_area, 0u) << to_string(r.status);
    if (r.converged()) {
      EXPECT_TRUE(check_delaunay(m.mesh, m.positions).is_delaunay);
    } else {
      EXPECT_TRUE(r.status == MakeDelaunayStatus::split_not_representable ||
                  r.status == MakeDelaunayStatus::max_vertices_reached)
          << to_string(r.status);
    }
  }
}

}  // namespace
}  // namespace delmesh
