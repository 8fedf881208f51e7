#pragma once
/// \file
/// SurfacePoint: where a vertex that make_delaunay added lies, as weights on
/// earlier vertices (MakeDelaunayOptions::record_provenance).

#include <array>
#include <cstdint>

#include "delmesh/core/handles.h"

namespace delmesh {

/// Which operation made an added vertex.
enum class SplitKind : std::uint8_t {
  tetrefine,  ///< Algorithm 1's TetRefine (2-, 3- or 4-exposed swap tet)
  boundary,   ///< an obtuse boundary edge split (Definition 4), any mode
  /// A split of the geometry-preserving refinement on an edge that does not
  /// lie on the input: one made by a surface-moving swap (feature threshold
  /// or tolerance), or a side of a face such a swap made.
  feature,
  /// A split of the geometry-preserving refinement on the input surface: a
  /// crease, or an edge inside a region.
  preserve,
};

/// What a SurfacePoint's `from` and `weights` refer to.
enum class SurfacePointOn : std::uint8_t {
  /// An input face: `face`, `from` its corners in the input's order
  /// (HalfedgeMesh::face_vertices of the input), `weights` barycentric
  /// coordinates, each >= 0, summing to 1.
  input_face,
  /// An input edge [from[0], from[1]] (input vertices) at parameter
  /// t = weights[1] (weights[0] = 1 - t, weights[2] = 0).
  input_edge,
  /// The edge [from[0], from[1]] of the mesh as it was when the vertex was
  /// made, at parameter t = weights[1]. The surface had moved there (swap
  /// mode, or a surface-moving swap), so no input element is named. from[i]
  /// is an input vertex or a vertex whose record comes earlier in the list.
  current_edge,
};

/// Where an added vertex lies: its position is, to rounding,
/// sum_i weights[i] * position(from[i]) (unused entries: weight 0, invalid
/// vertex). Per-vertex data (UVs, normals, colours) is carried the same way:
/// sweep the records in order, setting value(vertex) = sum_i weights[i] *
/// value(from[i]); every `from` is an input vertex (same index in the output)
/// or the `vertex` of an earlier record.
struct SurfacePoint {
  /// Its index in the output mesh. A vertex removed by pruning that a later
  /// record refers to keeps its record, with an index at or above the
  /// output's vertex count (a scratch slot: size the sweep's array
  /// MakeDelaunayReport::output.vertices + MakeDelaunayReport::provenance_scratch).
  Vertex vertex;
  SplitKind kind = SplitKind::preserve;
  SurfacePointOn on = SurfacePointOn::input_face;
  Face face;  ///< the input face (SurfacePointOn::input_face), else invalid
  std::array<Vertex, 3> from{};
  std::array<double, 3> weights{};
};

/// Stable names for JSON: "tetrefine", "boundary", "feature", "preserve".
const char* to_string(SplitKind kind);

}  // namespace delmesh
