// MakeDelaunayOptions::fixed_edges: a fixed edge is never swapped away; where
// it is not locally Delaunay it is split, so the output covers it with a chain
// of its pieces (found from the provenance records, checked against the
// output's edges), and the output is still a valid Delaunay mesh in every mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/core/errors.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"

namespace delmesh {
namespace {

using test::build;
using test::diamond;
using test::MeshWithPositions;

// Every edge with probability `share`, from a fixed seed.
std::vector<Edge> random_edges(const IndexedMesh& in, double share, std::uint64_t seed) {
  const MeshWithPositions built = build(in);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution pick(share);
  std::vector<Edge> out;
  for (std::uint32_t e = 0; e < built.mesh.num_edges(); ++e)
    if (pick(rng)) out.emplace_back(e);
  return out;
}

// The output vertices on input edge [a, b]: a, the added vertices whose
// record puts them on it (by their parameter), b. Consecutive ones must be
// joined by an output edge, which is what "never swapped away" means.
void expect_covered(const HalfedgeMesh& in_mesh, const std::vector<Edge>& fixed,
                    const test::CheckedRun& run) {
  const HalfedgeMesh& m = run.m.mesh;
  const std::size_t n_out = m.num_vertices();
  for (const Edge e : fixed) {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    const Vertex a = in_mesh.tail(h), b = in_mesh.tip(h);
    std::vector<std::pair<double, Vertex>> chain{{0.0, a}, {1.0, b}};
    for (const SurfacePoint& p : run.report.provenance) {
      if (p.vertex.idx() >= n_out || p.on != SurfacePointOn::input_edge) continue;
      if (p.from[0] == a && p.from[1] == b) chain.emplace_back(p.weights[1], p.vertex);
      if (p.from[0] == b && p.from[1] == a) chain.emplace_back(1.0 - p.weights[1], p.vertex);
    }
    std::sort(chain.begin(), chain.end());
    for (std::size_t i = 0; i + 1 < chain.size(); ++i)
      EXPECT_TRUE(m.find_halfedge(chain[i].second, chain[i + 1].second).is_valid())
          << "fixed edge " << a.idx() << "-" << b.idx() << ": no output edge between "
          << chain[i].second.idx() << " and " << chain[i + 1].second.idx();
  }
}

struct Case {
  const char* name;
  MakeDelaunayOptions options;
};

std::vector<Case> cases() {
  return {{"swap", {}},
          {"preserve", {.preserve_geometry = true}},
          {"feature", {.feature_threshold = 0.9}},
          {"keep_boundary", {.boundary = BoundaryMode::keep}},
          {"shell", {.preserve_geometry = true, .split_rule = SplitRule::shell}}};
}

TEST(FixedEdges, RandomEdgeSetsAreCoveredInEveryMode) {
  for (const Family family : all_families()) {
    const IndexedMesh in = generate(family, {.seed = 3});
    const std::vector<Edge> fixed = random_edges(in, 0.15, 11);
    const MeshWithPositions in_built = build(in);
    for (Case c : cases()) {
      SCOPED_TRACE(std::string(to_string(family)) + " " + c.name);
      c.options.fixed_edges = fixed;
      c.options.record_provenance = true;
      const test::CheckedRun run = test::run_checked(in, c.options);
      EXPECT_TRUE(run.report.converged()) << to_string(run.report.status);
      EXPECT_TRUE(run.report.conforming);
      expect_covered(in_built.mesh, fixed, run);
    }
  }
}

// A planar quad whose diagonal is not locally Delaunay: swapped without the
// fix, split (its opposite diagonal never made) with it.
TEST(FixedEdges, AFixedDiagonalIsSplitNotSwapped) {
  const IndexedMesh in = diamond(0.5);  // [0,1] of length 2 between apexes at height 0.5
  const MeshWithPositions built = build(in);
  const Edge diag = HalfedgeMesh::edge(built.mesh.find_halfedge(Vertex(0), Vertex(1)));
  for (Case c : cases()) {
    SCOPED_TRACE(c.name);
    const test::CheckedRun plain = test::run_checked(in, c.options);
    ASSERT_TRUE(plain.report.converged());
    const std::vector<Edge> fixed{diag};
    c.options.fixed_edges = fixed;
    c.options.record_provenance = true;
    const test::CheckedRun run = test::run_checked(in, c.options);
    ASSERT_TRUE(run.report.converged());
    EXPECT_GT(run.m.mesh.num_vertices(), 4u);
    EXPECT_FALSE(run.m.mesh.find_halfedge(Vertex(2), Vertex(3)).is_valid())
        << "the fixed diagonal was swapped";
    expect_covered(built.mesh, fixed, run);
  }
}

// Fixed edges inside a plane cut its region: the refinement must still end
// with every edge locally Delaunay and every fixed edge covered. With every
// edge of this sliver triangulation fixed it is a conforming Delaunay
// triangulation of a graph with tiny angles: ~50 000 vertices for 304, past
// the default growth bound, which must stop it cleanly; a larger bound lets it
// finish.
TEST(FixedEdges, FixedEdgesInsideAPlaneCutItsRegion) {
  const IndexedMesh in = generate(Family::planar_random, {.seed = 5, .resolution = 300});
  const MeshWithPositions in_built = build(in);
  for (const double share : {0.02, 0.3, 1.0}) {
    SCOPED_TRACE(share);
    const std::vector<Edge> fixed = random_edges(in, share, 7);
    MakeDelaunayOptions o{.preserve_geometry = true};
    o.fixed_edges = fixed;
    o.record_provenance = true;
    test::CheckedRun run = test::run_checked(in, o);
    if (share == 1.0) {
      EXPECT_EQ(run.report.status, MakeDelaunayStatus::max_vertices_reached);
      EXPECT_LE(run.m.mesh.num_vertices(), run.report.max_vertices);
      o.max_vertices = 200'000;
      run = test::run_checked(in, o);
    }
    EXPECT_TRUE(run.report.converged()) << to_string(run.report.status);
    expect_covered(in_built.mesh, fixed, run);
  }
}

TEST(FixedEdges, SameOutputForEveryThreadCount) {
  const IndexedMesh in = generate(Family::torus_knot, {.seed = 2, .target_faces = 40000});
  const std::vector<Edge> fixed = random_edges(in, 0.05, 1);
  std::vector<Vec3> first;
  for (const int threads : {1, 2, 3}) {
    MeshWithPositions m = build(in);
    MakeDelaunayOptions o{.threads = threads};
    o.fixed_edges = fixed;
    const MakeDelaunayReport r = make_delaunay(m.mesh, m.positions, o);
    EXPECT_TRUE(r.converged());
    if (first.empty())
      first = m.positions.raw();
    else
      EXPECT_EQ(first, m.positions.raw()) << threads;
  }
}

TEST(FixedEdges, AnEdgeOutOfRangeIsRefusedBeforeAnyChange) {
  const IndexedMesh in = diamond(0.5);
  MeshWithPositions m = build(in);
  const std::vector<Edge> fixed{Edge(99)};
  MakeDelaunayOptions o;
  o.fixed_edges = fixed;
  EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, o), InputError);
  EXPECT_EQ(m.mesh.num_vertices(), 4u);
  EXPECT_EQ(m.positions.raw(), in.positions);
  const std::vector<Edge> invalid{Edge()};
  o.fixed_edges = invalid;
  EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, o), InputError);
}

}  // namespace
}  // namespace delmesh
