#pragma once
/// \file
/// The Voronoi diagram of the vertices of a Delaunay mesh on its own
/// piecewise-flat surface (Section 3.2, Figure 5): Voronoi vertices at the face
/// circumcentres, located on the surface by unfolding; Voronoi edges as
/// polylines on the surface, one per mesh edge; and the Voronoi cell area of
/// every vertex.

#include <cstddef>
#include <vector>

#include "delmesh/core/attributes.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh {

/// Options of voronoi_diagram(); every field has a default.
struct VoronoiOptions {
  /// Bound on the faces one straight-line walk may cross. 0 (default) means
  /// num_faces() + 16. A walk that reaches it stops at its last point.
  std::size_t max_walk_steps = 0;
  /// The walks' budget of steps (faces entered), saved up as they run: it
  /// starts at budget_start, each face adds budget_per_face before the walk
  /// to its circumcentre (if any) and each edge budget_per_edge before its
  /// walks; a walk spends from it, and once it is empty a walk that would
  /// enter another face stops on the side it leaves by (truncated). So the
  /// walks take at most budget_start + budget_per_face * num_faces() +
  /// budget_per_edge * num_edges() steps in all (about 16 a face on a closed
  /// mesh), and a long walk spends what the walks before it left, never the
  /// share of the walks after it. On a Delaunay mesh the walks take 1.5 to
  /// 3.5 steps a face and the budget never runs out (on every Delaunay mesh
  /// of the tests and the corpus the diagram is the unbudgeted one, to the
  /// bit; docs/design.md, "The Voronoi walks' budget"). On a mesh that is not
  /// Delaunay a circumcentre may lie arbitrarily far away, a walk to it may
  /// wind round a vertex or cross from side to side of a thin part up to
  /// max_walk_steps times, and without the budget the time and the output
  /// were O(F^2).
  std::size_t budget_start = 1024;
  std::size_t budget_per_face = 4;  ///< see budget_start
  std::size_t budget_per_edge = 8;  ///< see budget_start
  /// Only the cell areas and what is summed from them (cell_areas,
  /// cell_area_sum, min_cell_area, negative_weight_edges,
  /// areas_out_of_range, surface_area): no walk is made, face_points and
  /// edge_polylines stay empty and the walk counts 0. The areas come from
  /// the cotangents alone, so they are those of the full diagram, to the bit.
  /// Default false.
  bool areas_only = false;
};

/// The Voronoi diagram and what it took to build it.
struct VoronoiDiagram {
  /// Per face: its circumcentre on the surface. Inside its face: from
  /// barycentric weights on the squared sides. Otherwise found by laying the
  /// face out in the plane and walking in a straight line from its centroid to the
  /// planar circumcentre, unfolding each face crossed; a walk that meets the
  /// boundary stops (is clamped) on it.
  FaceData<Vec3> face_points;
  /// One polyline per edge, in edge order, every point on the surface (on a
  /// face or a mesh edge). Interior edge e: from the circumcentre of the face
  /// of halfedge(e, 0) to that of halfedge(e, 1) in the plane of the two faces
  /// unfolded across e, straight, with a point wherever it crosses a mesh edge.
  /// Boundary edge: from the circumcentre of its face to the midpoint of e.
  /// At least two points each (a Voronoi edge of zero length, at a tie, has
  /// two equal points). On a curved surface the ends may differ slightly from
  /// face_points where a circumcentre lies outside its face (another unfolding).
  std::vector<std::vector<Vec3>> edge_polylines;
  /// Per vertex: its Voronoi (circumcentric) cell area, 1/8 sum over its edges
  /// of (cot alpha + cot beta) |e|^2 (one angle for a boundary edge). Positive
  /// on a Delaunay mesh; the areas sum to the surface area on every mesh (in
  /// exact arithmetic: where vertices lie an ulp or so apart, or a face is
  /// nearly flat, the per-edge terms are huge and the rounded sum is not).
  VertexData<double> cell_areas;
  std::size_t polyline_points = 0;     ///< total points over edge_polylines
  std::size_t clamped_to_boundary = 0; ///< walks that stopped on the boundary
  /// Walks stopped by max_walk_steps or the budget before their end (the
  /// circumcentre, or the boundary): 0 with the default options on every
  /// Delaunay mesh of the tests and the corpus. Where it is not 0, some
  /// polylines and face_points end short of their circumcentre, at the last
  /// point the walk reached.
  std::size_t truncated_walks = 0;
  /// Faces entered by all the walks together: at most budget_start +
  /// budget_per_face * num_faces() + budget_per_edge * num_edges() (by default
  /// 1024 + 4 F + 8 E), and polyline_points <= 3 num_edges() + walk_steps.
  std::size_t walk_steps = 0;
  /// Edges with cot alpha + cot beta < 0 (rounded): 0 on a Delaunay mesh.
  std::size_t negative_weight_edges = 0;
  /// Cell areas that are not doubles in the input's units: inf, or nonzero
  /// but rounded to 0 (areas above about 1.8e308 or below 5e-324, e.g. a mesh
  /// 1e155 or 1e-165 across). `delmesh voronoi --areas` and voronoi_areas()
  /// on arrays refuse them (InputError) rather than write inf or 0.
  std::size_t areas_out_of_range = 0;
  double cell_area_sum = 0.0;  ///< sum of cell_areas
  double min_cell_area = 0.0;  ///< smallest cell area (0 if no vertex)
  double surface_area = 0.0;   ///< sum of face areas
};

/// Builds the Voronoi diagram of the vertices of (mesh, positions) on the
/// mesh's surface. Meant for a Delaunay mesh (the mesh is then its own
/// intrinsic Delaunay triangulation and the cells are well-formed); on another
/// mesh the result is still computed but cells may overlap or have negative
/// area, and walks past the budget (VoronoiOptions::budget_start) are cut
/// short (truncated_walks), so that the time and the output stay linear in
/// the mesh. Isolated vertices get area 0 and are skipped by min_cell_area.
/// \pre `mesh` is valid, no degenerate face.
/// \throws InputError unless `positions.size() == mesh.num_vertices()`
///      (validate_position_count()).
VoronoiDiagram voronoi_diagram(const HalfedgeMesh& mesh, const Positions& positions,
                               const VoronoiOptions& options = {});

}  // namespace delmesh
