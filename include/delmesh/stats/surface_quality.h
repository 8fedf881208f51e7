#pragma once
/// \file
/// Where a mesh's surface is in bad shape: folded edges (two adjacent faces
/// turned against each other by more than 90 degrees) and self-intersections
/// (faces that cross faces other than at a shared vertex or edge). Delaunay
/// swaps (Section 4) move the surface; this report says whether, and where,
/// the result folds over or passes through itself. See docs/design.md,
/// "Surface report".

#include <cstddef>
#include <utility>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh {

/// Whether interior edge e's two faces have normals with a negative dot
/// product, i.e. their normals differ by more than 90 degrees (the faces
/// meet at a dihedral angle below 90 degrees: a fold). The sign is exact (a
/// floating-point filter with a GMP fallback): exactly 90 degrees is not a
/// fold, and a degenerate face (zero normal) folds nothing. A boundary edge
/// never folds.
/// \pre e is an edge of mesh and pos.size() == mesh.num_vertices().
bool is_folded_edge(const HalfedgeMesh& mesh, const Positions& pos, Edge e);

/// The folded edges (is_folded_edge()) in increasing index order.
/// \throws InputError unless pos.size() == mesh.num_vertices()
///   (validate_position_count()).
std::vector<Edge> folded_edges(const HalfedgeMesh& mesh, const Positions& pos);

/// Options of self_intersections(). Usable with designated initializers,
/// e.g. `self_intersections(mesh, pos, {.max_examples = 3})`.
struct SelfIntersectionOptions {
  /// How many intersecting pairs to return as examples (the smallest pairs
  /// in lexicographic order of (first, second), so the choice is
  /// deterministic). Default 8.
  std::size_t max_examples = 8;
};

/// Pairs of faces that intersect other than in their shared vertex or edge.
struct SelfIntersectionReport {
  /// Number of unordered pairs {f, g}, f != g, of non-degenerate faces whose
  /// triangles intersect, where the intersection is not exactly a vertex or
  /// an edge the two faces share (by vertex index). Coplanar overlap counts.
  std::size_t intersecting_pairs = 0;
  /// Faces whose three corners are collinear (zero area). CGAL does not test
  /// them against other faces, so intersections through them are not counted
  /// in intersecting_pairs.
  std::size_t degenerate_faces = 0;
  /// Up to SelfIntersectionOptions::max_examples pairs, first < second, in
  /// lexicographic order.
  std::vector<std::pair<Face, Face>> examples;
  /// Wall-clock time of the computation, in seconds.
  double seconds = 0.0;
};

/// Self-intersections of the mesh's faces, decided exactly with CGAL
/// (Polygon_mesh_processing::self_intersections on a Surface_mesh with the
/// exact-predicates kernel; bounding-box filtering, so O(F log F) for a
/// well-spread mesh). Two vertices are the same only if they have the same
/// index: two faces touching at distinct vertices with equal coordinates
/// intersect. Unreferenced vertices are ignored. Runs sequentially: about
/// 0.5 s for igea.ply's 270k faces (docs/design.md, "Surface report").
/// \throws InputError unless pos.size() == mesh.num_vertices()
///   (validate_position_count()), or if a coordinate of a vertex used by a
///   face is not finite.
SelfIntersectionReport self_intersections(const HalfedgeMesh& mesh, const Positions& pos,
                                          const SelfIntersectionOptions& options = {});

/// Options of surface_quality() and compare_surfaces().
struct SurfaceQualityOptions {
  /// Also look for self-intersections (the expensive part: about 0.2 s per
  /// 10^5 faces, 20 times a swap-only make_delaunay). Default on.
  bool self_intersections = true;
  /// Examples kept per kind (folded edges, intersecting pairs). Default 8.
  std::size_t max_examples = 8;
};

/// Folds and self-intersections of one mesh.
struct SurfaceQualityReport {
  /// Number of folded interior edges (see folded_edges()).
  std::size_t folded_edges = 0;
  /// The first folded edges, by increasing index, at most max_examples.
  std::vector<Edge> folded_examples;
  /// Whether self_intersections below was computed
  /// (SurfaceQualityOptions::self_intersections).
  bool has_self_intersections = false;
  SelfIntersectionReport self_intersections;
};

/// folded_edges() and, if asked, self_intersections() of one mesh.
/// \throws as self_intersections().
SurfaceQualityReport surface_quality(const HalfedgeMesh& mesh, const Positions& pos,
                                     const SurfaceQualityOptions& options = {});

/// The same report for the input and for the output of a run (e.g. of
/// make_delaunay). Faces change between the two, so intersecting pairs are
/// not matched face by face: compare the counts (a swap can remove an
/// intersection and create another one elsewhere).
struct SurfaceComparison {
  SurfaceQualityReport input;
  SurfaceQualityReport output;
};

/// surface_quality() of both meshes with the same options.
/// \throws as self_intersections(), for each mesh.
SurfaceComparison compare_surfaces(const HalfedgeMesh& input_mesh, const Positions& input_pos,
                                   const HalfedgeMesh& output_mesh, const Positions& output_pos,
                                   const SurfaceQualityOptions& options = {});

}  // namespace delmesh
