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

/// Two triangles (0,1,2), (1,0,3) sharing edge [0,1] in the z = 0 plane.
/// `apex` moves vertices 2 and 3 along y: small apex -> edge [0,1] is NLD.
IndexedMesh diamond(double apex_height = 1.0);
/// A closed fan: a pyramid with an n-gon base? No: a disk fan of n triangles
/// around a centre vertex 0, rim vertices 1..n on the unit circle.
IndexedMesh fan(int n);
/// Regular tetrahedron, outward oriented.
IndexedMesh regular_tetrahedron();
/// A flattened (irregular) tetrahedron whose edge [0,1] is NLD: 4-exposed.
IndexedMesh flat_tetrahedron();
/// Octahedron with one vertex pulled out into a valence-3 spike: the spike's
/// edges are 3-exposed NLD.
IndexedMesh spike();
/// Long thin closed slab (triangular prism, coarsely sampled) with 2-exposed
/// NLD edges.
IndexedMesh thin_slab();
/// A single obtuse triangle (open, three boundary edges).
IndexedMesh obtuse_triangle();

/// ../shared next to the source tree, or $DELMESH_SHARED; nullopt if absent.
std::optional<std::filesystem::path> shared_dir();

}  // namespace delmesh::test
