#pragma once
/// \file
/// repair: a messy triangle (or polygon) soup made into a manifold,
/// consistently oriented triangle mesh that HalfedgeMesh::from_triangles and
/// make_delaunay accept (`delmesh repair`, `delmesh make --repair`).
///
/// In order (as CGAL's Polygon Mesh Processing repair functions and MeshLab's
/// cleaning filters do it): weld duplicate vertices; drop faces with a
/// repeated vertex and duplicate faces; triangulate polygons (ear clipping on
/// the best-fit plane); remove zero-area faces by a flip (or, on the
/// boundary, by removing them) without changing the rest of the surface;
/// keep at most two faces at an edge (the others are detached there); make
/// the orientation consistent per component (cutting a non-orientable one
/// where it must), and outward for closed ones; split pinched vertices into
/// one vertex per fan; drop small components when asked; compact when asked.
/// Every geometric decision (zero area, outward) is exact.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/core/indexed_mesh.h"
#include "delmesh/core/mesh_attributes.h"

namespace delmesh {

/// A face of more than three vertices as a reader keeps it
/// (ReadOptions::polygons, delmesh/io/mesh_io.h): stored as its fan
/// (v0, v[k], v[k+1]), k = 1 .. n-2, in triangles [first, first + n - 2), so
/// that per-face attributes (corners, materials) are per triangle as usual.
struct PolygonFan {
  std::uint32_t first = 0;  ///< index of its first triangle
  std::uint32_t size = 0;   ///< its vertex count n (at least 4)
};

/// Options of repair(). Defaults repair everything that needs no choice.
struct RepairOptions {
  /// Weld vertices closer than this fraction of the bounding-box diagonal of
  /// the vertices faces use (Euclidean distance, exact comparison). 0
  /// (default): bit-identical positions only; negative: no welding.
  double weld_tolerance = 0;
  /// Drop connected components (faces joined by edges, after the repair)
  /// with fewer faces than this. 0 (default): keep every component.
  std::size_t min_component_faces = 0;
  /// Remove the vertices no face uses and renumber the rest in order.
  /// Default false: every input vertex keeps its index.
  bool compact = false;
  /// Orient each closed component so that its signed volume is positive
  /// (outward normals). Default true.
  bool orient_outward = true;
};

/// What repair() changed, per kind. Faces are counted as the input has them
/// (a polygon is one face: its index among the input's faces, in file order,
/// which is not its first triangle's index when polygons come before it);
/// vertices are input vertices. Lists are sorted and hold each element once.
struct RepairReport {
  std::vector<std::uint32_t> triangulated;  ///< polygons triangulated
  /// Vertices welded: (vertex, the vertex it was welded into: the lowest
  /// index of its cluster, or the vertex of the cluster that a split gave
  /// its faces). The welded vertex keeps its index, unused. A weld that
  /// splitting a vertex into one per fan would undo is not done (so
  /// repairing a repaired mesh mostly reports nothing: docs/design.md).
  std::vector<std::array<std::uint32_t, 2>> welded;
  std::vector<std::uint32_t> repeated_vertex_faces;  ///< dropped: a vertex twice (after welding)
  std::vector<std::uint32_t> duplicate_faces;  ///< dropped: the vertices of an earlier face
  std::vector<std::uint32_t> zero_area_faces;  ///< removed: zero area (collinear corners)
  std::vector<std::uint32_t> flipped_faces;    ///< reversed for a consistent orientation
  /// Edges (their two input vertices, smaller first) with more than two faces.
  std::vector<std::array<std::uint32_t, 2>> nonmanifold_edges;
  std::vector<std::uint32_t> detached_faces;  ///< faces detached at such an edge
  /// Edges (input vertices) cut open to make a non-orientable component
  /// orientable (a Moebius strip is cut along one edge).
  std::vector<std::array<std::uint32_t, 2>> cut_edges;
  /// Vertices split into one vertex per fan of faces (pinched, bow-tie, and
  /// the ends of detached or cut edges); the copies come after the input's.
  std::vector<std::uint32_t> split_vertices;
  std::vector<std::uint32_t> dropped_component_faces;  ///< with min_component_faces
  std::vector<std::uint32_t> removed_vertices;  ///< unused vertices removed (compact)
  /// Vertex attributes whose values differed between welded vertices (a
  /// seam or crease stored as coincident vertices): (name, output vertices
  /// where they met). Each such vertex keeps the values of the vertex it
  /// was welded into; the rest are lost (a weld_tolerance < 0 keeps them).
  std::vector<std::pair<std::string, std::size_t>> merged_attributes;
  /// Per output vertex: the input vertex it is (or is a copy of).
  std::vector<std::uint32_t> vertex_origin;
  /// Per output triangle: the input face it is (part of).
  std::vector<std::uint32_t> face_origin;
  std::size_t components = 0;         ///< connected components of the output
  std::size_t closed_components = 0;  ///< of them without boundary
  /// True if anything above changed the mesh.
  [[nodiscard]] bool changed() const;
};

/// The repaired mesh, its attributes and what was done.
struct RepairResult {
  IndexedMesh mesh;
  /// The input's attributes carried: vertex values follow vertex_origin
  /// (copies take their vertex's values, bit for bit), corner values and
  /// materials follow their faces' corners (a reversed face's corners are
  /// reversed with it; a polygon's triangles take its corners' entries).
  MeshAttributes attributes;
  RepairReport report;
};

/// Repairs `mesh` (whose `polygons`, if any, are stored as fans: see
/// PolygonFan). The output is a manifold, consistently oriented triangle
/// mesh (HalfedgeMesh::from_triangles accepts it) with no face of zero area,
/// or has no face at all when nothing was left. Input vertices keep their
/// indices and exact coordinates (unless options.compact); a vertex copy
/// has its vertex's exact coordinates.
/// \pre positions finite and every triangle index in range (what the
///   readers guarantee); polygons sorted by `first`, not overlapping, inside
///   `mesh.triangles`; attributes sized for the mesh.
/// \throws InputError if a precondition is violated.
RepairResult repair(const IndexedMesh& mesh, std::span<const PolygonFan> polygons = {},
                    const MeshAttributes& attributes = {}, const RepairOptions& options = {});

}  // namespace delmesh
