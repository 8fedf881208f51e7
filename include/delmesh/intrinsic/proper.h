#pragma once
/// \file
/// Properness of a triangulation (Section 3.3) and, by Theorem 2, whether the
/// Voronoi diagram of the vertices is well formed.

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "delmesh/intrinsic/intrinsic_delaunay.h"

namespace delmesh {

/// The three criteria of a proper triangulation (Section 3.3), each with the
/// elements that violate it. For an intrinsic Delaunay triangulation whose
/// vertices are in general position (no ties), Theorem 2 reads them as the
/// Voronoi diagram not being well formed:
///  1. a triangle with a repeated vertex  <=> a Voronoi cell that is not a disk;
///  2. a vertex of valence below three    <=> a cell with fewer than three neighbours;
///  3. two vertices joined by two edges   <=> two cells meeting along two edges.
struct ProperReport {
  /// Criterion 1: faces whose three vertices are not distinct, as their vertices
  /// in orientation order, in face order.
  std::vector<std::array<Vertex, 3>> repeated_vertex_triangles;
  /// Criterion 2: interior vertices with valence 1 or 2 (a loop counts twice),
  /// in index order. Boundary vertices are exempt: their cells are cut by the
  /// boundary (a corner with a single triangle has valence 2 in any
  /// triangulation of a polygon). Isolated vertices are ignored.
  std::vector<Vertex> low_valence_vertices;
  /// Criterion 3: pairs {a, b}, a < b, of distinct vertices joined by more than
  /// one edge, sorted.
  std::vector<std::pair<Vertex, Vertex>> multi_edges;
  /// Interior edges whose Delaunay predicate intrinsic_delaunay_sign(tri, e)
  /// is exactly zero (cocircular; exact on the positions where the
  /// triangulation has them): the vertices are not in general position, the
  /// Delaunay triangulation is not unique and Theorem 2 does not apply as
  /// stated. In edge order.
  std::vector<Edge> ties;

  [[nodiscard]] bool is_proper() const {
    return repeated_vertex_triangles.empty() && low_valence_vertices.empty() && multi_edges.empty();
  }
  [[nodiscard]] bool is_general_position() const { return ties.empty(); }
};

/// Checks the three criteria and the ties. O(E log E).
ProperReport check_proper(const IntrinsicTriangulation& tri);

}  // namespace delmesh
