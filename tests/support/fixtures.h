#pragma once
// Tiny hand-built meshes for unit tests, and a helper to build a
// HalfedgeMesh + positions from an IndexedMesh.

#include <filesystem>
#include <optional>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::test {

struct MeshWithPositions {
  HalfedgeMesh mesh;
  Positions positions;
};

/// Builds connectivity (throws like HalfedgeMesh::from_triangles).
MeshWithPositions build(const IndexedMesh& indexed);

/// Planar quad: triangles (0,1,2) and (1,0,3) sharing edge [0,1] from (-1,0)
/// to (1,0); vertices 2 and 3 at (0, +h) and (0, -h). h < 1: [0,1] is NLD.
IndexedMesh diamond(double h = 1.0);
/// A disk: centre vertex 0 and n rim vertices on the unit circle (z = 0).
IndexedMesh fan(int n);
/// Regular tetrahedron, outward oriented: every edge is LD (Figure 2b).
IndexedMesh regular_tetrahedron();
/// A flattened tetrahedron (vertex 3 just above the centre of triangle
/// 0,1,2): the edges of the base are NLD and unswappable; 4-exposed.
IndexedMesh flat_tetrahedron();
/// Octahedron with vertex 0 replaced by a valence-3 spike over one face
/// region: NLD edges at a valence-three vertex (3-exposed).
IndexedMesh spike();
/// A closed, long and thin triangular tube, coarsely sampled: every NLD edge
/// has an existing opposing edge and a 2-exposed swap tet (Figure 4a).
IndexedMesh thin_slab();
/// A single obtuse triangle (open, three boundary edges), obtuse at vertex 2.
IndexedMesh obtuse_triangle();
/// Four points of the Figure 1 cylinder quad: equal sides, the diagonal [u,v]
/// along the axis slightly longer; triangulated with [u, v] (NLD), open.
IndexedMesh cylinder_quad(double radius = 1.0, double l = 1.0, double eps = 0.01);

/// The diamond folded about [0,1]: vertices 2 and 3 at (0, +h, lift) and
/// (0, -h, lift). [0,1] is NLD iff h^2 + lift^2 < 1; the unit normals of the
/// two faces have dot product (h^2 - lift^2) / (h^2 + lift^2). lift = 0 is
/// diamond(h).
IndexedMesh folded_diamond(double h, double lift);
/// Obtuse isosceles triangle (-2,0,0), (2,0,0), (0,1,0), obtuse at vertex 2:
/// the bisector foot of its obtuse angle is the midpoint (0,0,0), where both
/// halves have exactly right angles.
IndexedMesh obtuse_isosceles_triangle();
/// A strip of 2n - 1 triangles between a bottom row (i, 0, 0), i = 0..n, and a
/// top row (i + 1/2, lift, 0), i = 0..n-1. lift = 0 puts every vertex on one
/// line (every face has zero area); a tiny lift gives needles, all proper.
IndexedMesh collinear_strip(int n, double lift = 0.0);
/// A closed double fan, far from Delaunay: n rim vertices at angle 2 pi i / n
/// and radius 1 + 0.3 frac(i phi) (z = 0), and two apexes, (0.1, 0, 0.001)
/// above (vertex n) and (0, 0.1, -0.001) below (vertex n + 1), each joined to
/// every rim edge. The thin faces' circumcentres lie many faces away, and a
/// straight walk to one goes round the apexes and from side to side across
/// the rim, as a billiard in the disc.
IndexedMesh double_fan(int n);

/// ../shared next to the source tree, or $DELMESH_SHARED; nullopt if absent.
std::optional<std::filesystem::path> shared_dir();

}  // namespace delmesh::test
