// repair(): meshes damaged on purpose come back valid, with the same surface,
// and the report names exactly the damage; intact meshes come back as they
// are. The surface is compared as the set of faces by their corners'
// positions (orientation and vertex numbers aside), or by the area and the
// Hausdorff distance where faces are split.

#include "delmesh/repair/repair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/validate.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/stats/distance.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

using Corners = std::array<std::array<double, 3>, 3>;

// A face as its three corners' positions, in a canonical order.
Corners corners(const IndexedMesh& m, const Triangle& t) {
  Corners c;
  for (int k = 0; k < 3; ++k) c[k] = {m.positions[t[k]].x(), m.positions[t[k]].y(), m.positions[t[k]].z()};
  std::sort(c.begin(), c.end());
  return c;
}

std::multiset<Corners> face_set(const IndexedMesh& m) {
  std::multiset<Corners> s;
  for (const Triangle& t : m.triangles) s.insert(corners(m, t));
  return s;
}

double area(const IndexedMesh& m) {
  double a = 0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
  return a;
}

// What every repair promises: a mesh from_triangles takes (manifold,
// consistently oriented) and validate() passes, no zero-area face, origins of
// the right size naming input elements, input vertices and copies at their
// origin's exact coordinates.
void expect_valid(const IndexedMesh& in, const RepairResult& r, std::size_t input_faces) {
  const IndexedMesh& out = r.mesh;
  ASSERT_EQ(r.report.vertex_origin.size(), out.positions.size());
  ASSERT_EQ(r.report.face_origin.size(), out.triangles.size());
  for (std::size_t v = 0; v < out.positions.size(); ++v) {
    ASSERT_LT(r.report.vertex_origin[v], in.positions.size());
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(out.positions[v][k]),
                std::bit_cast<std::uint64_t>(in.positions[r.report.vertex_origin[v]][k]));
  }
  for (const std::uint32_t f : r.report.face_origin) EXPECT_LT(f, input_faces);
  for (const Triangle& t : out.triangles) {
    for (const std::uint32_t v : t) ASSERT_LT(v, out.positions.size());
    EXPECT_FALSE(collinear(out.positions[t[0]], out.positions[t[1]], out.positions[t[2]]));
  }
  HalfedgeMesh m;
  ASSERT_NO_THROW(m = HalfedgeMesh::from_triangles(out.positions.size(), out.triangles));
  const ValidationReport v = validate(m);
  EXPECT_TRUE(v.ok()) << v.to_string();
}

IndexedMesh family(Family f, std::uint64_t seed = 3) { return generate(f, {.seed = seed}); }

constexpr Family kFamilies[] = {Family::torus_knot, Family::noisy_sphere, Family::thin_slab,
                                Family::cylinder,   Family::planar_random, Family::tetrahedron,
                                Family::hemisphere, Family::bumpy_torus};

TEST(Repair, IntactMeshesComeBackUnchanged) {
  for (const Family f : kFamilies) {
    const IndexedMesh in = family(f);
    const RepairResult r = repair(in);
    SCOPED_TRACE(to_string(f));
    EXPECT_FALSE(r.report.changed());
    EXPECT_EQ(r.mesh.triangles, in.triangles);
    EXPECT_EQ(r.mesh.positions, in.positions);
    EXPECT_EQ(r.report.components, 1u);
    expect_valid(in, r, in.triangles.size());
  }
}

TEST(Repair, FlippedFacesAreReversedBackAndClosedSurfacesFaceOutward) {
  std::mt19937_64 rng(11);
  for (const Family f : {Family::noisy_sphere, Family::torus_knot, Family::bumpy_torus}) {
    const IndexedMesh good = family(f);
    ASSERT_EQ(volume_sign(good.positions, good.triangles), Sign::positive) << to_string(f);
    for (const double share : {0.1, 0.7, 1.0}) {
      IndexedMesh bad = good;
      std::vector<std::uint32_t> flipped;
      for (std::uint32_t t = 0; t < bad.triangles.size(); ++t)
        if (std::uniform_real_distribution<>(0, 1)(rng) < share) {
          std::swap(bad.triangles[t][1], bad.triangles[t][2]);
          flipped.push_back(t);
        }
      const RepairResult r = repair(bad);
      SCOPED_TRACE(std::string(to_string(f)) + " " + std::to_string(share));
      expect_valid(bad, r, bad.triangles.size());
      // Outward wins over the majority: the good mesh exactly.
      EXPECT_EQ(r.mesh.triangles, good.triangles);
      EXPECT_EQ(r.report.flipped_faces, flipped);
      EXPECT_EQ(r.report.closed_components, 1u);
    }
  }
}

TEST(Repair, OpenSurfacesKeepTheOrientationMostFacesHave) {
  std::mt19937_64 rng(5);
  const IndexedMesh good = family(Family::cylinder);
  IndexedMesh bad = good;
  std::size_t flipped = 0;
  for (Triangle& t : bad.triangles)
    if (std::uniform_real_distribution<>(0, 1)(rng) < 0.3) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  const RepairResult r = repair(bad);
  expect_valid(bad, r, bad.triangles.size());
  EXPECT_EQ(r.mesh.triangles, good.triangles);
  EXPECT_EQ(r.report.flipped_faces.size(), flipped);
  EXPECT_EQ(r.report.closed_components, 0u);
}

TEST(Repair, DuplicateFacesAndRepeatedVerticesAreDropped) {
  const IndexedMesh good = family(Family::noisy_sphere);
  IndexedMesh bad = good;
  const std::uint32_t n = static_cast<std::uint32_t>(good.triangles.size());
  std::vector<std::uint32_t> duplicates, repeated;
  for (std::uint32_t k = 0; k < 12; ++k) {
    Triangle t = good.triangles[(7 * k) % n];
    if (k % 3 == 1) t = {t[1], t[2], t[0]};  // the same face, another start
    if (k % 3 == 2) t = {t[0], t[2], t[1]};  // and reversed
    duplicates.push_back(static_cast<std::uint32_t>(bad.triangles.size()));
    bad.triangles.push_back(t);
    const Triangle u = good.triangles[(5 * k + 1) % n];
    repeated.push_back(static_cast<std::uint32_t>(bad.triangles.size()));
    bad.triangles.push_back({u[0], u[1], u[0]});
  }
  const RepairResult r = repair(bad);
  expect_valid(bad, r, bad.triangles.size());
  EXPECT_EQ(r.mesh.triangles, good.triangles);
  EXPECT_EQ(r.report.duplicate_faces, duplicates);
  EXPECT_EQ(r.report.repeated_vertex_faces, repeated);
}

TEST(Repair, PinchedVerticesAreSplitOnePerFan) {
  // Two spheres touching at one vertex, which both use.
  const IndexedMesh a = family(Family::noisy_sphere, 1);
  IndexedMesh b = family(Family::noisy_sphere, 2);
  const std::uint32_t va = 0, vb = 5;
  const Vec3 shift = a.positions[va] - b.positions[vb];
  IndexedMesh bad = a;
  const auto offset = static_cast<std::uint32_t>(a.positions.size());
  for (const Vec3& p : b.positions) bad.positions.push_back(p + shift);
  bad.positions[offset + vb] = a.positions[va];  // exactly the same point
  for (Triangle t : b.triangles) {
    for (std::uint32_t& v : t) v = v == vb ? va : v + offset;
    bad.triangles.push_back(t);
  }
  // The copy of b's vertex is unused: no welding needed to see the pinch.
  const RepairResult r = repair(bad, {}, {}, {.weld_tolerance = -1});
  expect_valid(bad, r, bad.triangles.size());
  EXPECT_EQ(r.report.split_vertices, std::vector<std::uint32_t>{va});
  EXPECT_EQ(r.report.components, 2u);
  EXPECT_EQ(r.report.closed_components, 2u);
  EXPECT_EQ(face_set(r.mesh), face_set(bad));
  EXPECT_EQ(r.mesh.positions.size(), bad.positions.size() + 1);
  EXPECT_EQ(r.report.vertex_origin.back(), va);
}

TEST(Repair, AWeldThatWouldOnlyPinchIsUndone) {
  // The same two spheres, touching at coincident but distinct vertices (as
  // in beetle.off): welding them would make a pinch, which is split again
  // into the input's own two vertices. Nothing changes.
  const IndexedMesh a = family(Family::noisy_sphere, 1);
  const IndexedMesh b = family(Family::noisy_sphere, 2);
  const Vec3 shift = a.positions[0] - b.positions[5];
  IndexedMesh m = a;
  const auto offset = static_cast<std::uint32_t>(a.positions.size());
  for (const Vec3& p : b.positions) m.positions.push_back(p + shift);
  m.positions[offset + 5] = a.positions[0];
  for (Triangle t : b.triangles) {
    for (std::uint32_t& v : t) v += offset;
    m.triangles.push_back(t);
  }
  const RepairResult r = repair(m);
  expect_valid(m, r, m.triangles.size());
  EXPECT_FALSE(r.report.changed());
  EXPECT_EQ(r.mesh.triangles, m.triangles);
  EXPECT_EQ(r.mesh.positions.size(), m.positions.size());
}

TEST(Repair, EdgesWithMoreThanTwoFacesAreSplitApart) {
  const IndexedMesh good = family(Family::noisy_sphere);
  IndexedMesh bad = good;
  // A fin on edge [a, b] of face 0, to a new apex.
  const Triangle t0 = good.triangles[0];
  bad.positions.push_back(2.0 * (good.positions[t0[0]] + good.positions[t0[1]]));
  const auto apex = static_cast<std::uint32_t>(bad.positions.size() - 1);
  bad.triangles.push_back({t0[0], t0[1], apex});
  const RepairResult r = repair(bad);
  expect_valid(bad, r, bad.triangles.size());
  ASSERT_EQ(r.report.nonmanifold_edges.size(), 1u);
  EXPECT_EQ(r.report.nonmanifold_edges[0],
            (std::array<std::uint32_t, 2>{std::min(t0[0], t0[1]), std::max(t0[0], t0[1])}));
  EXPECT_EQ(r.report.detached_faces, std::vector<std::uint32_t>{static_cast<std::uint32_t>(good.triangles.size())});
  EXPECT_EQ(face_set(r.mesh), face_set(bad));
}

TEST(Repair, UnweldedCopiesAreWeldedExactlyOrWithinTheTolerance) {
  const IndexedMesh good = family(Family::torus_knot);
  // The second half of the faces on their own copies of their vertices.
  IndexedMesh bad = good;
  std::vector<std::uint32_t> copy(good.positions.size(), 0xffffffffu);
  for (std::size_t t = good.triangles.size() / 2; t < good.triangles.size(); ++t)
    for (std::uint32_t& v : bad.triangles[t]) {
      if (copy[v] == 0xffffffffu) {
        copy[v] = static_cast<std::uint32_t>(bad.positions.size());
        bad.positions.push_back(good.positions[v]);
      }
      v = copy[v];
    }
  const RepairResult r = repair(bad);
  expect_valid(bad, r, bad.triangles.size());
  // Closed again (a vertex only the copied half used stays a copy).
  EXPECT_EQ(face_set(r.mesh), face_set(good));
  EXPECT_EQ(r.report.closed_components, 1u);
  EXPECT_FALSE(r.report.welded.empty());
  for (const auto& [v, into] : r.report.welded) {
    EXPECT_LT(into, v);
    EXPECT_EQ(bad.positions[v], bad.positions[into]);
  }
  // Moved by a hair: only a tolerance welds them, and without one the two
  // halves are two open pieces, still valid.
  IndexedMesh jittered = bad;
  for (std::size_t v = good.positions.size(); v < jittered.positions.size(); ++v)
    jittered.positions[v] += Vec3(1e-9, -1e-9, 1e-9);
  const RepairResult near = repair(jittered, {}, {}, {.weld_tolerance = 1e-6});
  expect_valid(jittered, near, jittered.triangles.size());
  EXPECT_EQ(near.report.welded, r.report.welded);
  EXPECT_EQ(near.report.closed_components, 1u);
  const RepairResult apart = repair(jittered);
  expect_valid(jittered, apart, jittered.triangles.size());
  EXPECT_TRUE(apart.report.welded.empty());
  EXPECT_EQ(apart.mesh.triangles, jittered.triangles);
  EXPECT_EQ(apart.report.closed_components, 0u);
}

// The tolerance is relative to the diagonal, so the same welds at every
// scale: at 1e154 the diagonal overflowed and at 1e-300 the squared radius
// underflowed, and nothing welded.
TEST(Repair, WeldingWithinTheToleranceIsTheSameAtEveryScale) {
  for (const double s : {1.0, 1e150, 1e154, 1e300, 1e-160, 1e-300, 1e-310}) {
    SCOPED_TRACE(s);
    IndexedMesh m;  // a tetrahedron whose corner 0 has a copy 1.001 away along x
    m.positions = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}, {1.001 * s, 0, 0}};
    m.triangles = {{0, 2, 1}, {0, 4, 3}, {0, 3, 2}, {1, 2, 3}};
    const RepairResult r = repair(m, {}, {}, {.weld_tolerance = 0.01});
    ASSERT_EQ(r.report.welded.size(), 1u);
    EXPECT_EQ(r.report.welded[0], (std::array<std::uint32_t, 2>{4, 1}));
    EXPECT_EQ(r.report.closed_components, 1u);
    // A tolerance below the gap welds nothing, at every scale too.
    EXPECT_TRUE(repair(m, {}, {}, {.weld_tolerance = 1e-4}).report.welded.empty());
  }
}

// An n x n grid of unit squares at integer coordinates (exact midpoints).
IndexedMesh integer_grid(int n) {
  IndexedMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(i, j, 0.25 * ((i * j) % 3));
  const auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TEST(Repair, ZeroAreaFacesGoWithoutChangingTheSurface) {
  const IndexedMesh good = integer_grid(6);
  IndexedMesh bad = good;
  // T-junctions: face (a, b, c) split at the midpoint m of [a, b], and the
  // degenerate face (m, a, b) closing the gap to the face beyond [a, b].
  std::vector<std::uint32_t> degenerate;
  for (const std::uint32_t f : {14u, 30u, 45u}) {
    const Triangle t = bad.triangles[f];
    bad.positions.push_back(0.5 * (bad.positions[t[0]] + bad.positions[t[1]]));
    const auto m = static_cast<std::uint32_t>(bad.positions.size() - 1);
    ASSERT_TRUE(collinear(bad.positions[t[0]], bad.positions[m], bad.positions[t[1]]));
    bad.triangles[f] = {t[0], m, t[2]};
    bad.triangles.push_back({m, t[1], t[2]});
    degenerate.push_back(static_cast<std::uint32_t>(bad.triangles.size()));
    bad.triangles.push_back({m, t[0], t[1]});
  }
  // On the boundary: one closing a T-junction on the bottom edge [0, 1] (a
  // flip splits face 0), and a cap over the bottom edges [4, 5] and [5, 6]
  // whose long side [4, 6] is no other face's: removed.
  bad.positions.emplace_back(0.5, 0, 0);
  const auto mb = static_cast<std::uint32_t>(bad.positions.size() - 1);
  degenerate.push_back(static_cast<std::uint32_t>(bad.triangles.size()));
  bad.triangles.push_back({0, mb, 1});
  degenerate.push_back(static_cast<std::uint32_t>(bad.triangles.size()));
  bad.triangles.push_back({5, 4, 6});
  const RepairResult r = repair(bad);
  expect_valid(bad, r, bad.triangles.size());
  std::sort(degenerate.begin(), degenerate.end());
  EXPECT_EQ(r.report.zero_area_faces, degenerate);
  EXPECT_NEAR(area(r.mesh), area(good), 1e-12 * area(good));
  const DistanceReport d = mesh_distance(good.positions, good.triangles, r.mesh.positions,
                                         r.mesh.triangles, {.samples = 20000});
  EXPECT_LE(d.hausdorff, 1e-12);
  // Each T-junction's two faces on either side (7 more), the cap gone.
  EXPECT_EQ(r.mesh.triangles.size(), good.triangles.size() + 7);
}

TEST(Repair, QuadsFromMergedTrianglePairsAreTriangulatedWithoutFolds) {
  // A planar mesh: merging two faces across an edge gives a planar quad
  // (convex or not) whose every valid triangulation covers it exactly.
  const IndexedMesh good = family(Family::planar_random);
  const HalfedgeMesh hm = HalfedgeMesh::from_triangles(good.positions.size(), good.triangles);
  std::vector<bool> used(good.triangles.size(), false);
  IndexedMesh bad;
  bad.positions = good.positions;
  std::vector<PolygonFan> quads;
  std::vector<std::uint32_t> quad_faces;
  std::uint32_t face = 0;
  for (std::uint32_t e = 0; e < hm.num_edges(); e += 3) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e)), t = HalfedgeMesh::twin(h);
    if (hm.is_boundary(h) || hm.is_boundary(t)) continue;
    const Face f = hm.face(h), g = hm.face(t);
    if (used[f.idx()] || used[g.idx()]) continue;
    used[f.idx()] = used[g.idx()] = true;
    // The quad (tail h, tip(next t), tip h, tip(next h)) as the fan of its
    // first corner: the other diagonal, on purpose.
    const std::uint32_t a = hm.tail(h).idx(), d = hm.tip(hm.next(t)).idx();
    const std::uint32_t b = hm.tip(h).idx(), c = hm.tip(hm.next(h)).idx();
    quads.push_back({static_cast<std::uint32_t>(bad.triangles.size()), 4});
    bad.triangles.push_back({d, b, c});
    bad.triangles.push_back({d, c, a});
    quad_faces.push_back(face++);
  }
  for (std::uint32_t f = 0; f < good.triangles.size(); ++f) {
    if (used[f]) continue;
    bad.triangles.push_back(good.triangles[f]);
    ++face;
  }
  ASSERT_GT(quads.size(), 20u);
  const RepairResult r = repair(bad, quads);
  expect_valid(bad, r, face);
  EXPECT_EQ(r.report.triangulated, quad_faces);
  EXPECT_EQ(r.mesh.triangles.size(), good.triangles.size());
  // No overlap (a fold would count its area twice) and nothing missing.
  EXPECT_NEAR(area(r.mesh), area(good), 1e-9 * area(good));
  const DistanceReport dist = mesh_distance(good.positions, good.triangles, r.mesh.positions,
                                            r.mesh.triangles, {.samples = 20000});
  EXPECT_LE(dist.hausdorff, 1e-12);
}

TEST(Repair, PolygonsCarryTheirCornersAttributesAndMaterials) {
  // A unit square as one quad fan, a vertex colour and a corner texcoord.
  IndexedMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<PolygonFan> quad{{0, 4}};
  MeshAttributes a;
  a.vertex.push_back({"color", AttributeKind::color, {"red", "green", "blue"}, ScalarType::float64,
                      {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}});
  CornerAttribute uv;
  uv.name = "texcoord";
  uv.channels = {"u", "v"};
  uv.values = {0, 0, 1, 0, 1, 1, 0, 1};
  uv.corners = {{0, 1, 2}, {0, 2, 3}};
  a.corner.push_back(uv);
  a.materials = {"m"};
  a.face_material = {0, 0};
  const RepairResult r = repair(m, quad, a);
  expect_valid(m, r, 1);
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  ASSERT_EQ(r.attributes.corner.size(), 1u);
  const CornerAttribute& out = r.attributes.corner[0];
  for (std::size_t t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      // Each corner's texcoord is its vertex's (u, v) = (x, y) here.
      const Vec3& p = r.mesh.positions[r.mesh.triangles[t][k]];
      EXPECT_EQ(out.values[2 * out.corners[t][k]], p.x());
      EXPECT_EQ(out.values[2 * out.corners[t][k] + 1], p.y());
    }
  EXPECT_EQ(r.attributes.face_material, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(r.attributes.vertex[0].values, a.vertex[0].values);
  EXPECT_EQ(r.report.face_origin, (std::vector<std::uint32_t>{0, 0}));
}

// A seam stored as coincident vertices (the only way PLY or OFF store one):
// welding merges values that differ, and the report says where, per
// attribute; equal values (and no weld) say nothing.
TEST(Repair, WeldsThatMergeDifferentAttributeValuesAreReported) {
  IndexedMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  MeshAttributes a;
  a.vertex.push_back({"texcoord", AttributeKind::texcoord, {"u", "v"}, ScalarType::float32,
                      {0, 0, 1, 0, 1, 1, 0.5, 0.5, 0.9, 0.9, 0.5, 0.9}});
  // The same at both copies: nothing to say.
  a.vertex.push_back({"quality", AttributeKind::generic, {"quality"}, ScalarType::float64,
                      {7, 1, 8, 7, 8, 2}});
  const RepairResult r = repair(m, {}, a);
  expect_valid(m, r, 2);
  ASSERT_EQ(r.report.welded.size(), 2u);
  const std::vector<std::pair<std::string, std::size_t>> merged = {{"texcoord", 2}};
  EXPECT_EQ(r.report.merged_attributes, merged);
  EXPECT_TRUE(repair(m, {}, a, {.weld_tolerance = -1}).report.merged_attributes.empty());
  MeshAttributes same = a;
  same.vertex.erase(same.vertex.begin());
  EXPECT_TRUE(repair(m, {}, same).report.merged_attributes.empty());
}

TEST(Repair, AMoebiusStripIsCutOpen) {
  // A strip of n quads whose ends are joined with a half twist.
  const int n = 8;
  IndexedMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    for (const double s : {-0.3, 0.3}) {
      const double r = 1 + s * std::cos(a / 2);
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), s * std::sin(a / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto j = static_cast<std::uint32_t>((i + 1) % n);
    const auto u = static_cast<std::uint32_t>(i);
    // The last quad joins the ends swapped: the half twist.
    const std::uint32_t p0 = 2 * u, p1 = 2 * u + 1;
    const std::uint32_t q0 = i + 1 < n ? 2 * j : 2 * j + 1, q1 = i + 1 < n ? 2 * j + 1 : 2 * j;
    m.triangles.push_back({p0, q0, q1});
    m.triangles.push_back({p0, q1, p1});
  }
  EXPECT_THROW((void)HalfedgeMesh::from_triangles(m.positions.size(), m.triangles), TopologyError);
  const RepairResult r = repair(m);
  expect_valid(m, r, m.triangles.size());
  EXPECT_FALSE(r.report.cut_edges.empty());
  EXPECT_EQ(face_set(r.mesh), face_set(m));
}

TEST(Repair, SmallComponentsAreDroppedOnlyWhenAskedAndCompactRenumbers) {
  IndexedMesh m = family(Family::noisy_sphere);
  const std::size_t big = m.triangles.size();
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back({5, 0, 0});
  m.positions.push_back({6, 0, 0});
  m.positions.push_back({5, 1, 0});
  m.positions.push_back({9, 9, 9});  // used by no face
  m.triangles.push_back({base, base + 1, base + 2});
  const RepairResult kept = repair(m);
  EXPECT_EQ(kept.report.components, 2u);
  EXPECT_EQ(kept.mesh.triangles, m.triangles);
  const RepairResult dropped = repair(m, {}, {}, {.min_component_faces = 2, .compact = true});
  expect_valid(m, dropped, m.triangles.size());
  EXPECT_EQ(dropped.report.dropped_component_faces, std::vector<std::uint32_t>{static_cast<std::uint32_t>(big)});
  EXPECT_EQ(dropped.report.removed_vertices, (std::vector<std::uint32_t>{base, base + 1, base + 2, base + 3}));
  EXPECT_EQ(dropped.mesh.positions.size(), static_cast<std::size_t>(base));
  EXPECT_EQ(dropped.mesh.triangles.size(), big);
}

TEST(Repair, NothingLeftIsAnEmptyMeshNotAnError) {
  // Two faces of zero area (collinear, and two corners at one point).
  IndexedMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  const RepairResult r = repair(m, {}, {}, {.weld_tolerance = -1});
  EXPECT_TRUE(r.mesh.triangles.empty());
  EXPECT_EQ(r.report.zero_area_faces, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(r.report.components, 0u);
  EXPECT_EQ(r.mesh.positions, m.positions);
  // Small components dropped to nothing: the same.
  const IndexedMesh t = family(Family::tetrahedron);
  EXPECT_TRUE(repair(t, {}, {}, {.min_component_faces = 5}).mesh.triangles.empty());
}

TEST(Repair, BadPreconditionsAreInputErrors) {
  IndexedMesh m = family(Family::tetrahedron);
  m.triangles.push_back({0, 1, 9});
  EXPECT_THROW((void)repair(m), InputError);
  const IndexedMesh t = family(Family::tetrahedron);
  const std::vector<PolygonFan> too_long{{3, 4}};
  EXPECT_THROW((void)repair(t, too_long), InputError);
}

// Repairing a repaired mesh changes nothing and says so: the copies a split
// made sit where their vertex is, and welding them back (only for the
// split to undo it) is no repair.
void expect_idempotent(const IndexedMesh& in, std::span<const PolygonFan> polygons = {},
                       const MeshAttributes& attributes = {}) {
  const RepairResult once = repair(in, polygons, attributes);
  const RepairResult twice = repair(once.mesh, {}, once.attributes);
  const RepairReport& r = twice.report;
  EXPECT_FALSE(r.changed());
  EXPECT_TRUE(r.welded.empty() && r.nonmanifold_edges.empty() && r.detached_faces.empty() &&
              r.cut_edges.empty() && r.split_vertices.empty() && r.flipped_faces.empty() &&
              r.duplicate_faces.empty() && r.repeated_vertex_faces.empty() &&
              r.zero_area_faces.empty() && r.merged_attributes.empty());
  EXPECT_EQ(twice.mesh.triangles, once.mesh.triangles);
  EXPECT_EQ(twice.mesh.positions, once.mesh.positions);
  EXPECT_EQ(r.components, once.report.components);
}

IndexedMesh cube(const Vec3& corner) {
  IndexedMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back(corner + Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// b's faces appended to a's, vertex `from` of b replaced by `to` of a.
IndexedMesh joined(const IndexedMesh& a, const IndexedMesh& b,
                   std::vector<std::array<std::uint32_t, 2>> shared = {}) {
  IndexedMesh m = a;
  const auto offset = static_cast<std::uint32_t>(a.positions.size());
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) {
    for (std::uint32_t& v : t) {
      const auto it = std::find_if(shared.begin(), shared.end(), [&](const auto& s) { return s[0] == v; });
      v = it != shared.end() ? (*it)[1] : v + offset;
    }
    m.triangles.push_back(t);
  }
  return m;
}

// Every face on its own three vertices (as STL stores a mesh).
IndexedMesh soup(const IndexedMesh& m) {
  IndexedMesh s;
  for (const Triangle& t : m.triangles) {
    const auto n = static_cast<std::uint32_t>(s.positions.size());
    for (const std::uint32_t v : t) s.positions.push_back(m.positions[v]);
    s.triangles.push_back({n, n + 1, n + 2});
  }
  return s;
}

TEST(RepairTwice, AdversariesComeBackAsTheFirstRepairLeftThem) {
  std::vector<std::pair<std::string, IndexedMesh>> cases;
  // Two cubes sharing a vertex (index 7 of one is index 0 of the other),
  // and an edge (one's [5, 7] is the other's [4, 6]).
  cases.emplace_back("cubes sharing a vertex", joined(cube({0, 0, 0}), cube({1, 1, 1}), {{0, 7}}));
  cases.emplace_back("cubes sharing an edge", joined(cube({0, 0, 0}), cube({1, 0, 1}), {{0, 5}, {2, 7}}));
  IndexedMesh bowtie;
  bowtie.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  cases.emplace_back("bowtie", bowtie);
  // k fins around the edge [0, 1], in alternating directions.
  for (std::uint32_t k = 3; k <= 6; ++k) {
    IndexedMesh fins;
    fins.positions = {{0, 0, 0}, {0, 0, 1}};
    for (std::uint32_t i = 0; i < k; ++i) {
      const double a = 2 * M_PI * i / k;
      fins.positions.emplace_back(std::cos(a), std::sin(a), 0.5);
      fins.triangles.push_back(i % 2 ? Triangle{0, 1, i + 2} : Triangle{1, 0, i + 2});
    }
    cases.emplace_back("fins " + std::to_string(k), fins);
  }
  // Three cones on one apex, closed by their bases.
  IndexedMesh cones;
  cones.positions = {{0, 0, 0}};
  for (int c = 0; c < 3; ++c) {
    const double a = 2 * M_PI * c / 3;
    const Vec3 axis(std::cos(a), std::sin(a), 0), side(-std::sin(a), std::cos(a), 0), up(0, 0, 1);
    const auto base = static_cast<std::uint32_t>(cones.positions.size());
    for (int i = 0; i < 4; ++i) {
      const double b = M_PI / 2 * i;
      cones.positions.push_back(2 * axis + 0.5 * (std::cos(b) * side + std::sin(b) * up));
    }
    for (std::uint32_t i = 0; i < 4; ++i) cones.triangles.push_back({0, base + i, base + (i + 1) % 4});
    cones.triangles.push_back({base, base + 2, base + 1});
    cones.triangles.push_back({base, base + 3, base + 2});
  }
  cases.emplace_back("three cones", cones);
  // Duplicated faces: once as they are, once reversed.
  IndexedMesh dup = family(Family::tetrahedron);
  dup.triangles.push_back(dup.triangles[0]);
  dup.triangles.push_back({dup.triangles[1][0], dup.triangles[1][2], dup.triangles[1][1]});
  cases.emplace_back("duplicated faces", dup);
  cases.emplace_back("fins on a sphere", [] {
    IndexedMesh m = family(Family::noisy_sphere);
    const Triangle t0 = m.triangles[0];
    m.positions.push_back(2.0 * (m.positions[t0[0]] + m.positions[t0[1]]));
    m.triangles.push_back({t0[0], t0[1], static_cast<std::uint32_t>(m.positions.size() - 1)});
    return m;
  }());
  const std::size_t n = cases.size();
  for (std::size_t i = 0; i < n; ++i) cases.emplace_back(cases[i].first + " as a soup", soup(cases[i].second));
  for (const auto& [name, m] : cases) {
    SCOPED_TRACE(name);
    expect_idempotent(m);
  }
}

// Two spheres touching at a point, the second a soup (every face on its own
// vertices): its faces weld into one closed surface, whose vertex at the
// point is one of its own copies, not the first sphere's. A review's first
// cut at undoing the welds a split undoes unwelded that copy alone and cut
// the soup open there.
TEST(RepairTwice, ASoupTouchingAMeshAtAPointClosesAndStaysApart) {
  const IndexedMesh a = family(Family::noisy_sphere, 1);
  IndexedMesh b = family(Family::noisy_sphere, 2);
  const Vec3 shift = a.positions[0] - b.positions[5];
  for (Vec3& p : b.positions) p += shift;
  b.positions[5] = a.positions[0];
  const IndexedMesh m = joined(a, soup(b));
  const RepairResult r = repair(m);
  expect_valid(m, r, m.triangles.size());
  EXPECT_EQ(r.report.components, 2u);
  EXPECT_EQ(r.report.closed_components, 2u);
  EXPECT_TRUE(r.report.split_vertices.empty());
  EXPECT_TRUE(r.report.nonmanifold_edges.empty() && r.report.cut_edges.empty());
  EXPECT_EQ(face_set(r.mesh), face_set(m));
  // Every weld goes into a vertex the output uses, at the same point.
  std::vector<bool> used(r.mesh.positions.size(), false);
  for (const Triangle& t : r.mesh.triangles)
    for (const std::uint32_t v : t) used[v] = true;
  for (const auto& [v, into] : r.report.welded) {
    EXPECT_TRUE(used[into] && !used[v]);
    EXPECT_EQ(m.positions[v], m.positions[into]);
  }
  expect_idempotent(m);
}

// Face 1 repeats face 0 only once vertex 5 is welded into 3, and face 2 then
// pinches at 3. Undoing that weld must not bring the repeat back (a review's
// fuzzing found it kept, folded onto face 0, and vertex 5 split instead).
TEST(RepairTwice, AFaceTheWeldMadeARepeatStaysDropped) {
  IndexedMesh m;
  m.positions = {{0, 2, 2}, {2, 0, 2}, {1, 1, 0}, {1, 2, 1}, {1, 0, 0}, {1, 2, 1}};
  m.triangles = {{4, 3, 2}, {2, 5, 4}, {5, 1, 0}};
  const RepairResult r = repair(m);
  expect_valid(m, r, m.triangles.size());
  EXPECT_EQ(r.report.duplicate_faces, std::vector<std::uint32_t>{1});
  EXPECT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_TRUE(r.report.split_vertices.empty());
  expect_idempotent(m);
}

// Face 0 has zero area (vertex 4 on the side [0, 2]); the flip that removes
// it makes [3, 4] an edge of three faces, and the repair keeps the flip's
// two joined and gives face 2 a copy of 3. Repairing that again must keep
// the same two joined, not the first two in face order (found by a review's
// fuzzing).
TEST(RepairTwice, AnEdgeOfThreeFacesKeepsThePairTheInputJoined) {
  IndexedMesh m;
  m.positions = {{1, 1, 2}, {0, 2, 0}, {1, 1, 0}, {0, 1, 0}, {1, 1, 1}};
  m.triangles = {{0, 4, 2}, {0, 1, 4}, {4, 1, 3}, {3, 2, 0}};
  const RepairResult r = repair(m);
  expect_valid(m, r, m.triangles.size());
  EXPECT_FALSE(r.report.zero_area_faces.empty());
  expect_idempotent(m);
}

// The shared corpus: every bad input either does not read (it is not a mesh:
// garbage, truncated, empty, out-of-range or non-finite) or is repaired into
// a mesh that make_delaunay turns Delaunay and that a second repair leaves
// as it is; cow.obj (a pinched vertex) too.
TEST(RepairCorpus, BadInputsAreRepairedOrUnreadable) {
  const auto shared = test::shared_dir();
  if (!shared) GTEST_SKIP() << "../shared/meshes not found: corpus test skipped";
  const std::filesystem::path bad = *shared / "meshes" / "bad";
  const std::set<std::string> unreadable = {
      "binary_ply_face_count_too_large.ply", "binary_ply_face_count_too_small_trailing_bytes.ply",
      "binary_ply_truncated_body.ply", "binary_ply_vertex_count_too_large.ply", "empty.obj",
      "empty.off", "face_index_out_of_range.obj", "face_index_out_of_range.off",
      "face_index_zero.obj", "garbage.obj", "garbage_after_off_header.off", "header_only.off",
      "inf_coordinate.obj", "nan_coordinate.obj", "nan_coordinate.off", "no_faces_points_only.off",
      "not_a_mesh.ply", "truncated.off", "truncated_mid_vertex.obj"};
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(bad)) files.push_back(e.path());
  files.push_back(*shared / "meshes" / "cow.obj");
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    ReadResult read;
    try {
      read = read_mesh(path, {.polygons = true});
    } catch (const Error&) {
      EXPECT_TRUE(unreadable.count(path.filename().string())) << "does not read";
      continue;
    }
    EXPECT_FALSE(unreadable.count(path.filename().string())) << "reads";
    const RepairResult r = repair(read.mesh, read.polygons, read.attributes);
    std::size_t faces = read.mesh.triangles.size();
    for (const PolygonFan& p : read.polygons) faces -= p.size - 3;
    expect_valid(read.mesh, r, faces);
    expect_idempotent(read.mesh, read.polygons, read.attributes);
    HalfedgeMesh m = HalfedgeMesh::from_triangles(r.mesh.positions.size(), r.mesh.triangles);
    Positions pos(r.mesh.positions);
    const MakeDelaunayReport rep = make_delaunay(m, pos);
    EXPECT_TRUE(rep.converged());
  }
}

}  // namespace
}  // namespace delmesh
