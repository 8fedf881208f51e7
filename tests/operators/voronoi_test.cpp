// voronoi_diagram(): on planar Delaunay meshes the Voronoi vertices are the
// circumcentres and the cells tile the square; on closed Delaunay meshes the
// cell areas sum to the surface area; cells are positive on Delaunay meshes;
// every polyline point lies on the surface (brute-force distance to faces).

#include "delmesh/operators/voronoi.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

using test::build;
using test::MeshWithPositions;

MeshWithPositions delaunay_of(Family family, std::uint64_t seed) {
  MeshWithPositions m = build(generate(family, {.seed = seed}));
  const MakeDelaunayReport r = make_delaunay(m.mesh, m.positions);
  EXPECT_TRUE(r.converged()) << to_string(family) << " seed " << seed;
  EXPECT_TRUE(check_delaunay(m.mesh, m.positions).is_delaunay);
  return m;
}

// Distance from x to triangle (a, b, c), by projection and the three sides.
double point_triangle_distance(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const Vec3 p = x - (n.dot(x - a) / nn) * n;
    const double u = (c - b).cross(p - b).dot(n), v = (a - c).cross(p - c).dot(n),
                 w = (b - a).cross(p - a).dot(n);
    if (u >= 0.0 && v >= 0.0 && w >= 0.0) return (x - p).norm();
  }
  const auto seg = [&](const Vec3& p, const Vec3& q) {
    const Vec3 d = q - p;
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp((x - p).dot(d) / dd, 0.0, 1.0) : 0.0;
    return (x - (p + t * d)).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

double bbox_diagonal(const Positions& pos) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    lo = lo.cwiseMin(pos[Vertex(i)]);
    hi = hi.cwiseMax(pos[Vertex(i)]);
  }
  return (hi - lo).norm();
}

void expect_on_surface(const MeshWithPositions& m, const VoronoiDiagram& d,
                       const std::string& name) {
  const double tol = 1e-9 * bbox_diagonal(m.positions);
  const auto dist = [&](const Vec3& x) {
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t fi = 0; fi < m.mesh.num_faces(); ++fi) {
      const auto v = m.mesh.face_vertices(Face(fi));
      best = std::min(best, point_triangle_distance(x, m.positions[v[0]], m.positions[v[1]],
                                                    m.positions[v[2]]));
    }
    return best;
  };
  // Brute force is O(points x faces): check a spread sample of ~150 of each.
  std::size_t points = 0;
  const std::size_t point_stride = std::max<std::size_t>(1, d.polyline_points / 150);
  for (const auto& line : d.edge_polylines) {
    ASSERT_GE(line.size(), 2u) << name;
    for (const Vec3& x : line) {
      if (points++ % point_stride == 0) {
        ASSERT_LE(dist(x), tol) << name;
      }
    }
  }
  EXPECT_EQ(points, d.polyline_points) << name;
  const std::uint32_t face_stride =
      static_cast<std::uint32_t>(std::max<std::size_t>(1, m.mesh.num_faces() / 150));
  for (std::uint32_t fi = 0; fi < m.mesh.num_faces(); fi += face_stride) {
    ASSERT_LE(dist(d.face_points[Face(fi)]), tol) << name << " face " << fi;
  }
}

void expect_tiling(const MeshWithPositions& m, const VoronoiDiagram& d, const std::string& name) {
  EXPECT_NEAR(d.cell_area_sum, d.surface_area, 1e-12 * d.surface_area) << name;
  EXPECT_NEAR(d.surface_area, surface_area(m.mesh, m.positions), 1e-15 * d.surface_area);
  EXPECT_EQ(d.negative_weight_edges, 0u) << name;
  EXPECT_GT(d.min_cell_area, 0.0) << name;
  for (std::uint32_t vi = 0; vi < m.mesh.num_vertices(); ++vi) {
    ASSERT_GT(d.cell_areas[Vertex(vi)], 0.0) << name << " vertex " << vi;
  }
}

TEST(voronoi_diagram, PlanarVerticesAreCircumcentresAndCellsTile) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const std::string name = "planar-random seed " + std::to_string(seed);
    const MeshWithPositions m = delaunay_of(Family::planar_random, seed);
    const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
    ASSERT_EQ(d.face_points.size(), m.mesh.num_faces());
    ASSERT_EQ(d.edge_polylines.size(), m.mesh.num_edges());
    EXPECT_EQ(d.truncated_walks, 0u) << name;
    for (std::uint32_t fi = 0; fi < m.mesh.num_faces(); ++fi) {
      const auto v = m.mesh.face_vertices(Face(fi));
      const Vec3& c = d.face_points[Face(fi)];
      const double r0 = (c - m.positions[v[0]]).norm();
      const double r1 = (c - m.positions[v[1]]).norm();
      const double r2 = (c - m.positions[v[2]]).norm();
      // 1e-12, widened by the conditioning of the circumcentre (R^2 / 2A grows
      // for slivers, whose circumcentre moves far when a vertex moves a little).
      const double area = face_area(m.mesh, m.positions, Face(fi));
      const double tol = 1e-12 * std::max(1.0, r0 * r0 / (2.0 * area));
      ASSERT_NEAR(r0, r1, tol) << name << " face " << fi;
      ASSERT_NEAR(r0, r2, tol) << name << " face " << fi;
      ASSERT_EQ(c.z(), 0.0) << name;
    }
    // Every polyline point lies on the edge's perpendicular bisector. Looser
    // than the vertex test: the points are walked (layouts of several faces)
    // and a crossing at a grazing angle is ill-conditioned.
    for (std::uint32_t ei = 0; ei < m.mesh.num_edges(); ++ei) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(ei), 0);
      const Vec3& a = m.positions[m.mesh.tail(h)];
      const Vec3& b = m.positions[m.mesh.tip(h)];
      for (const Vec3& x : d.edge_polylines[ei]) {
        ASSERT_NEAR((x - a).norm(), (x - b).norm(), 1e-10) << name << " edge " << ei;
      }
    }
    expect_tiling(m, d, name);
    EXPECT_NEAR(d.surface_area, 1.0, 1e-12) << name;  // the unit square
    expect_on_surface(m, d, name);
  }
}

TEST(voronoi_diagram, ClosedDelaunayMeshesCellsSumToArea) {
  for (const Family family : {Family::bumpy_torus, Family::noisy_sphere}) {
    for (const std::uint64_t seed : {1u}) {
      const std::string name = std::string(to_string(family)) + " seed " + std::to_string(seed);
      const MeshWithPositions m = delaunay_of(family, seed);
      const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
      EXPECT_EQ(d.clamped_to_boundary, 0u) << name;
      EXPECT_EQ(d.truncated_walks, 0u) << name;
      expect_tiling(m, d, name);
      expect_on_surface(m, d, name);
    }
  }
}

TEST(voronoi_diagram, OpenDelaunayMeshesCellsArePositive) {
  for (const Family family : {Family::hemisphere, Family::cylinder}) {
    const std::string name = to_string(family);
    const MeshWithPositions m = delaunay_of(family, 1);
    const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
    expect_tiling(m, d, name);
    expect_on_surface(m, d, name);
  }
}

// An obtuse face: diamond(0.8) has both faces obtuse at their apex ([0,1] is
// NLD), so each circumcentre, (0, -+0.225), lies in the other face and is found
// by unfolding across [0,1].
TEST(voronoi_diagram, ObtuseFaceCircumcentreIsFoundAcrossAnEdge) {
  const MeshWithPositions m = build(test::diamond(0.8));
  const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
  EXPECT_EQ(d.negative_weight_edges, 1u);
  EXPECT_NEAR(d.cell_area_sum, d.surface_area, 1e-12);
  EXPECT_EQ(d.clamped_to_boundary, 0u);
  EXPECT_NEAR(d.face_points[Face(0)].y(), -0.225, 1e-12);
  EXPECT_NEAR(d.face_points[Face(1)].y(), 0.225, 1e-12);
  for (std::uint32_t fi = 0; fi < 2; ++fi) {
    const auto v = m.mesh.face_vertices(Face(fi));
    const Vec3& c = d.face_points[Face(fi)];
    EXPECT_NEAR((c - m.positions[v[0]]).norm(), (c - m.positions[v[2]]).norm(), 1e-12);
    EXPECT_NEAR((c - m.positions[v[1]]).norm(), (c - m.positions[v[2]]).norm(), 1e-12);
  }
  expect_on_surface(m, d, "diamond(0.8)");
}

// The walks' budget: on a mesh far from Delaunay (the double fan, whose
// walks wind round the apexes and across the rim) the walks take at most
// 1024 + 4 F + 8 E steps, and the polylines have at most 3 E + walk_steps
// points. Unbudgeted they gave about 400 points a face there (n = 250), and
// 1 700 at n = 2 000: O(F^2).
TEST(voronoi_diagram, WalksOnANonDelaunayMeshStayLinearInTheFaces) {
  const MeshWithPositions m = build(test::double_fan(250));
  ASSERT_FALSE(check_delaunay(m.mesh, m.positions).is_delaunay);
  const std::size_t faces = m.mesh.num_faces(), edges = m.mesh.num_edges();
  const VoronoiOptions o;
  const std::size_t budget = o.budget_start + o.budget_per_face * faces + o.budget_per_edge * edges;
  EXPECT_EQ(budget, 1024 + 16 * faces);  // closed: E = 3F / 2
  const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
  EXPECT_GT(d.truncated_walks, 0u);
  EXPECT_LE(d.walk_steps, budget);
  EXPECT_LE(d.polyline_points, 3 * edges + d.walk_steps);
  EXPECT_NEAR(d.cell_area_sum, d.surface_area, 1e-12 * d.surface_area);
  expect_on_surface(m, d, "double_fan(250)");
  // The budget is shared out: the edges' walks still cross faces (before,
  // with one budget for all, the first face walks spent it).
  EXPECT_GT(d.polyline_points, 4 * edges);
  // With (almost) no budget: the fixture does need one.
  const VoronoiDiagram unbudgeted =
      voronoi_diagram(m.mesh, m.positions, {.budget_start = std::size_t{1} << 40});
  EXPECT_GT(unbudgeted.polyline_points, 10 * (3 * edges + budget));
  EXPECT_GT(unbudgeted.walk_steps, 10 * budget);
}

// A budget of exactly the steps the walks take changes nothing; half of it
// cuts the walk that finds it empty and every walk after it that leaves its
// first face, and nothing before.
TEST(voronoi_diagram, BudgetIsExactAndCutsOnlyWalksAfterItIsSpent) {
  const MeshWithPositions m = delaunay_of(Family::hemisphere, 1);
  const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
  ASSERT_EQ(d.truncated_walks, 0u);
  ASSERT_GT(d.walk_steps, 100u);
  EXPECT_LE(d.walk_steps, 4 * m.mesh.num_faces());  // a quarter of the default budget
  const auto all_at_once = [](std::size_t steps) {
    return VoronoiOptions{.budget_start = steps, .budget_per_face = 0, .budget_per_edge = 0};
  };
  const VoronoiDiagram exact = voronoi_diagram(m.mesh, m.positions, all_at_once(d.walk_steps));
  EXPECT_EQ(exact.truncated_walks, 0u);
  EXPECT_EQ(exact.walk_steps, d.walk_steps);
  EXPECT_EQ(exact.edge_polylines, d.edge_polylines);
  EXPECT_EQ(exact.face_points.raw(), d.face_points.raw());
  const std::size_t half = d.walk_steps / 2;
  const VoronoiDiagram cut = voronoi_diagram(m.mesh, m.positions, all_at_once(half));
  EXPECT_GT(cut.truncated_walks, 0u);
  EXPECT_EQ(cut.walk_steps, half);
  EXPECT_LT(cut.polyline_points, d.polyline_points);
  EXPECT_EQ(cut.cell_areas.raw(), d.cell_areas.raw());  // areas take no walk
  for (const auto& line : cut.edge_polylines) ASSERT_GE(line.size(), 2u);
  expect_on_surface(m, cut, "hemisphere, half the budget");
  // The face walks come first, then the edges in order: the first edges,
  // whose walks ran before the budget was spent, are the unbudgeted ones.
  std::size_t same = 0;
  while (same < d.edge_polylines.size() && cut.edge_polylines[same] == d.edge_polylines[same])
    ++same;
  EXPECT_GT(same, 0u);
  EXPECT_LT(same, d.edge_polylines.size());
}

TEST(Voronoi, PositionCountThrows) {
  test::expect_position_count_errors(test::diamond(), [](HalfedgeMesh& m, Positions& p) {
    (void)voronoi_diagram(m, p);
  });
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Coordinates near 2^±600: the diagram is the unscaled one, scaled, bit for
// bit (before, the squared sides overflowed and the walks went astray).
TEST(voronoi_diagram, PowerOfTwoScalingGivesTheSameDiagramScaled) {
  for (const Family f : {Family::torus_knot, Family::hemisphere, Family::bumpy_torus}) {
    const MeshWithPositions m = delaunay_of(f, 1);
    const VoronoiDiagram d0 = voronoi_diagram(m.mesh, m.positions);
    for (const int k : {-600, -300, 300, 600}) {
      SCOPED_TRACE(std::string(to_string(f)) + " 2^" + std::to_string(k));
      Positions scaled = m.positions;
      for (Vec3& p : scaled.raw())
        for (int i = 0; i < 3; ++i) p[i] = std::ldexp(p[i], k);
      const VoronoiDiagram d = voronoi_diagram(m.mesh, scaled);
      ASSERT_EQ(d.polyline_points, d0.polyline_points);
      EXPECT_EQ(d.clamped_to_boundary, d0.clamped_to_boundary);
      std::size_t differ = 0;
      for (std::size_t i = 0; i < d0.face_points.size(); ++i)
        for (int c = 0; c < 3; ++c)
          differ += d.face_points.raw()[i][c] != std::ldexp(d0.face_points.raw()[i][c], k);
      for (std::size_t e = 0; e < d0.edge_polylines.size(); ++e)
        for (std::size_t j = 0; j < d0.edge_polylines[e].size(); ++j)
          for (int c = 0; c < 3; ++c)
            differ += d.edge_polylines[e][j][c] != std::ldexp(d0.edge_polylines[e][j][c], k);
      EXPECT_EQ(differ, 0u) << "points that are not the unscaled ones, scaled";
      if (std::abs(k) <= 300) {
        EXPECT_EQ(d.cell_area_sum, std::ldexp(d0.cell_area_sum, 2 * k));
        EXPECT_EQ(d.min_cell_area, std::ldexp(d0.min_cell_area, 2 * k));
        EXPECT_EQ(d.surface_area, std::ldexp(d0.surface_area, 2 * k));
      }
    }
  }
}

// A tetrahedron at 1e155 has cell areas of about 1e310, at 1e-165 of 1e-330:
// counted as out of range (they were written as inf and 0), none at 1e150.
TEST(voronoi_diagram, AreasBeyondTheDoubleRangeAreCounted) {
  for (const double s : {1e155, 1e-165, 1e150, 1e-150}) {
    const MeshWithPositions m = build({{Vec3(0, 0, 0), Vec3(s, 0, 0), Vec3(0, s, 0), Vec3(0, 0, s)},
                                       {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}});
    const VoronoiDiagram d = voronoi_diagram(m.mesh, m.positions);
    const bool beyond = s > 1e152 || s < 1e-152;
    if (beyond) {
      EXPECT_GT(d.areas_out_of_range, 0u) << s;
    } else {
      EXPECT_EQ(d.areas_out_of_range, 0u) << s;
      EXPECT_NEAR(d.cell_area_sum, d.surface_area, 1e-12 * d.surface_area) << s;
    }
  }
}

// areas_only makes no walk and gives the full diagram's areas and sums to the
// bit: on Delaunay meshes, on a mesh far from Delaunay (walks cut short by
// the budget), and scaled out of the range the diagram is built in.
TEST(voronoi_diagram, AreasOnlyAreTheFullDiagramsAreas) {
  std::vector<MeshWithPositions> meshes;
  for (const Family f : {Family::torus_knot, Family::thin_slab, Family::hemisphere})
    meshes.push_back(delaunay_of(f, 3));
  meshes.push_back(build(test::double_fan(60)));
  meshes.push_back(build(generate(Family::bumpy_torus, {.seed = 2})));
  for (Vec3& p : meshes.back().positions.raw()) p = std::ldexp(1.0, 700) * p;
  for (const MeshWithPositions& m : meshes) {
    const VoronoiDiagram full = voronoi_diagram(m.mesh, m.positions);
    const VoronoiDiagram only = voronoi_diagram(m.mesh, m.positions, {.areas_only = true});
    ASSERT_EQ(only.cell_areas.size(), full.cell_areas.size());
    EXPECT_EQ(std::memcmp(only.cell_areas.raw().data(), full.cell_areas.raw().data(),
                          full.cell_areas.size() * sizeof(double)),
              0);
    EXPECT_EQ(only.cell_area_sum, full.cell_area_sum);
    EXPECT_EQ(only.min_cell_area, full.min_cell_area);
    EXPECT_EQ(only.surface_area, full.surface_area);
    EXPECT_EQ(only.negative_weight_edges, full.negative_weight_edges);
    EXPECT_EQ(only.areas_out_of_range, full.areas_out_of_range);
    EXPECT_TRUE(only.edge_polylines.empty());
    EXPECT_EQ(only.face_points.size(), 0u);
    EXPECT_EQ(only.walk_steps + only.polyline_points + only.truncated_walks, 0u);
    EXPECT_GT(full.walk_steps, 0u);
  }
}

}  // namespace
}  // namespace delmesh
