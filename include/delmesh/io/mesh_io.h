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
#include "delmesh/core/mesh_attributes.h"
#include "delmesh/repair/repair.h"

namespace delmesh {

/// A mesh file format.
enum class MeshFormat { obj, off, ply, stl };

/// The format named by the path's extension (.obj, .off, .ply, .stl, any case).
/// \throws InputError naming the path for any other extension.
MeshFormat format_from_path(const std::filesystem::path& path);

/// Lower-case name of a format ("obj", ...).
const char* to_string(MeshFormat format);

/// Options for reading.
struct ReadOptions {
  /// Keep faces of more than three vertices (OBJ, OFF, PLY) as fans of
  /// triangles listed in ReadResult::polygons, for repair()
  /// (delmesh/repair/repair.h). A face v0 .. v[n-1] becomes the triangles
  /// (v0, v[k], v[k+1]), k = 1 .. n-2, in place in the file's face order, and
  /// so does everything per face: corner attributes (fan triangle k takes the
  /// face's corners 0, k, k+1: OBJ vt/vn entries, the PLY face `texcoord` list,
  /// which has 2n values for such a face) and OBJ materials (every fan
  /// triangle gets the face's). The vertices are kept as read (a repeated one
  /// too); faces of fewer than three vertices are still errors. STL has only
  /// triangles. Default false: such a face is an InputError ("not a triangle
  /// mesh: face at line 10 has 4 vertices").
  bool polygons = false;
};

/// What a reader returns.
struct ReadResult {
  IndexedMesh mesh;
  /// With ReadOptions::polygons: each face of more than three vertices, as
  /// the fan of triangles it is stored as in mesh.triangles (see PolygonFan),
  /// in file order: sorted by `first`, disjoint, each of size >= 4 covering
  /// triangles [first, first + size - 2). Triangles of the file are not
  /// listed. Empty otherwise, and always for STL.
  std::vector<PolygonFan> polygons;
  MeshFormat format = MeshFormat::obj;
  /// What the file carries besides positions and triangles (see "Attributes"
  /// at read_mesh); empty for a file with none. Per-face data is indexed like
  /// mesh.triangles, per-vertex data like mesh.positions.
  MeshAttributes attributes;
  /// Non-fatal remarks (e.g. STL vertices welded, PLY properties skipped,
  /// attributes the reader does not keep: every one is named here).
  std::vector<std::string> warnings;
};

/// Reads a mesh file. Every face must be a triangle, unless
/// ReadOptions::polygons (then a polygon is kept as its fan of triangles and
/// listed in ReadResult::polygons; by default it is rejected, not
/// triangulated); coordinates must be finite; indices must be in range;
/// there must be at least one face. Vertices keep their file order, unused
/// ones included (STL: corners at equal positions, bit-identical or -0
/// against +0, are welded into the first one's coordinates, in order of first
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
///
/// Attributes (ReadResult::attributes; anything else a file carries is named
/// in a warning):
/// - OBJ: `vt u [v [w]]` and `vn x y z` with the face entries' texture and
///   normal indices (absolute or negative relative) become the corner
///   attributes "texcoord" (channels u, v[, w]; a missing v or w is 0) and
///   "normal" (nx, ny, nz), table = the vt/vn lines in file order. Either every
///   face gives such an index or none does: when only some faces do, that
///   corner attribute is dropped with a warning; a face whose corners mix is an
///   InputError, as is an index out of range. `mtllib` file names become
///   material_libraries, `usemtl` names materials and face_material (faces
///   before the first `usemtl`: kNoMaterial). `v x y z r g b [a]` gives the
///   vertex attribute "color" (red, green, blue[, alpha]), `v x y z w` the
///   generic "weight" (w), when every `v` line has the same count. Text
///   values are kept as float64. `g`, `o`, `s`, `l`, `p`, `vp` and free-form
///   statements are dropped with a warning.
/// - PLY: vertex properties nx ny nz ("normal"); red green blue [alpha], r g b
///   [a], diffuse_red diffuse_green diffuse_blue [diffuse_alpha] ("color");
///   u v, s t, texture_u texture_v, texcoord_u texcoord_v ("texcoord"); any
///   other scalar vertex property: a generic attribute named as the property.
///   A group whose properties have different types is read as generic ones.
///   Channels are named as the properties, type as declared (ScalarType). The
///   face list `texcoord` (6 values per triangle) is the corner attribute
///   "texcoord" whose face f uses entries 3f, 3f+1, 3f+2; another length is
///   an InputError (with ReadOptions::polygons: 2n values for a face of n
///   vertices, one entry per corner in file order). Other face properties
///   and elements: dropped, with a warning.
/// - In every format, an attribute with a non-finite value (NaN normals,
///   which some exporters write) is dropped, with a warning naming the first
///   such value; the mesh reads.
/// - OFF: the keyword's prefixes ST, C, N ([ST][C][N]OFF) give per vertex
///   line `x y z [nx ny nz] [r g b [a]] [s t]` ("normal", "color", "texcoord"
///   with channels u, v). Colours are 3 or 4 values, the same count on every
///   line (else InputError); integers 0..255 give type uint8, anything else
///   float64. Values after a face's indices (face colours) are dropped, with a
///   warning.
/// - STL: none; binary STL's per-facet attribute bytes (colours, in some
///   programs' files) are named in a warning when any is not 0, or the
///   header holds "COLOR=".
/// \throws IoError if the file cannot be read.
/// \throws InputError naming the file, the line (text) or element (binary) and
///   what is wrong, for any malformed content. Never crashes or hangs.
ReadResult read_mesh(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses a file already in memory; `name` is used in error messages. This is
/// what read_mesh calls, and what the fuzz target drives.
ReadResult read_mesh_from_memory(std::string_view data, MeshFormat format, const std::string& name,
                                 const ReadOptions& options = {});

/// Options for writing.
struct WriteOptions {
  bool ply_float = false;  ///< PLY: write float coordinates instead of double
  bool ply_ascii = false;  ///< PLY: ascii instead of binary little endian
  /// Replace a write-protected existing file too (OutputOptions::force).
  bool force = false;
  /// Attributes to write with the mesh, or none. Not owned; must outlive the
  /// call. Per-vertex values must have positions.size() rows, corner and
  /// face_material entries one per triangle (else InputError, nothing
  /// written). What the format cannot store is dropped and named in a
  /// returned warning:
  /// - OBJ: corner "texcoord"/"normal" as vt/vn lines and `f v/t/n` indices;
  ///   a vertex texcoord or normal (when there is no corner one of its kind)
  ///   as vt/vn with index = vertex index; a vertex colour (3 or 4 channels)
  ///   as `v x y z r g b [a]`; mtllib and usemtl lines (faces in their order,
  ///   a usemtl line where the material changes). Other attributes dropped.
  /// - PLY: every vertex attribute, one property per channel, named and typed
  ///   as the attribute says (integer types rounded and clamped, float32
  ///   rounded: a warning counts changed values); a corner "texcoord" of 2
  ///   channels as the face list `texcoord`. Materials and other corner
  ///   attributes dropped.
  /// - OFF: a vertex normal (3 channels), colour (3 or 4) and texcoord (2) as
  ///   NOFF/COFF/STOFF values; integer-typed colours are written as integers,
  ///   others with a decimal point. Corner attributes, materials and other
  ///   vertex attributes dropped.
  /// - STL: everything dropped.
  const MeshAttributes* attributes = nullptr;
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

/// What `a` holds, for a message: "vertex attribute 'color', corner attribute
/// 'texcoord', face materials (2 names), material libraries (1)"; empty if
/// nothing.
std::string describe_attributes(const MeshAttributes& a);

/// What stl_welded_vertices finds.
struct StlWelds {
  std::size_t merged = 0;    ///< vertices welded into an earlier one
  std::uint32_t first = 0;   ///< an example pair, if merged > 0:
  std::uint32_t second = 0;  ///< first < second, at one float point
};

/// How many vertices of a mesh written as STL come back merged into another:
/// STL has no vertex list, and readers (ours included) weld corners whose
/// float coordinates are equal (bit-identical, or -0 against +0), so distinct vertices that round to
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
