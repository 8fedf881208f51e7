#pragma once
// Wedges: at a vertex, the corners of its faces split into maximal runs of
// consecutive faces (clockwise around the vertex) not separated by a seam.
// Shared by seam detection, the carry and the kink rule of the overload.

#include <cstdint>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/mesh_attributes.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::attributes {

/// The corner index (0, 1, 2: position in face_vertices(face(h))) of tail(h),
/// for a halfedge h with a face.
inline int corner_of(const HalfedgeMesh& mesh, Halfedge h) {
  const Halfedge f0 = mesh.halfedge(mesh.face(h));
  if (h == f0) return 0;
  return h == mesh.next(f0) ? 1 : 2;
}

/// Corner c of face f is corner 3 f + c.
inline std::size_t corner_id(Face f, int c) { return 3 * static_cast<std::size_t>(f.idx()) + c; }

/// The wedges of every vertex.
struct Wedges {
  /// Vertex v's wedges are begin[v] .. begin[v + 1] - 1.
  std::vector<std::uint32_t> begin;
  /// Per wedge: the outgoing halfedge it starts at in clockwise order (a
  /// seam or the vertex's boundary halfedge), invalid for the one wedge of
  /// an interior vertex without seams.
  std::vector<Halfedge> start;
  /// Per wedge: its first face.
  std::vector<Face> first_face;
  /// Per corner (corner_id): its wedge.
  std::vector<std::uint32_t> of_corner;
  [[nodiscard]] std::uint32_t count(Vertex v) const { return begin[v.idx() + 1] - begin[v.idx()]; }
};

/// The wedges of `mesh` with `seam` (per edge) as separators.
Wedges find_wedges(const HalfedgeMesh& mesh, const std::vector<bool>& seam);

/// Throws InputError unless every attribute's size fits `mesh`.
void check_attribute_sizes(const HalfedgeMesh& mesh, const MeshAttributes& attributes);

/// seam_edges as a per-edge flag.
std::vector<bool> seam_flags(const HalfedgeMesh& mesh, const MeshAttributes& attributes);

/// The interior edges, not seams, whose two faces are coplanar (exact
/// orient3d, and not folded) but across which a texture-coordinate attribute
/// (per vertex or per corner) is not affine: the value at the fourth vertex
/// differs from the affine extension of the first face's by more than
/// 1e-12 (1 + the largest magnitude of the four). A planar flip there would
/// change the interpolated texture, so the overload fixes them with
/// preserve_geometry (docs/design.md, "Attributes through a run").
std::vector<Edge> texture_kinks(const HalfedgeMesh& mesh, const Positions& positions,
                                const MeshAttributes& attributes, const std::vector<bool>& seam);

}  // namespace delmesh::attributes
