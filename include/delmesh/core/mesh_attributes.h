#pragma once
/// \file
/// MeshAttributes: what a mesh file carries besides positions and triangles
/// (normals, colours, texture coordinates, any other float channels, per
/// vertex or per face corner; materials), as readers return it, writers take
/// it and carry_attributes (delmesh/attributes/carry.h) moves it through a
/// make_delaunay run.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace delmesh {

/// What an attribute means: how it is interpolated and written back.
enum class AttributeKind : std::uint8_t {
  generic,   ///< any float channels (PLY `quality`, unknown properties)
  normal,    ///< 3 channels, renormalised after interpolation
  /// 3 or 4 channels (RGB or RGBA), clamped after interpolation to [0, 1]
  /// (float types) or to [0, max] of an integer type (uint8: 255).
  color,
  texcoord,  ///< 2 channels (u, v), or 3 (OBJ `vt u v w`)
};

/// How a channel was stored in the file, so that a writer gives it back in
/// the same type. Values are held as double whatever the type.
enum class ScalarType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// One attribute per vertex: `channels.size()` values per vertex, row-major.
struct VertexAttribute {
  /// Its name: "normal", "color", "texcoord", or the file's property name
  /// for a generic one (e.g. "quality").
  std::string name;
  AttributeKind kind = AttributeKind::generic;
  /// The file's name of each channel, in order (PLY: {"nx","ny","nz"},
  /// {"red","green","blue","alpha"}, {"u","v"}, {"quality"}; OBJ and OFF use
  /// the same names for what they store).
  std::vector<std::string> channels;
  ScalarType type = ScalarType::float64;
  /// Vertex i's value of channel c is values[i * channels.size() + c].
  std::vector<double> values;
  [[nodiscard]] std::size_t width() const { return channels.size(); }
};

/// One attribute per face corner, as OBJ `vt`/`vn` indices or PLY's face
/// `texcoord` lists store it: a table of values and, per face, the table
/// entry of each corner (in the face's vertex order). Where the corners of
/// the faces around a vertex use different entries with different values,
/// the attribute has a seam there (seam_edges, delmesh/attributes/carry.h).
struct CornerAttribute {
  std::string name;  ///< "texcoord" or "normal" (OBJ), "texcoord" (PLY)
  AttributeKind kind = AttributeKind::texcoord;
  std::vector<std::string> channels;  ///< e.g. {"u","v"}
  ScalarType type = ScalarType::float64;
  /// Entry j's value of channel c is values[j * channels.size() + c].
  std::vector<double> values;
  /// Per face: the table entries of its three corners.
  std::vector<std::array<std::uint32_t, 3>> corners;
  [[nodiscard]] std::size_t width() const { return channels.size(); }
  [[nodiscard]] std::size_t entries() const { return width() ? values.size() / width() : 0; }
};

/// A face with no material (face_material).
inline constexpr std::uint32_t kNoMaterial = std::numeric_limits<std::uint32_t>::max();

/// Everything a mesh carries besides positions and triangles. Empty vectors
/// mean "none"; a reader fills only what the file has.
struct MeshAttributes {
  std::vector<VertexAttribute> vertex;
  std::vector<CornerAttribute> corner;
  /// OBJ `usemtl` names, in order of first use.
  std::vector<std::string> materials;
  /// Per face: its index into `materials`, or kNoMaterial; empty when the
  /// file names no material.
  std::vector<std::uint32_t> face_material;
  /// OBJ `mtllib` file names, as written in the file.
  std::vector<std::string> material_libraries;
  /// PLY header `comment` and `obj_info` lines, whole ("comment TextureFile
  /// a.png"), in file order; the PLY writer writes them back, OBJ and OFF
  /// as `# ` comment lines, STL names them as dropped. Not counted by
  /// empty(): a mesh with
  /// nothing else takes make's plain path, and callers that write pass the
  /// attributes when comments() is non-empty too.
  std::vector<std::string> comments;

  [[nodiscard]] bool empty() const {
    return vertex.empty() && corner.empty() && face_material.empty() &&
           material_libraries.empty();
  }
};

}  // namespace delmesh
