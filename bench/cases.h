#pragma once
// The meshes the benchmarks run on: every manifold mesh of the shared corpus
// and generated meshes of 10^4, 10^5 and 10^6 faces. Each is loaded (read or
// generated, then built) once, on first use, and cached for the whole run, so
// that the set-up never lands in a timed region and a --benchmark_filter that
// selects a few cases loads only those.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::bench {

/// One mesh to benchmark: a corpus file, or a generator family and size.
struct MeshCase {
  std::string name;              ///< "igea.ply", "coarse/knot_coarse.off", "torus-knot-1M"
  std::filesystem::path file;    ///< corpus file; empty for a generated mesh
  std::optional<Family> family;  ///< set for a generated mesh
  std::size_t target_faces = 0;  ///< generated meshes only
};

/// A case, loaded.
struct LoadedMesh {
  IndexedMesh soup;     ///< as read or generated
  HalfedgeMesh mesh;    ///< HalfedgeMesh::from_triangles(soup)
  Positions positions;  ///< soup.positions as VertexData
  /// Files holding the mesh, for the read benchmarks: the corpus file itself,
  /// or for a generated mesh an OBJ and a binary PLY written once to the
  /// scratch folder.
  std::vector<std::filesystem::path> files;
};

/// The shared folder: $DELMESH_SHARED if set, else the compiled-in default.
std::filesystem::path shared_dir();

/// Every manifold mesh under shared_dir()/meshes (sub-folders included, the
/// hand-made broken inputs in bad/ and the non-manifold cow.obj excluded),
/// sorted by name.
std::vector<MeshCase> corpus_cases();

/// The generated cases: each family in `families` at each size in `sizes`.
std::vector<MeshCase> generated_cases(const std::vector<Family>& families,
                                      const std::vector<std::size_t>& sizes);

/// Loads the case on first call and returns the cached result afterwards.
/// \throws whatever reading, generating or building throws (the caller turns
///   it into a skipped benchmark).
const LoadedMesh& load(const MeshCase& c);

/// A per-process scratch folder for written files, created on first use.
const std::filesystem::path& scratch_dir();
/// Removes the scratch folder and everything in it.
void remove_scratch_dir();

/// Size of a file in bytes, 0 if it cannot be read.
std::uintmax_t file_bytes(const std::filesystem::path& path);

}  // namespace delmesh::bench
