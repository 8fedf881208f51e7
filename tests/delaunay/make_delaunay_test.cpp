// make_delaunay on hand-built meshes, one per case of Section 4.2: a planar
// swap, the regular tetrahedron (Figure 2b), the cylinder quad (Figure 1),
// 2-, 3- and 4-exposed swap tets (Figures 4, 6, 7), obtuse boundary angles
// (Definition 4), feature edges (Section 5), limits and bad input. Every run
// goes through run_checked, which asserts the postconditions of any run.

#include "delmesh/delaunay/make_delaunay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

#include "delaunay/delaunay_test_util.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::run_checked;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool has_edge(const HalfedgeMesh& m, std::uint32_t a, std::uint32_t b) {
  return m.find_halfedge(Vertex(a), Vertex(b)).is_valid();
}

std::set<std::array<std::uint32_t, 3>> face_set(const std::vector<Triangle>& tris) {
  std::set<std::array<std::uint32_t, 3>> s;
  for (Triangle t : tris) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // keep orientation
    s.insert(t);
  }
  return s;
}

// Unit normals of the two faces at edge [a, b], dotted.
double dihedral_dot(const IndexedMesh& in, std::uint32_t a, std::uint32_t b) {
  auto m = test::build(in);
  const Halfedge h = m.mesh.find_halfedge(Vertex(a), Vertex(b));
  auto normal = [&](Halfedge g) {
    const Vec3 &x = m.positions[m.mesh.tail(g)], &y = m.positions[m.mesh.tip(g)],
               &z = m.positions[m.mesh.tip(m.mesh.next(g))];
    return Vec3((y - x).cross(z - x).normalized());
  };
  return normal(h).dot(normal(HalfedgeMesh::twin(h)));
}

int initial_sign(const IndexedMesh& in, std::uint32_t a, std::uint32_t b) {
  auto m = test::build(in);
  return test::independent_delaunay_sign(
      m.mesh, m.positions, HalfedgeMesh::edge(m.mesh.find_halfedge(Vertex(a), Vertex(b))));
}

double dist_to_line(const Vec3& x, const Vec3& a, const Vec3& b) {
  return (x - a).cross(b - a).norm() / (b - a).norm();
}

// --- swaps ------------------------------------------------------------------------------

TEST(MakeDelaunay, PlanarNldQuadIsSwappedToTheOtherDiagonal) {
  for (double h : {0.2, 0.5, 0.9}) {
    SCOPED_TRACE(h);
    const IndexedMesh in = test::diamond(h);
    ASSERT_LT(initial_sign(in, 0, 1), 0);
    const auto run = run_checked(in);
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.total(), 0u);
    EXPECT_FALSE(has_edge(run.m.mesh, 0, 1));
    EXPECT_TRUE(has_edge(run.m.mesh, 2, 3));
    // The swap of Section 4.2.2: faces (p, q, u), (q, p, v) become (u, v, q)
    // and (v, u, p), in some rotation, orientation kept.
    EXPECT_EQ(face_set(run.m.mesh.triangles()), face_set({{2, 3, 1}, {3, 2, 0}}));
    EXPECT_DOUBLE_EQ(run.report.area_after, run.report.area_before);  // planar: Theorem 3
  }
}

// diamond(1) is a square: cocircular, a tie, Delaunay as it is. One ulp
// closer (h just below 1) [0, 1] is NLD and must be swapped; one ulp further
// it is LD.
TEST(MakeDelaunay, CocircularDiamondIsATieAndOneUlpDecides) {
  const auto tie = run_checked(test::diamond(1.0));
  EXPECT_EQ(tie.report.swaps, 0u);
  EXPECT_EQ(tie.report.nld_edges_before, 0u);
  const auto inside = run_checked(test::diamond(std::nextafter(1.0, 0.0)));
  EXPECT_EQ(inside.report.nld_edges_before, 1u);
  EXPECT_EQ(inside.report.swaps, 1u);
  EXPECT_TRUE(has_edge(inside.m.mesh, 2, 3));
  const auto outside = run_checked(test::diamond(std::nextafter(1.0, 2.0)));
  EXPECT_EQ(outside.report.swaps, 0u);
  EXPECT_TRUE(has_edge(outside.m.mesh, 0, 1));
}

// Figure 2b: both diagonals of a regular tet's swap tets are LD; nothing to do.
TEST(MakeDelaunay, RegularTetrahedronIsLeftAlone) {
  const IndexedMesh in = test::regular_tetrahedron();
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.swaps, 0u);
  EXPECT_EQ(run.report.refined.total(), 0u);
  EXPECT_EQ(run.report.passes, 0);
  EXPECT_EQ(run.report.nld_edges_before, 0u);
  EXPECT_EQ(run.m.mesh.triangles(), in.triangles);
  EXPECT_EQ(run.m.positions.size(), 4u);
}

// Figure 1: the quad hinged on [u, v] on a cylinder; [u, v] is NLD in the mesh
// and swapping it to [p, q] is a non-planar swap that strictly lowers the area
// (Theorem 3).
TEST(MakeDelaunay, CylinderQuadNldDiagonalIsSwapped) {
  const IndexedMesh in = test::cylinder_quad();
  ASSERT_LT(initial_sign(in, 0, 1), 0) << "fixture: [u, v] should be NLD";
  for (BoundaryMode mode : {BoundaryMode::split, BoundaryMode::keep}) {
    const auto run = run_checked(in, {.boundary = mode});
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.total(), 0u);
    EXPECT_FALSE(has_edge(run.m.mesh, 0, 1));
    EXPECT_TRUE(has_edge(run.m.mesh, 2, 3));
    EXPECT_LT(run.report.area_after, run.report.area_before);
  }
}

// --- TetRefine ---------------------------------------------------------------------------

// Figure 7: the spike's NLD edge is 3-exposed at the valence-three vertex 6.
// The repair splits the three edges at 6 at half the shortest of them.
TEST(MakeDelaunay, SpikeIsRepairedAsThreeExposed) {
  const IndexedMesh in = test::spike();
  {
    auto m = test::build(in);
    const auto c = test::classify_nld_edges(m.mesh, m.positions);
    ASSERT_GE(c.exposed3, 1u) << "fixture: spike should have a 3-exposed NLD edge";
    ASSERT_EQ(c.swappable, 0u);
    ASSERT_EQ(m.mesh.valence(Vertex(6)), 3u);
  }
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_GE(run.report.refined.exposed3, 1u);
  EXPECT_EQ(run.report.refined.exposed4, 0u);
  // Nothing is swappable at first, so the first operation is that repair: the
  // first three new vertices (7, 8, 9) lie on the three edges at vertex 6
  // (to 0, 1 and 2), each at distance s = half the shortest of them.
  const Vec3 w = in.positions[6];
  const double s = 0.5 * std::min({(in.positions[0] - w).norm(), (in.positions[1] - w).norm(),
                                   (in.positions[2] - w).norm()});
  ASSERT_GE(run.m.positions.size(), 10u);
  std::set<int> used;
  for (std::uint32_t i = 7; i <= 9; ++i) {
    const Vec3& x = run.m.positions[Vertex(i)];
    EXPECT_NEAR((x - w).norm(), s, 1e-12) << "vertex " << i;
    for (int nb = 0; nb < 3; ++nb)
      if (dist_to_line(x, w, in.positions[nb]) < 1e-12 && (x - w).dot(in.positions[nb] - w) > 0)
        used.insert(nb);
  }
  EXPECT_EQ(used, (std::set<int>{0, 1, 2}));
}

// Figure 4a / Figure 6: every NLD edge of the thin slab is 2-exposed; the
// repair splits it where the unfolded other diagonal crosses it.
TEST(MakeDelaunay, ThinSlabIsRepairedByTwoExposedSplits) {
  const IndexedMesh in = test::thin_slab();
  struct Candidate {
    Vec3 p, q, u, v;
  };
  std::vector<Candidate> nld;
  {
    auto m = test::build(in);
    const auto c = test::classify_nld_edges(m.mesh, m.positions);
    ASSERT_GE(c.exposed2, 1u) << "fixture: thin_slab should have a 2-exposed NLD edge";
    ASSERT_EQ(c.swappable, 0u);
    ASSERT_EQ(c.exposed3 + c.exposed4, 0u);
    for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
      const Edge e(i);
      if (m.mesh.is_boundary(e) || test::independent_delaunay_sign(m.mesh, m.positions, e) >= 0)
        continue;
      const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
      nld.push_back({m.positions[m.mesh.tail(h)], m.positions[m.mesh.tip(h)],
                     m.positions[m.mesh.tip(m.mesh.next(h))],
                     m.positions[m.mesh.tip(m.mesh.next(t))]});
    }
  }
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_GE(run.report.refined.exposed2, 1u);
  // The first new vertex splits one of the input's NLD edges [p, q] at the
  // point where the unfolded [u, v] crosses it. Unfolding keeps the feet fu,
  // fv of u and v on the line pq and their heights hu, hv over it (on
  // opposite sides), so by the intercept theorem the crossing divides
  // [fu, fv] in the ratio hu : hv.
  const Vec3& x = run.m.positions[Vertex(static_cast<std::uint32_t>(in.positions.size()))];
  bool found = false;
  for (const Candidate& c : nld) {
    const Vec3 d = (c.q - c.p).normalized();
    const Vec3 fu = c.p + (c.u - c.p).dot(d) * d, fv = c.p + (c.v - c.p).dot(d) * d;  // feet
    const double hu = (c.u - fu).norm(), hv = (c.v - fv).norm();
    const Vec3 expected = fu + (hu / (hu + hv)) * (fv - fu);
    if ((x - expected).norm() < 1e-12) found = true;
  }
  EXPECT_TRUE(found) << "first split point " << x.transpose() << " is no crossing point";
}

// Every option set make_delaunay has a mode for; validate_input's rule must
// not depend on any of them.
std::vector<MakeDelaunayOptions> every_mode() {
  return {{},
          {.boundary = BoundaryMode::keep},
          {.preserve_geometry = true},
          {.preserve_geometry = true, .boundary = BoundaryMode::keep},
          {.feature_threshold = 0.5},
          {.feature_threshold = 0.5, .boundary = BoundaryMode::keep}};
}

// A collinear face is refused in every mode, whether the edge facing its
// straight angle could be swapped (the diamond), is 2-exposed (the slab), is
// a boundary edge (the single flat triangle), or every face is collinear
// (the strip): naming the face, before the mesh is modified.
TEST(MakeDelaunay, ZeroAreaFacesAreRefusedInEveryMode) {
  IndexedMesh slab = test::thin_slab();
  slab.positions[6] = Vec3(3, 0, 0);
  ASSERT_TRUE(collinear(slab.positions[1], slab.positions[2], slab.positions[6]));
  const IndexedMesh diamond{{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.25, 0, 0), Vec3(0, -1, 0)},
                            {{0, 1, 2}, {1, 0, 3}}};
  const IndexedMesh flat{{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0)}, {{0, 1, 2}}};
  IndexedMesh coincident = test::diamond(0.5);
  coincident.positions[2] = coincident.positions[0];
  for (const IndexedMesh& in : {slab, diamond, flat, coincident, test::collinear_strip(50)}) {
    for (const MakeDelaunayOptions& opt : every_mode()) {
      auto m = test::build(in);
      try {
        (void)make_delaunay(m.mesh, m.positions, opt);
        ADD_FAILURE() << "expected InputError";
      } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("is degenerate (zero area)"), std::string::npos) << msg;
        EXPECT_NE(msg.find("counting from 0"), std::string::npos) << msg;
      }
      EXPECT_EQ(m.mesh.triangles(), in.triangles);
      EXPECT_EQ(m.positions.raw(), in.positions);
    }
  }
}

// The same shapes a few ulps off the line have positive area: accepted in
// every mode (the run's outcome aside; the budget keeps needles short).
TEST(MakeDelaunay, NearlyCollinearFacesAreAcceptedInEveryMode) {
  const double ulp = std::nextafter(0.0, 1.0) * 0x1p60;  // about 1e-306, exact
  for (double lift : {1e-9, 4 * std::numeric_limits<double>::epsilon(), ulp}) {
    const IndexedMesh in = test::collinear_strip(20, lift);
    for (MakeDelaunayOptions opt : every_mode()) {
      opt.max_operations = 2000;
      auto m = test::build(in);
      EXPECT_NO_THROW((void)make_delaunay(m.mesh, m.positions, opt)) << "lift " << lift;
    }
  }
}

// The whole mesh is the swap tet (4-exposed): repaired once like a 3-exposed
// one (Section 4.2.4), then the mesh is no tetrahedron any more.
TEST(MakeDelaunay, FlatTetrahedronIsFourExposed) {
  const IndexedMesh in = test::flat_tetrahedron();
  {
    auto m = test::build(in);
    ASSERT_GE(test::classify_nld_edges(m.mesh, m.positions).exposed4, 1u);
  }
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.refined.exposed4, 1u);
  // The first three new vertices are equidistant from one input vertex w, on
  // its three edges, at half the shortest of them.
  ASSERT_GE(run.m.positions.size(), 7u);
  bool found = false;
  for (int w = 0; w < 4 && !found; ++w) {
    const Vec3& c = in.positions[w];
    double shortest = kInf;
    for (int o = 0; o < 4; ++o)
      if (o != w) shortest = std::min(shortest, (in.positions[o] - c).norm());
    int ok = 0;
    for (std::uint32_t i = 4; i <= 6; ++i) {
      const Vec3& x = run.m.positions[Vertex(i)];
      bool on_edge = false;
      for (int o = 0; o < 4; ++o)
        if (o != w && dist_to_line(x, c, in.positions[o]) < 1e-12 &&
            (x - c).dot(in.positions[o] - c) > 0)
          on_edge = true;
      ok += on_edge && std::abs((x - c).norm() - 0.5 * shortest) < 1e-12;
    }
    found = ok == 3;
  }
  EXPECT_TRUE(found);
}

// --- boundary ------------------------------------------------------------------------------

// Definition 4 with an isosceles triangle: the bisector foot is the midpoint,
// where both halves meet [0, 1] at exactly right angles (ties), and their
// interior edge [x, 2] sees two acute base angles: one split suffices.
// (For a non-isosceles triangle the two angles at x sum to pi without being
// equal, so one of them is obtuse and a second split is always needed; the
// isosceles triangle is the only case done in exactly one split.)
TEST(MakeDelaunay, ObtuseIsoscelesBoundaryTriangleNeedsExactlyOneSplitAtTheMidpoint) {
  const auto run = run_checked(test::obtuse_isosceles_triangle());
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.refined.boundary, 1u);
  EXPECT_EQ(run.report.refined.total(), 1u);
  EXPECT_EQ(run.report.swaps, 0u);
  ASSERT_EQ(run.m.positions.size(), 4u);
  EXPECT_NEAR((run.m.positions[Vertex(3)] - Vec3(0, 0, 0)).norm(), 0.0, 1e-15);
}

// Definition 4, the paper's rule: an obtuse boundary edge whose neighbouring
// sides are interior is split at the foot of the bisector. Here c = vertex 2
// is interior (a fan of acute angles above it), so [0, 1] is the only obtuse
// boundary edge and one split there finishes the job.
TEST(MakeDelaunay, ObtuseBoundaryEdgeIsSplitAtTheFootOfTheBisector) {
  IndexedMesh in;
  const Vec3 a(0, 0, 0), b(4, 0, 0), c(1.5, 0.5, 0);
  in.positions = {a, b, c};
  for (double deg : {30.0, 90.0, 150.0}) {
    const double t = deg * std::numbers::pi / 180;
    in.positions.push_back(c + 3.0 * Vec3(std::cos(t), std::sin(t), 0));
  }
  in.triangles = {{2, 0, 1}, {2, 1, 3}, {2, 3, 4}, {2, 4, 5}, {2, 5, 0}};
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.refined.boundary, 1u);
  EXPECT_EQ(run.report.refined.total(), 1u);
  ASSERT_EQ(run.m.positions.size(), 7u);
  const Vec3& x = run.m.positions[Vertex(6)];
  EXPECT_LT(dist_to_line(x, a, b), 1e-15);
  // Angle bisector theorem: |a x| : |x b| = |a c| : |b c|.
  EXPECT_NEAR((x - a).norm() / (x - b).norm(), (a - c).norm() / (b - c).norm(), 1e-12);
}

// An obtuse ear (a triangle whose three sides are all boundary edges): the
// bisector would leave a new obtuse angle at the split point facing a
// boundary side, and repeating that zig-zags into the sharper corner without
// end (the angles follow a' = pi - A - a/2, whose fixed point 2 (pi - A) / 3
// exceeds pi / 2 when A < pi / 4). delmesh splits an ear at the foot of the
// perpendicular from the obtuse corner, the only point that leaves every new
// boundary angle non-obtuse.
TEST(MakeDelaunay, ObtuseEarIsSplitAtTheFootOfThePerpendicular) {
  const IndexedMesh in = test::obtuse_triangle();  // (0,0,0), (4,0,0), (1.5,0.5,0)
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  ASSERT_GE(run.m.positions.size(), 4u);
  // The foot of the perpendicular from (1.5, 0.5) onto the x axis is exact.
  EXPECT_EQ(run.m.positions[Vertex(3)], Vec3(1.5, 0, 0));
  EXPECT_EQ(run.report.refined.boundary, 1u);
}

// Regression tests for the bisector cascade into a sharp corner (see
// ObtuseEarIsSplitAtTheFootOfThePerpendicular): with the paper's bisector,
// these took 327 splits down to one ulp, and thousands of splits ending in
// coincident vertices.
double shortest_edge(const HalfedgeMesh& m, const Positions& pos) {
  double s = kInf;
  for (std::uint32_t e = 0; e < m.num_edges(); ++e) s = std::min(s, edge_length(m, pos, Edge(e)));
  return s;
}

TEST(MakeDelaunay, BoundarySplitsOfAnObtuseEarStayAboveTheRoundingScale) {
  // obtuse_triangle: (0,0,0), (4,0,0), (1.5,0.5,0); the corner at (4,0,0) is
  // 11.3 degrees. Shortest input edge: |0 2| = 1.58.
  const IndexedMesh in = test::obtuse_triangle();
  const auto run = run_checked(in);
  ASSERT_TRUE(run.report.converged());
  EXPECT_GE(shortest_edge(run.m.mesh, run.m.positions), 1e-9)
      << run.report.refined.boundary << " boundary splits cascaded into the corner at (4, 0, 0)";
}

TEST(MakeDelaunay, BoundarySplitsOfAnObtuseEarAtTheOriginTerminate) {
  // The mirror image: the cascade runs into the corner at the origin, where
  // the rounding scale is subnormal. After about 3500 splits the new vertices
  // coincide with each other exactly (faces with coincident vertices, which
  // make_delaunay rejects as input), and splitting goes on until the
  // operation bound; with the default bound (10^6) that takes hours, since
  // the valence at the corner grows with every split. Bounded here.
  const IndexedMesh in{{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(2.5, 0.5, 0)}, {{0, 1, 2}}};
  const auto run = run_checked(in, {.max_operations = 20000});
  EXPECT_TRUE(run.report.converged()) << to_string(run.report.status) << " after "
                                      << run.report.refined.boundary << " boundary splits";
  EXPECT_GE(shortest_edge(run.m.mesh, run.m.positions), 1e-9);
}

TEST(MakeDelaunay, BoundaryKeepLeavesObtuseBoundaryAlone) {
  const IndexedMesh in = test::obtuse_triangle();
  const auto run = run_checked(in, {.boundary = BoundaryMode::keep});
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.swaps, 0u);
  EXPECT_EQ(run.report.refined.total(), 0u);
  EXPECT_EQ(run.m.mesh.triangles(), in.triangles);
  EXPECT_EQ(run.report.nld_edges_before, 0u);
  const CheckReport check = check_delaunay(run.m.mesh, run.m.positions, BoundaryMode::keep);
  EXPECT_EQ(check.obtuse_boundary_edges, 1u);  // counted, not failing
  EXPECT_TRUE(check.is_delaunay);
}

// --- features (Section 5) ----------------------------------------------------------------------

TEST(MakeDelaunay, FeatureThresholdSplitsFoldedNldEdgeInsteadOfSwapping) {
  const IndexedMesh in = test::folded_diamond(0.5, 0.3);
  ASSERT_LT(initial_sign(in, 0, 1), 0);
  const double dot = dihedral_dot(in, 0, 1);
  ASSERT_NEAR(dot, (0.25 - 0.09) / (0.25 + 0.09), 1e-12);  // about 0.47 < 0.9
  // Threshold 0.9: a feature; split at the unfolded crossing (the midpoint,
  // by symmetry), surface unchanged.
  {
    const auto run = run_checked(in, {.feature_threshold = 0.9});
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.swaps, 0u);
    EXPECT_GE(run.report.refined.feature, 1u);
    EXPECT_FALSE(has_edge(run.m.mesh, 2, 3));
    ASSERT_GE(run.m.positions.size(), 5u);
    EXPECT_LT((run.m.positions[Vertex(4)] - Vec3(0, 0, 0)).norm(), 1e-15);
    EXPECT_NEAR(run.report.area_after, run.report.area_before, 1e-15);
  }
  // Asymmetric: u moved by 0.3 along the edge. Unfolded, u' = (0.3, r) and
  // v' = (0, -r) with equal heights r; split on [p, q] inside the lens of
  // Figure 6 (both halves locally Delaunay); the four boundary edges cannot
  // all stay non-obtuse with one point, so a boundary split may follow.
  {
    const IndexedMesh skew{{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.3, 0.5, 0.3), Vec3(0, -0.5, 0.3)},
                           {{0, 1, 2}, {1, 0, 3}}};
    ASSERT_LT(initial_sign(skew, 0, 1), 0);
    ASSERT_LT(dihedral_dot(skew, 0, 1), 0.9);
    const auto run = run_checked(skew, {.feature_threshold = 0.9});
    EXPECT_EQ(run.report.swaps, 0u);
    EXPECT_GE(run.report.refined.feature, 1u);
    ASSERT_GE(run.m.positions.size(), 5u);
    EXPECT_TRUE(run.report.converged());
    test::expect_surface_preserved(skew, run.m.mesh, run.m.positions);
  }
  // Threshold -inf (default): swapped.
  {
    const auto run = run_checked(in, {.feature_threshold = -kInf});
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.total(), 0u);
    EXPECT_TRUE(has_edge(run.m.mesh, 2, 3));
    EXPECT_LT(run.report.area_after, run.report.area_before);
  }
  // Threshold below the dot product: not a feature, swapped.
  {
    const auto run = run_checked(in, {.feature_threshold = 0.4});
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.feature, 0u);
  }
  // Threshold 1.5: never swap unless planar.
  {
    const auto run = run_checked(in, {.feature_threshold = 1.5});
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.swaps, 0u);
    EXPECT_GE(run.report.refined.feature, 1u);
  }
}

TEST(MakeDelaunay, ThresholdAboveOneStillSwapsExactlyPlanarQuads) {
  // In z = 0.
  {
    const auto run = run_checked(test::diamond(0.5), {.feature_threshold = 1.5});
    EXPECT_TRUE(run.report.converged());
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.total(), 0u);
  }
  // In the tilted plane spanned by (1, 1, 0) and (0, 1, 1): exactly coplanar
  // integer points, [0, 1] NLD ((u - p) . (q - p) < 0 at both apices).
  const IndexedMesh tilted{{Vec3(-4, -4, 0), Vec3(4, 4, 0), Vec3(0, 2, 2), Vec3(0, -2, -2)},
                           {{0, 1, 2}, {1, 0, 3}}};
  ASSERT_LT(initial_sign(tilted, 0, 1), 0);
  {
    const auto run = run_checked(tilted, {.feature_threshold = 1.5});
    EXPECT_EQ(run.report.swaps, 1u);
    EXPECT_EQ(run.report.refined.total(), 0u);
  }
  // One ulp out of that plane the quad is no longer planar: not swapped but
  // split (the first pass has no swap), and the surface stays where it was.
  // (Later swaps inside one of the two input faces are planar and allowed.)
  IndexedMesh bent = tilted;
  bent.positions[3].z() = std::nextafter(-2.0, 0.0);
  ASSERT_LT(initial_sign(bent, 0, 1), 0);
  {
    const auto run = run_checked(bent, {.feature_threshold = 1.5});
    ASSERT_FALSE(run.passes.empty());
    EXPECT_EQ(run.passes[0].swaps, 0u);
    EXPECT_GE(run.report.refined.feature, 1u);
    EXPECT_FALSE(has_edge(run.m.mesh, 2, 3));
    test::expect_surface_preserved(bent, run.m.mesh, run.m.positions);
  }
}

// --- limits ------------------------------------------------------------------------------------

// A planar sweep triangulation needs hundreds of swaps; one operation cannot
// make it Delaunay, and the report must say so.
TEST(MakeDelaunay, MaxOperationsStopsHonestly) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(unit(rng), unit(rng), 0.0);
  const IndexedMesh in = test::sweep_triangulation(pts);
  for (std::size_t ops : {1u, 2u, 10u}) {
    SCOPED_TRACE(ops);
    test::CheckedRun run;
    EXPECT_NO_THROW(run = run_checked(in, {.boundary = BoundaryMode::keep, .max_operations = ops}));
    EXPECT_EQ(run.report.status, MakeDelaunayStatus::max_operations_reached);
    EXPECT_FALSE(run.report.converged());
    EXPECT_GT(run.report.nld_edges_remaining, 0u);
    EXPECT_EQ(run.report.swaps + run.report.refined.total(), ops);  // swaps only in the plane
  }
}

TEST(MakeDelaunay, MaxPassesStopsHonestly) {
  // The thin slab takes several passes: 2-exposed splits make new NLD edges.
  const auto full = run_checked(test::thin_slab());
  ASSERT_TRUE(full.report.converged());
  ASSERT_GT(full.report.passes, 1);
  const auto run = run_checked(test::thin_slab(), {.max_passes = 1});
  EXPECT_EQ(run.report.passes, 1);
  EXPECT_GT(run.report.nld_edges_remaining, 0u);
  EXPECT_EQ(run.report.status, MakeDelaunayStatus::max_passes_reached);
  // No pass at all: the mesh is returned untouched, not converged.
  const IndexedMesh in = test::thin_slab();
  const auto none = run_checked(in, {.max_passes = 0});
  EXPECT_EQ(none.report.passes, 0);
  EXPECT_EQ(none.report.status, MakeDelaunayStatus::max_passes_reached);
  EXPECT_EQ(none.m.mesh.triangles(), in.triangles);
  // An input that needs nothing converges even with no passes allowed.
  EXPECT_TRUE(run_checked(test::regular_tetrahedron(), {.max_passes = 0}).report.converged());
}

// A converged output is a fixed point: a second run does nothing.
TEST(MakeDelaunay, SecondRunOnConvergedOutputDoesNothing) {
  for (const IndexedMesh& in :
       {test::spike(), test::thin_slab(), test::flat_tetrahedron(), test::obtuse_triangle(),
        test::cylinder_quad(), test::diamond(0.3)}) {
    const auto first = run_checked(in);
    ASSERT_TRUE(first.report.converged());
    const IndexedMesh out{first.m.positions.raw(), first.m.mesh.triangles()};
    const auto second = run_checked(out);
    EXPECT_EQ(second.report.nld_edges_before, 0u);
    EXPECT_EQ(second.report.swaps, 0u);
    EXPECT_EQ(second.report.refined.total(), 0u);
    EXPECT_EQ(second.m.mesh.triangles(), out.triangles);
  }
}

TEST(MakeDelaunay, IsolatedVerticesAreKeptUntouched) {
  IndexedMesh in = test::diamond(0.5);
  in.positions.emplace_back(7, 7, 7);  // vertex 4, used by no face
  const auto run = run_checked(in);
  EXPECT_TRUE(run.report.converged());
  EXPECT_EQ(run.report.input.isolated_vertices, 1u);
  EXPECT_EQ(run.report.output.isolated_vertices, 1u);
  EXPECT_TRUE(run.m.mesh.is_isolated(Vertex(4)));
}

TEST(MakeDelaunay, StatusNames) {
  EXPECT_STREQ(to_string(MakeDelaunayStatus::converged), "converged");
  EXPECT_STREQ(to_string(MakeDelaunayStatus::max_passes_reached), "max_passes_reached");
  EXPECT_STREQ(to_string(MakeDelaunayStatus::max_operations_reached), "max_operations_reached");
}

// --- bad input -----------------------------------------------------------------------------------

TEST(MakeDelaunay, RejectsCoincidentVertexFaceWithInputError) {
  // Face (0, 1, 2) with vertices 0 and 1 at the same position.
  const IndexedMesh in{{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0)},
                       {{0, 1, 2}, {1, 0, 3}}};
  for (BoundaryMode mode : {BoundaryMode::split, BoundaryMode::keep}) {
    auto m = test::build(in);
    EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, {.boundary = mode}), InputError);
    // Rejected before anything changed.
    EXPECT_EQ(m.mesh.triangles(), in.triangles);
    EXPECT_EQ(m.positions.raw(), in.positions);
  }
}

TEST(MakeDelaunay, RejectsOtherUnrepairableInputWithInputError) {
  // Non-finite coordinates and a position count that does not match.
  for (double bad : {kInf, std::numeric_limits<double>::quiet_NaN()}) {
    IndexedMesh in = test::diamond(0.5);
    in.positions[2].y() = bad;
    auto m = test::build(in);
    EXPECT_THROW((void)make_delaunay(m.mesh, m.positions), InputError);
  }
  auto m = test::build(test::diamond(0.5));
  m.positions.push_back(Vec3(0, 0, 0));
  EXPECT_THROW((void)make_delaunay(m.mesh, m.positions), InputError);
}

// --- mutation suite (geometry-central style) ---------------------------------------------------

// Every fixture under every option set: run, then validate (inside
// run_checked). Feature thresholds above 1 may not terminate (Section 5), so
// the operation count is bounded; the postconditions hold regardless.
TEST(MakeDelaunay, MutationSuiteKeepsEveryFixtureValid) {
  const std::vector<IndexedMesh> suite = {test::diamond(0.5),
                                          test::fan(7),
                                          test::regular_tetrahedron(),
                                          test::spike(),
                                          test::thin_slab(),
                                          test::obtuse_triangle(),
                                          test::flat_tetrahedron(),
                                          test::cylinder_quad(),
                                          test::folded_diamond(0.5, 0.3),
                                          test::obtuse_isosceles_triangle(),
                                          test::diamond(1.0)};
  for (std::size_t i = 0; i < suite.size(); ++i)
    for (BoundaryMode mode : {BoundaryMode::split, BoundaryMode::keep})
      for (double threshold : {-kInf, 0.0, 0.9, 1.5}) {
        SCOPED_TRACE("fixture " + std::to_string(i) + " threshold " + std::to_string(threshold) +
                     (mode == BoundaryMode::keep ? " keep" : " split"));
        const auto run = run_checked(
            suite[i], {.feature_threshold = threshold, .boundary = mode, .max_operations = 20000});
        if (threshold == -kInf) {
          EXPECT_TRUE(run.report.converged());
        }
      }
}

// Every mode checks the position count before it changes anything.
TEST(MakeDelaunay, PositionCountThrowsInEveryMode) {
  for (const MakeDelaunayOptions& options :
       {MakeDelaunayOptions{}, MakeDelaunayOptions{.preserve_geometry = true},
        MakeDelaunayOptions{.feature_threshold = 0.9}}) {
    test::expect_position_count_errors(test::diamond(0.5), [&](HalfedgeMesh& m, Positions& p) {
      (void)make_delaunay(m, p, options);
    });
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// progress_area = false: the same output and the same reports, bit for bit,
// except the swap mode's area, which is NaN.
TEST(MakeDelaunay, ProgressWithoutTheAreaChangesNothingElse) {
  for (const bool preserve : {false, true}) {
    const IndexedMesh in = generate(Family::torus_knot, {.seed = 3, .target_faces = 20000});
    std::vector<PassProgress> with, without;
    std::vector<Vec3> out[2];
    for (const bool area : {true, false}) {
      test::MeshWithPositions m = test::build(in);
      MakeDelaunayOptions o{.preserve_geometry = preserve};
      o.progress_area = area;
      auto& log = area ? with : without;
      o.on_pass = [&log](const PassProgress& p) {
        if (p.done) log.push_back(p);
      };
      const MakeDelaunayReport r = make_delaunay(m.mesh, m.positions, o);
      EXPECT_TRUE(r.converged());
      out[area] = m.positions.raw();
    }
    EXPECT_EQ(out[0], out[1]);
    ASSERT_EQ(with.size(), without.size());
    for (std::size_t i = 0; i < with.size(); ++i) {
      EXPECT_EQ(with[i].swaps, without[i].swaps);
      EXPECT_EQ(with[i].vertices, without[i].vertices);
      EXPECT_TRUE(std::isfinite(with[i].area));
      if (!preserve) {
        EXPECT_TRUE(std::isnan(without[i].area));
      }
    }
  }
}

}  // namespace
}  // namespace delmesh
