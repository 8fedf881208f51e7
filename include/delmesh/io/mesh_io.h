#pragma once
/// \file
/// Reading and writing triangle meshes: OBJ, OFF, PLY (ascii, binary little and
/// big endian) and STL (ascii and binary). The format comes from the file
/// extension, case-insensitive.

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"

namespace delmesh {

/// A mesh file format.
enum class MeshFormat { obj, off, ply, stl };

/// The format named by the path's extension (.obj, .off, .ply, .stl, any case).
/// \throws InputError naming the path for any other extension.
MeshFormat format_from_path(const std::filesystem::path& path);

/// Lower-case name of a format ("obj", ...).
const char* to_string(MeshFormat format);

/// What a reader returns.
struct ReadResult {
  IndexedMesh mesh;
  MeshFormat format = MeshFormat::obj;
  /// Non-fatal remarks (e.g. STL vertices welded, PLY properties skipped).
  std::vector<std::string> warnings;
};

/// Reads a mesh file. Every face must be a triangle (polygons are rejected,
/// not triangulated); coordinates must be finite; indices must be in range;
/// there must be at least one face. Vertices keep their file order, unused
/// ones included (STL: bit-identical corners are welded, in order of first
/// appearance). Topological defects (non-manifold, badly oriented, repeated
/// indices) are not checked here: see HalfedgeMesh::from_triangles.
///
/// Formats: OBJ `v`/`f` lines (`f a`, `a/b`, `a//c`, `a/b/c`, negative
/// relative indices; other statements skipped); OFF with optional keyword,
/// comments, blank lines and extra per-line values; PLY ascii and binary
/// (either byte order) with any scalar types, faces from `face`
/// (`vertex_indices` or `vertex_index`) and/or `tristrips` (-1 restarts),
/// other properties and elements skipped; STL ascii or binary, told apart by
/// the binary size 84 + 50 n.
/// \throws IoError if the file cannot be read.
/// \throws InputError naming the file, the line (text) or element (binary) and
///   what is wrong, for any malformed content. Never crashes or hangs.
ReadResult read_mesh(const std::filesystem::path& path);

/// Parses a file already in memory; `name` is used in error messages. This is
/// what read_mesh calls, and what the fuzz target drives.
ReadResult read_mesh_from_memory(std::string_view data, MeshFormat format, const std::string& name);

/// Options for writing.
struct WriteOptions {
  bool ply_float = false;  ///< PLY: write float coordinates instead of double
  bool ply_ascii = false;  ///< PLY: ascii instead of binary little endian
  /// Replace a write-protected existing file too (OutputOptions::force).
  bool force = false;
};

/// Writes the mesh in the format given by the path's extension. Text formats
/// print each coordinate in the shortest form that reads back to the same
/// double; PLY writes doubles unless ply_float. The path is written by
/// write_file_atomically: a regular file goes to a temporary file in the
/// target folder, renamed, so a failed write leaves no partial file; a device,
/// FIFO or socket is written in place; a directory, a dangling link or a
/// write-protected file (without `force`) is refused.
/// Every vertex is written, referenced or not, so vertex i in memory is
/// vertex i in the file; STL, which has no shared vertices, is the exception.
/// STL is binary, with float coordinates.
/// \returns warnings, e.g. that STL stores float coordinates only.
/// \throws IoError if the file cannot be written (see write_file_atomically),
///   InputError for a refused path (see classify_output_path), an unknown extension, a triangle
///   index out of range, or (STL, PLY with ply_float) a coordinate outside the float range. Nothing
///   is written then.
std::vector<std::string> write_mesh(const std::filesystem::path& path,
                                    std::span<const Vec3> positions,
                                    std::span<const Triangle> triangles,
                                    const WriteOptions& options = {});

/// Writes a halfedge mesh: the same file as
/// write_mesh(path, positions, mesh.triangles(), options), read from the mesh
/// in place, without building the face list (less peak memory).
/// \pre `mesh` is valid (HalfedgeMesh::validate()).
/// \throws InputError if positions.size() != mesh.num_vertices(), and as
///   the overload above.
std::vector<std::string> write_mesh(const std::filesystem::path& path, const HalfedgeMesh& mesh,
                                    std::span<const Vec3> positions,
                                    const WriteOptions& options = {});

/// Writes the mesh to a stream (e.g. standard output) in `format`: the bytes
/// write_mesh writes to a file, without the temporary file. Whether they got
/// there is the stream's state (and `force` means nothing here).
/// \throws InputError as write_mesh, before anything is written.
std::vector<std::string> write_mesh(std::ostream& out, MeshFormat format,
                                    std::span<const Vec3> positions,
                                    std::span<const Triangle> triangles,
                                    const WriteOptions& options = {});

/// Same, from a halfedge mesh, as the path overload above.
/// \throws InputError if positions.size() != mesh.num_vertices(), and as
///   the overload above.
std::vector<std::string> write_mesh(std::ostream& out, MeshFormat format, const HalfedgeMesh& mesh,
                                    std::span<const Vec3> positions,
                                    const WriteOptions& options = {});

/// What stl_welded_vertices finds.
struct StlWelds {
  std::size_t merged = 0;    ///< vertices welded into an earlier one
  std::uint32_t first = 0;   ///< an example pair, if merged > 0:
  std::uint32_t second = 0;  ///< first < second, at one float point
};

/// How many vertices of a mesh written as STL come back merged into another:
/// STL has no vertex list, and readers (ours included) weld corners whose
/// float coordinates are bit-identical, so distinct vertices that round to
/// one float point become one (the mesh read back may not be manifold).
/// Only vertices that some face uses count. O(V log V).
/// \throws InputError if a triangle uses a vertex index out of range.
StlWelds stl_welded_vertices(std::span<const Vec3> positions, std::span<const Triangle> triangles);

/// Serializes to memory (what write_mesh writes to the file).
/// \throws InputError as write_mesh does.
std::string write_mesh_to_memory(MeshFormat format, std::span<const Vec3> positions,
                                 std::span<const Triangle> triangles,
                                 const WriteOptions& options = {});

}  // namespace delmesh
