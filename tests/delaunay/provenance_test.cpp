// MakeDelaunayOptions::record_provenance: every added vertex's record puts it
// where it is, on the input face or edge it names (checked against the input
// mesh kept here, not the tracker's copy), and follows pruning's renumbering.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

double bbox_diagonal(const std::vector<Vec3>& p) {
  Vec3 lo = p.front(), hi = p.front();
  for (const Vec3& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return (hi - lo).norm();
}

struct Checked {
  std::size_t on_face = 0, on_edge = 0, on_current = 0;
};

// The records of a run on `in` whose result is (m, pos): one per output
// vertex past the input's, each a valid point of what it names that lies at
// the vertex (1e-12 of the diagonal); current-edge records only where
// `current_ok`, naming input vertices or earlier records.
void expect_records(const IndexedMesh& in, const MakeDelaunayReport& rep, const HalfedgeMesh& m,
                    const Positions& pos, bool current_ok, Checked* counts = nullptr) {
  Checked dummy;
  Checked& c = counts != nullptr ? *counts : dummy;
  const std::size_t n_in = in.positions.size(), n_out = m.num_vertices();
  const double tol = 1e-12 * bbox_diagonal(in.positions);
  std::set<std::pair<std::uint32_t, std::uint32_t>> input_edges;
  for (const Triangle& t : in.triangles)
    for (int k = 0; k < 3; ++k)
      input_edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  EXPECT_EQ(rep.provenance.size(), n_out - n_in + rep.provenance_scratch);
  std::vector<Vec3> value(in.positions);  // the sweep a user would do
  value.resize(n_out + rep.provenance_scratch, Vec3::Constant(std::nan("")));
  std::vector<bool> done(n_out + rep.provenance_scratch, false);
  std::fill(done.begin(), done.begin() + static_cast<std::ptrdiff_t>(n_in), true);
  for (const SurfacePoint& p : rep.provenance) {
    const std::uint32_t v = p.vertex.idx();
    ASSERT_TRUE(v >= n_in && v < done.size()) << v;
    ASSERT_FALSE(done[v]) << "two records for vertex " << v;
    double sum = 0;
    for (const double w : p.weights) {
      EXPECT_GE(w, -1e-12);
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    switch (p.on) {
      case SurfacePointOn::input_face: {
        ++c.on_face;
        ASSERT_LT(p.face.idx(), in.triangles.size());
        const Triangle& t = in.triangles[p.face.idx()];
        for (int k = 0; k < 3; ++k) EXPECT_EQ(p.from[k].idx(), t[k]);
        break;
      }
      case SurfacePointOn::input_edge:
        ++c.on_edge;
        EXPECT_FALSE(p.face.is_valid());
        EXPECT_EQ(input_edges.count(std::minmax(p.from[0].idx(), p.from[1].idx())), 1u)
            << "not an input edge: " << p.from[0].idx() << " " << p.from[1].idx();
        EXPECT_EQ(p.weights[2], 0.0);
        break;
      case SurfacePointOn::current_edge:
        ++c.on_current;
        EXPECT_TRUE(current_ok) << "vertex " << v << " is not on the input";
        for (int k = 0; k < 2; ++k)
          EXPECT_TRUE(p.from[k].idx() < done.size() && done[p.from[k].idx()])
              << "refers to a vertex not made yet";
        EXPECT_EQ(p.weights[2], 0.0);
        break;
    }
    if (p.on == SurfacePointOn::input_face) {
      EXPECT_TRUE(p.kind == SplitKind::preserve) << to_string(p.kind);
    }
    Vec3 x = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (p.weights[k] != 0.0 || p.from[k].is_valid()) x += p.weights[k] * value[p.from[k].idx()];
    value[v] = x;
    done[v] = true;
    if (v < n_out) {
      EXPECT_LE((x - pos[Vertex(v)]).norm(), tol)
          << "vertex " << v << " (" << to_string(p.kind) << ")";
    }
  }
  for (std::size_t v = n_in; v < n_out; ++v) EXPECT_TRUE(done[v]) << "no record for vertex " << v;
}

struct Recorded {
  test::MeshWithPositions m;
  MakeDelaunayReport report;
};

Recorded run(const IndexedMesh& in, MakeDelaunayOptions opt) {
  Recorded r{test::build(in), {}};
  opt.record_provenance = true;
  r.report = make_delaunay(r.m.mesh, r.m.positions, opt);
  return r;
}

TEST(Provenance, OffRecordsNothing) {
  test::MeshWithPositions m = test::build(generate(Family::hemisphere));
  const MakeDelaunayReport rep = make_delaunay(m.mesh, m.positions, {.preserve_geometry = true});
  EXPECT_GT(rep.vertices_added, 0u);
  EXPECT_TRUE(rep.provenance.empty());
}

// Recording changes nothing in the result.
TEST(Provenance, SameOutputWithAndWithout) {
  for (const MakeDelaunayOptions& opt :
       {MakeDelaunayOptions{}, MakeDelaunayOptions{.preserve_geometry = true},
        MakeDelaunayOptions{.feature_threshold = 0.9}}) {
    for (const Family f : all_families()) {
      const IndexedMesh in = generate(f);
      test::MeshWithPositions a = test::build(in);
      (void)make_delaunay(a.mesh, a.positions, opt);
      const Recorded b = run(in, opt);
      EXPECT_EQ(a.mesh.triangles(), b.m.mesh.triangles()) << to_string(f);
      EXPECT_EQ(a.positions.raw(), b.m.positions.raw()) << to_string(f);
    }
  }
}

TEST(Provenance, PreserveGeometryEveryFamily) {
  std::size_t faces = 0, edges = 0, removed = 0;
  for (const Family f : all_families()) {
    SCOPED_TRACE(to_string(f));
    for (const SplitRule rule : {SplitRule::lens, SplitRule::shell}) {
      const IndexedMesh in = generate(f);
      const Recorded r = run(in, {.preserve_geometry = true, .split_rule = rule});
      Checked c;
      expect_records(in, r.report, r.m.mesh, r.m.positions, false, &c);
      faces += c.on_face;
      edges += c.on_edge;
      removed += r.report.vertices_removed;
      for (const SurfacePoint& p : r.report.provenance) EXPECT_NE(p.kind, SplitKind::feature);
    }
  }
  EXPECT_GT(edges, 0u);
  EXPECT_GT(removed, 0u) << "pruning is not covered";
}

// planar_random is one region: its splits are inside it (crossings) or on
// its boundary; a larger instance exercises the walk.
TEST(Provenance, PlanarRegionWalk) {
  const IndexedMesh in = generate(Family::planar_random, {.target_faces = 20000});
  const Recorded r = run(in, {.preserve_geometry = true});
  expect_records(in, r.report, r.m.mesh, r.m.positions, false);
}

// Pruning moves indices (unsplit): the records follow, and a record stays
// with its vertex. A split inside a region of a cube-like mesh is located.
TEST(Provenance, PruningRenumbers) {
  std::size_t removed = 0, reordered = 0;
  for (const Family f : all_families()) {
    const IndexedMesh in = generate(f, {.seed = 3});
    const Recorded r = run(in, {.preserve_geometry = true});
    expect_records(in, r.report, r.m.mesh, r.m.positions, false);
    removed += r.report.vertices_removed;
    for (std::size_t i = 1; i < r.report.provenance.size(); ++i)
      reordered += r.report.provenance[i].vertex.idx() < r.report.provenance[i - 1].vertex.idx();
  }
  EXPECT_GT(removed, 0u);
  EXPECT_GT(reordered, 0u) << "no record changed its vertex";
}

// Swap mode: boundary splits on input edges, TetRefine on current edges.
TEST(Provenance, SwapModeEveryFamily) {
  std::size_t tet = 0, boundary = 0;
  for (const Family f : all_families()) {
    SCOPED_TRACE(to_string(f));
    const IndexedMesh in = generate(f);
    const Recorded r = run(in, {});
    expect_records(in, r.report, r.m.mesh, r.m.positions, true);
    for (const SurfacePoint& p : r.report.provenance) {
      if (p.kind == SplitKind::boundary) {
        ++boundary;
        EXPECT_EQ(p.on, SurfacePointOn::input_edge);
      } else {
        ++tet;
        EXPECT_EQ(p.kind, SplitKind::tetrefine);
        EXPECT_EQ(p.on, SurfacePointOn::current_edge);
      }
    }
    // No renumbering in this mode: the records are in vertex order.
    for (std::size_t i = 0; i < r.report.provenance.size(); ++i)
      EXPECT_EQ(r.report.provenance[i].vertex.idx(), in.positions.size() + i);
  }
  EXPECT_GT(tet, 0u);
  EXPECT_GT(boundary, 0u);
}

// Surface-moving swaps: splits on their edges are "feature" records on the
// current edge; the rest is still on the input.
TEST(Provenance, FeatureThresholdAndTolerance) {
  std::size_t feature = 0;  // made on an edge off the input
  for (const Family f : all_families()) {
    SCOPED_TRACE(to_string(f));
    const IndexedMesh in = generate(f);
    for (const MakeDelaunayOptions& opt :
         {MakeDelaunayOptions{.feature_threshold = 0.9},
          MakeDelaunayOptions{.feature_threshold = 0.5},
          MakeDelaunayOptions{.feature_threshold = -0.5}}) {
      const Recorded r = run(in, opt);
      expect_records(in, r.report, r.m.mesh, r.m.positions, true);
      for (const SurfacePoint& p : r.report.provenance) {
        feature += p.kind == SplitKind::feature;
        EXPECT_EQ(p.kind == SplitKind::feature, p.on == SurfacePointOn::current_edge);
      }
    }
  }
  EXPECT_GT(feature, 0u);
}

// With a tolerance, surface-moving swaps beside a flat region: their splits
// are on current edges, those on the region's side of them inside input
// faces (located by the walk); pruning removes vertices that later records
// refer to (scratch slots).
TEST(Provenance, ToleranceBesideAFlatRegion) {
  IndexedMesh plane = generate(Family::planar_random, {.target_faces = 4000});
  IndexedMesh jittered = plane;
  test::jitter_z(jittered, 1e-4, 5);
  for (std::size_t i = 0; i < plane.positions.size(); ++i)
    if (plane.positions[i].x() > 0.5 && plane.positions[i].x() < 1.0)
      plane.positions[i].z() = jittered.positions[i].z();
  const Recorded r = run(plane, {.preserve_geometry = true, .tolerance = 1e-3});
  EXPECT_GT(r.report.surface_swaps, 0u);
  Checked c;
  expect_records(plane, r.report, r.m.mesh, r.m.positions, true, &c);
  EXPECT_GT(c.on_face, 0u);
  EXPECT_GT(c.on_current, 0u);
  EXPECT_GT(r.report.vertices_removed, 0u);
  EXPECT_GT(r.report.provenance_scratch, 0u);
}

class ProvenanceCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(ProvenanceCorpus, PreserveGeometryRecordsLieOnTheInput) {
  const auto shared = test::shared_dir();
  if (!shared || GetParam() == "none") GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  const IndexedMesh in = read_mesh(*shared / "meshes" / GetParam()).mesh;
  const Recorded r = run(in, {.preserve_geometry = true});
  expect_records(in, r.report, r.m.mesh, r.m.positions, false);
  const Recorded feature = run(in, {.feature_threshold = 0.9});
  expect_records(in, feature.report, feature.m.mesh, feature.m.positions, true);
}

INSTANTIATE_TEST_SUITE_P(Corpus, ProvenanceCorpus, ::testing::ValuesIn(test::corpus_names()),
                         test::corpus_param_name);

}  // namespace
}  // namespace delmesh
