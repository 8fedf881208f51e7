// ReadOptions::polygons: a face of n > 3 vertices is read as its fan
// (v0, v[k], v[k+1]), k = 1 .. n-2, with a PolygonFan {first triangle, n};
// per-face data (OBJ vt/vn entries, materials, PLY face texcoords) follows the
// fan. Without the option such a face is the InputError it always was.
// Expected fans are worked out by hand from the file texts below.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/io/mesh_io.h"
#include "io/io_test_util.h"

namespace delmesh {
namespace {

using io_test::Bytes;

constexpr ReadOptions kPolygons{.polygons = true};
constexpr MeshFormat kPly = MeshFormat::ply;

ReadResult read(const std::string& data, MeshFormat format,
                const ReadOptions& options = kPolygons) {
  return read_mesh_from_memory(data, format, "test", options);
}

// The InputError message of reading `data`, or "" if it reads.
std::string error_of(const std::string& data, MeshFormat format, const ReadOptions& options) {
  try {
    read(data, format, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using Fans = std::vector<std::pair<std::uint32_t, std::uint32_t>>;  // (first, size)

Fans fans_of(const ReadResult& r) {
  Fans fans;
  for (const PolygonFan& p : r.polygons) fans.emplace_back(p.first, p.size);
  return fans;
}

const CornerAttribute* corner(const ReadResult& r, const std::string& name) {
  for (const CornerAttribute& c : r.attributes.corner)
    if (c.name == name) return &c;
  return nullptr;
}

// The mixed mesh: a triangle, a quad, a pentagon and a triangle, over seven
// vertices (0-based in the comments):
//   f 1 2 3        -> T0 (0,1,2)
//   f 2 5 6 3      -> T1 (1,4,5), T2 (1,5,2)             fan {1, 4}
//   f 4 3 6 7 1    -> T3 (3,2,5), T4 (3,5,6), T5 (3,6,0) fan {3, 5}
//   f 1 3 4        -> T6 (0,2,3)
const std::vector<Triangle> kMixedTriangles = {{0, 1, 2}, {1, 4, 5}, {1, 5, 2}, {3, 2, 5},
                                               {3, 5, 6}, {3, 6, 0}, {0, 2, 3}};
const Fans kMixedFans = {{1, 4}, {3, 5}};
const std::vector<std::vector<std::uint32_t>> kMixedFaces = {
    {0, 1, 2}, {1, 4, 5, 2}, {3, 2, 5, 6, 0}, {0, 2, 3}};
const std::vector<Vec3> kMixedPositions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0),
                                           Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(2, 1, 0),
                                           Vec3(0.5, 2, 0)};

const std::string kMixedVertices =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 0.5 2 0\n";
const std::string kMixedObj = kMixedVertices +
                              "f 1 2 3\n"
                              "f 2 5 6 3\n"  // line 9
                              "f 4 3 6 7 1\n"
                              "f 1 3 4\n";
const std::string kMixedOff =
    "OFF\n7 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n0.5 2 0\n"
    "3 0 1 2\n"
    "4 1 4 5 2\n"  // line 11
    "5 3 2 5 6 0\n"
    "3 0 2 3\n";
const std::string kPlyVertexLines = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n0.5 2 0\n";
const std::string kMixedPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n" +
    kPlyVertexLines +
    "3 0 1 2\n"
    "4 1 4 5 2\n"  // line 18
    "5 3 2 5 6 0\n"
    "3 0 2 3\n";

void expect_mixed(const ReadResult& r) {
  EXPECT_EQ(r.mesh.positions.size(), 7u);
  EXPECT_EQ(r.mesh.triangles, kMixedTriangles);
  EXPECT_EQ(fans_of(r), kMixedFans);
}

// The mixed mesh as binary PLY, list count type C and index type I; with
// `texcoord` a face list `texcoord` (float) before or after the indices,
// whose corner c of face f is (10 f + c, -(10 f + c)).
enum class Texcoord { none, before, after };

template <class C, class I>
std::string mixed_binary_ply(bool big, const char* count_name, const char* index_name,
                             Texcoord texcoord = Texcoord::none) {
  const std::string tex_line = "property list uchar float texcoord\n";
  const std::string index_line =
      std::string("property list ") + count_name + " " + index_name + " vertex_indices\n";
  Bytes b(big);
  b.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 4\n" +
         (texcoord == Texcoord::before ? tex_line : "") + index_line +
         (texcoord == Texcoord::after ? tex_line : "") + "end_header\n");
  for (const Vec3& p : kMixedPositions)
    for (int k = 0; k < 3; ++k) b.put(static_cast<float>(p[k]));
  for (std::size_t f = 0; f < kMixedFaces.size(); ++f) {
    const auto& face = kMixedFaces[f];
    const auto put_texcoord = [&] {
      b.put(static_cast<std::uint8_t>(2 * face.size()));
      for (std::size_t c = 0; c < face.size(); ++c) {
        b.put(static_cast<float>(10 * f + c));
        b.put(-static_cast<float>(10 * f + c));
      }
    };
    if (texcoord == Texcoord::before) put_texcoord();
    b.put(static_cast<C>(face.size()));
    for (const std::uint32_t v : face) b.put(static_cast<I>(v));
    if (texcoord == Texcoord::after) put_texcoord();
  }
  return b.data;
}

// The u of each triangle corner of the mixed mesh with the texcoords above:
// fan triangle k of face f has corners 0, k, k+1 of f.
const std::vector<std::array<double, 3>> kMixedTexcoordU = {
    {0, 1, 2}, {10, 11, 12}, {10, 12, 13}, {20, 21, 22}, {20, 22, 23}, {20, 23, 24}, {30, 31, 32}};

void expect_mixed_texcoords(const ReadResult& r) {
  const CornerAttribute* t = corner(r, "texcoord");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->width(), 2u);
  ASSERT_EQ(t->corners.size(), r.mesh.triangles.size());
  for (std::size_t f = 0; f < t->corners.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t e = t->corners[f][k];
      ASSERT_LT(2 * e + 1, t->values.size());
      EXPECT_EQ(t->values[2 * e], kMixedTexcoordU[f][k]) << "triangle " << f << " corner " << k;
      EXPECT_EQ(t->values[2 * e + 1], -kMixedTexcoordU[f][k])
          << "triangle " << f << " corner " << k;
    }
  }
}

// --- the default refuses, with the message it always had ---------------------

TEST(Polygons, DefaultStillRefusesWithTheSameMessage) {
  for (const ReadOptions& options : {ReadOptions{}, ReadOptions{.polygons = false}}) {
    EXPECT_EQ(error_of(kMixedObj, MeshFormat::obj, options),
              "test:9: not a triangle mesh: face at line 9 has 4 vertices");
    EXPECT_EQ(error_of(kMixedOff, MeshFormat::off, options),
              "test:11: not a triangle mesh: face at line 11 has 4 vertices");
    EXPECT_EQ(error_of(kMixedPlyAscii, MeshFormat::ply, options),
              "test:18: not a triangle mesh: face at line 18 has 4 vertices");
    for (const bool big : {false, true}) {
      EXPECT_EQ(error_of(mixed_binary_ply<std::uint8_t, std::int32_t>(big, "uchar", "int"),
                         MeshFormat::ply, options),
                "test: element face 1: not a triangle mesh: face has 4 vertices (elements "
                "counting from 0)");
    }
  }
}

// --- every format -----------------------------------------------------------

TEST(Polygons, ObjMixedFacesInFileOrder) { expect_mixed(read(kMixedObj, MeshFormat::obj)); }

TEST(Polygons, OffMixedFacesInFileOrder) {
  const ReadResult r = read(kMixedOff, MeshFormat::off);
  expect_mixed(r);
  EXPECT_EQ(r.mesh.positions, kMixedPositions);
}

TEST(Polygons, PlyAsciiMixedFacesInFileOrder) {
  expect_mixed(read(kMixedPlyAscii, MeshFormat::ply));
}

TEST(Polygons, PlyBinaryEveryCountTypeAndByteOrder) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    expect_mixed(read(mixed_binary_ply<std::uint8_t, std::int32_t>(big, "uchar", "int"), kPly));
    expect_mixed(read(mixed_binary_ply<std::int32_t, std::int32_t>(big, "int", "int"), kPly));
    expect_mixed(read(mixed_binary_ply<std::uint32_t, std::uint32_t>(big, "uint", "uint"), kPly));
    expect_mixed(read(mixed_binary_ply<std::uint16_t, std::uint8_t>(big, "ushort", "uchar"), kPly));
    expect_mixed(read(mixed_binary_ply<std::int8_t, std::int16_t>(big, "char", "short"), kPly));
  }
}

TEST(Polygons, PlyVertexIndexListName) {
  std::string ply = kMixedPlyAscii;
  ply.replace(ply.find("vertex_indices"), 14, "vertex_index");
  expect_mixed(read(ply, MeshFormat::ply));
}

TEST(Polygons, TrianglesOnlyGiveNoFansAndTheDefaultResult) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                          "usemtl m\nf 1/1 3/3 2/2\nf 1/1 2/2 4/3\nf 2/1 3/2 4/3\nf 1/1 4/2 3/3\n";
  const ReadResult with = read(obj, MeshFormat::obj);
  const ReadResult without = read(obj, MeshFormat::obj, {});
  EXPECT_TRUE(with.polygons.empty());
  EXPECT_EQ(with.mesh.triangles, without.mesh.triangles);
  EXPECT_EQ(with.attributes.face_material, without.attributes.face_material);
  ASSERT_NE(corner(with, "texcoord"), nullptr);
  EXPECT_EQ(corner(with, "texcoord")->corners, corner(without, "texcoord")->corners);
}

TEST(Polygons, StlHasNone) {
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  const ReadResult r = read(stl, MeshFormat::stl);
  EXPECT_EQ(r.mesh.triangles.size(), 1u);
  EXPECT_TRUE(r.polygons.empty());
}

// --- OBJ face forms and corner attributes -------------------------------------

// A quad over v 1..4 with vt given reversed (4 3 2 1) and vn rotated
// (2 3 4 1): the fan is (0,1,2), (0,2,3); its texcoord entries (3,2,1),
// (3,1,0); its normal entries (1,2,3), (1,3,0).
const std::string kQuadTables =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\nvn 0 1 0\nvn 1 0 0\nvn 0 0 -1\n";
const std::vector<Triangle> kQuadFan = {{0, 1, 2}, {0, 2, 3}};
const std::vector<std::array<std::uint32_t, 3>> kQuadTexcoords = {{3, 2, 1}, {3, 1, 0}};
const std::vector<std::array<std::uint32_t, 3>> kQuadNormals = {{1, 2, 3}, {1, 3, 0}};

TEST(Polygons, ObjEveryFaceForm) {
  struct Form {
    const char* face;
    bool texcoords, normals;
  };
  for (const Form& form : {Form{"f 1 2 3 4\n", false, false},
                           Form{"f 1/4 2/3 3/2 4/1\n", true, false},
                           Form{"f 1//2 2//3 3//4 4//1\n", false, true},
                           Form{"f 1/4/2 2/3/3 3/2/4 4/1/1\n", true, true},
                           Form{"f -4/-1/-3 -3/-2/-2 -2/-3/-1 -1/-4/-4\n", true, true}}) {
    SCOPED_TRACE(form.face);
    const ReadResult r = read(kQuadTables + form.face, MeshFormat::obj);
    EXPECT_EQ(r.mesh.triangles, kQuadFan);
    EXPECT_EQ(fans_of(r), (Fans{{0, 4}}));
    const CornerAttribute* t = corner(r, "texcoord");
    const CornerAttribute* n = corner(r, "normal");
    ASSERT_EQ(t != nullptr, form.texcoords);
    ASSERT_EQ(n != nullptr, form.normals);
    if (t != nullptr) {
      EXPECT_EQ(t->corners, kQuadTexcoords);
      EXPECT_EQ(t->values.size(), 4 * t->width());  // the table: the 4 vt lines
    }
    if (n != nullptr) {
      EXPECT_EQ(n->corners, kQuadNormals);
    }
  }
}

TEST(Polygons, ObjCornerAttributesFollowTheFans) {
  // The mixed mesh with vt given as 8 - v (7 vt lines) and vn as the corner's
  // position in its face (5 vn lines): texcoord entries are 6 - v (0-based),
  // normal entries the fan's corner positions (0, k, k+1).
  std::string obj = kMixedVertices;
  for (int i = 0; i < 7; ++i) obj += "vt " + std::to_string(i) + " 0.5\n";
  for (int i = 0; i < 5; ++i) obj += "vn 0 0 " + std::to_string(i + 1) + "\n";
  obj += "f 1/7/1 2/6/2 3/5/3\n"
         "f 2/6/1 5/3/2 6/2/3 3/5/4\n"
         "f 4/4/1 3/5/2 6/2/3 7/1/4 1/7/5\n"
         "f 1/7/1 3/5/2 4/4/3\n";
  const ReadResult r = read(obj, MeshFormat::obj);
  expect_mixed(r);
  const CornerAttribute* t = corner(r, "texcoord");
  const CornerAttribute* n = corner(r, "normal");
  ASSERT_NE(t, nullptr);
  ASSERT_NE(n, nullptr);
  const std::vector<std::array<std::uint32_t, 3>> texcoords = {
      {6, 5, 4}, {5, 2, 1}, {5, 1, 4}, {3, 4, 1}, {3, 1, 0}, {3, 0, 6}, {6, 4, 3}};
  const std::vector<std::array<std::uint32_t, 3>> normals = {
      {0, 1, 2}, {0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 1, 2}};
  EXPECT_EQ(t->corners, texcoords);
  EXPECT_EQ(n->corners, normals);
}

TEST(Polygons, ObjMaterialsFollowTheFans) {
  // The quad before any usemtl has no material; then a, then b.
  const std::string obj = kMixedVertices +
                          "f 2 5 6 3\n"
                          "usemtl a\n"
                          "f 1 2 3\n"
                          "f 4 3 6 7 1\n"
                          "usemtl b\n"
                          "f 1 3 4\n"
                          "f 2 5 6 3\n";
  const ReadResult r = read(obj, MeshFormat::obj);
  EXPECT_EQ(fans_of(r), (Fans{{0, 4}, {3, 5}, {7, 4}}));
  ASSERT_EQ(r.attributes.materials, (std::vector<std::string>{"a", "b"}));
  const std::vector<std::uint32_t> expected = {kNoMaterial, kNoMaterial, 0, 0, 0, 0, 1, 1, 1};
  EXPECT_EQ(r.attributes.face_material, expected);
}

TEST(Polygons, ObjCornersGivenBySomeFacesAreCountedAsFaces) {
  // A quad with texture indices, then a triangle without: the warning counts
  // faces of the file (1 and 1), not fan triangles.
  const ReadResult r = read(kQuadTables + "f 1/4 2/3 3/2 4/1\nf 1 2 3\n", MeshFormat::obj);
  EXPECT_EQ(corner(r, "texcoord"), nullptr);
  bool warned = false;
  for (const std::string& w : r.warnings)
    warned = warned || w.find("1 faces give them but 1 do not") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Polygons, ObjChecksStayAsTheyAre) {
  // A corner without a texture index among corners with one.
  EXPECT_NE(error_of(kQuadTables + "f 1/1 2/2 3 4/4\n", MeshFormat::obj, kPolygons)
                .find("gives a texture index for some corners only"),
            std::string::npos);
  // An index out of range in the fourth corner.
  EXPECT_EQ(error_of(kQuadTables + "f 1 2 3 9\n", MeshFormat::obj, kPolygons),
            "test:13: vertex index 9 is out of range (OBJ counts from 1): the file has 4 vertices");
  // A forward reference is fine when the vertex comes later.
  const ReadResult r = read("f 1 2 3 4\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n", MeshFormat::obj);
  EXPECT_EQ(r.mesh.triangles, kQuadFan);
  // Fewer than three vertices.
  EXPECT_EQ(error_of(kQuadTables + "f 1 2\n", MeshFormat::obj, kPolygons),
            "test:13: face at line 13 has 2 vertices; a face needs 3");
}

// --- PLY face texcoords -------------------------------------------------------

TEST(Polygons, PlyAsciiTexcoordsFollowTheFans) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n" +
      kPlyVertexLines;
  for (std::size_t f = 0; f < kMixedFaces.size(); ++f) {
    std::string line = std::to_string(kMixedFaces[f].size());
    for (const std::uint32_t v : kMixedFaces[f]) line += " " + std::to_string(v);
    line += " " + std::to_string(2 * kMixedFaces[f].size());
    for (std::size_t c = 0; c < kMixedFaces[f].size(); ++c)
      line += " " + std::to_string(10 * f + c) + " -" + std::to_string(10 * f + c);
    ply += line + "\n";
  }
  const ReadResult r = read(ply, MeshFormat::ply);
  expect_mixed(r);
  expect_mixed_texcoords(r);
}

TEST(Polygons, PlyBinaryTexcoordsFollowTheFans) {
  for (const bool big : {false, true}) {
    for (const Texcoord where : {Texcoord::before, Texcoord::after}) {
      SCOPED_TRACE(::testing::Message() << (big ? "big" : "little") << " endian, texcoord "
                                        << (where == Texcoord::before ? "before" : "after"));
      const ReadResult r =
          read(mixed_binary_ply<std::uint8_t, std::int32_t>(big, "uchar", "int", where), kPly);
      expect_mixed(r);
      expect_mixed_texcoords(r);
      const ReadResult i =
          read(mixed_binary_ply<std::int32_t, std::uint32_t>(big, "int", "uint", where), kPly);
      expect_mixed(i);
      expect_mixed_texcoords(i);
    }
  }
}

TEST(Polygons, PlyTexcoordOfTheWrongLength) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  // A quad needs 8 values; 6 (a triangle's) is an error.
  EXPECT_EQ(error_of(head + "4 0 1 2 3 6 0 0 1 0 1 1\n", MeshFormat::ply, kPolygons),
            "test: element face 0: texcoord list of 6 values: a face of 4 vertices needs 8 (u v "
            "per corner) (elements counting from 0)");
  const ReadResult r = read(head + "4 0 1 2 3 8 0 0 1 0 1 1 0 1\n", MeshFormat::ply);
  EXPECT_EQ(r.mesh.triangles, kQuadFan);
  ASSERT_NE(corner(r, "texcoord"), nullptr);
  EXPECT_EQ(corner(r, "texcoord")->corners,
            (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

// --- repeated vertices, large polygons, hostile counts -------------------------

TEST(Polygons, RepeatedVerticesAreKeptAsRead) {
  // f 1 2 2 3: the fan (0,1,1), (0,1,2); repair() drops the degenerate one.
  const ReadResult obj = read("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 2 3\n", MeshFormat::obj);
  const std::vector<Triangle> fan = {{0, 1, 1}, {0, 1, 2}};
  EXPECT_EQ(obj.mesh.triangles, fan);
  EXPECT_EQ(fans_of(obj), (Fans{{0, 4}}));
  const ReadResult off = read("OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n4 0 1 1 2\n", MeshFormat::off);
  EXPECT_EQ(off.mesh.triangles, fan);
  EXPECT_EQ(fans_of(off), (Fans{{0, 4}}));
}

TEST(Polygons, LargePolygonInEveryFormat) {
  constexpr std::uint32_t n = 5000;
  std::string obj, off = "OFF\n" + std::to_string(n) + " 1 0\n";
  std::string ply_head = "ply\nformat binary_big_endian 1.0\nelement vertex " + std::to_string(n) +
                         "\nproperty double x\nproperty double y\nproperty double z\n"
                         "element face 1\nproperty list int int vertex_indices\nend_header\n";
  Bytes ply(true);
  ply.text(ply_head);
  std::string obj_face = "f", off_face = std::to_string(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const std::string xyz = std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0";
    obj += "v " + xyz + "\n";
    off += xyz + "\n";
    obj_face += " " + std::to_string(i + 1);
    off_face += " " + std::to_string(i);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    ply.put(std::cos(a)).put(std::sin(a)).put(0.0);
  }
  ply.put(static_cast<std::int32_t>(n));
  for (std::uint32_t i = 0; i < n; ++i) ply.put(static_cast<std::int32_t>(i));
  for (const auto& [data, format] : {std::pair{obj + obj_face + "\n", MeshFormat::obj},
                                     std::pair{off + off_face + "\n", MeshFormat::off},
                                     std::pair{ply.data, MeshFormat::ply}}) {
    SCOPED_TRACE(to_string(format));
    const ReadResult r = read(data, format);
    ASSERT_EQ(r.mesh.triangles.size(), n - 2);
    for (std::uint32_t k = 0; k + 2 < n; ++k)
      ASSERT_EQ(r.mesh.triangles[k], (Triangle{0, k + 1, k + 2})) << "fan triangle " << k;
    EXPECT_EQ(fans_of(r), (Fans{{0, n}}));
  }
}

TEST(Polygons, HostileCountsAreErrorsNotAllocations) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n";
  // More vertices than a PolygonFan can count, and more than the file holds.
  EXPECT_NE(error_of(off + "5000000000 0 1 2\n", MeshFormat::off, kPolygons).find("5000000000"),
            std::string::npos);
  EXPECT_EQ(error_of(off + "4000000000 0 1 2\n", MeshFormat::off, kPolygons),
            "test:6: line ends where a vertex index was expected");
  EXPECT_EQ(error_of(off + "4000000000 0 1 2", MeshFormat::off, kPolygons),
            "test:6: truncated: header promises 1 faces, file ends in face 0 (counting from 0)");
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n";
  EXPECT_NE(error_of(ply + "4000000000 0 1 2\n", MeshFormat::ply, kPolygons).find("truncated"),
            std::string::npos);
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\n"
         "property list uint int vertex_indices\nend_header\n");
  for (int i = 0; i < 9; ++i) b.put(0.0f);
  b.put(std::uint32_t{4000000000u}).put(0).put(1).put(2);
  EXPECT_NE(error_of(b.data, MeshFormat::ply, kPolygons).find("truncated"), std::string::npos);
  // Fewer than three stays an error in every format.
  EXPECT_EQ(error_of(off + "2 0 1\n", MeshFormat::off, kPolygons),
            "test:6: face at line 6 has 2 vertices; a face needs 3");
  EXPECT_EQ(error_of(ply + "2 0 1\n", MeshFormat::ply, kPolygons),
            "test:13: face at line 13 has 2 vertices; a face needs 3");
}

TEST(Polygons, OffChecksStayAsTheyAre) {
  const std::string off = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  EXPECT_NE(error_of(off + "4 0 1 2 4\n", MeshFormat::off, kPolygons)
                .find("vertex index 4 is out of range"),
            std::string::npos);
  EXPECT_EQ(error_of(off + "4 0 1 2\n", MeshFormat::off, kPolygons),
            "test:7: line ends where a vertex index was expected");
  // Values after the indices (a face colour) are dropped with a warning, as for triangles.
  const ReadResult r = read(off + "4 0 1 2 3 255 0 0\n", MeshFormat::off);
  EXPECT_EQ(r.mesh.triangles, kQuadFan);
  EXPECT_FALSE(r.warnings.empty());
}

// --- the shared corpus ----------------------------------------------------------

std::filesystem::path bad_meshes_or_skip() {
  const auto shared = io_test::shared_dir();
  if (!shared || !std::filesystem::is_directory(*shared / "meshes" / "bad")) return {};
  return *shared / "meshes" / "bad";
}

// Every directed edge of the triangles has its reverse exactly once: the
// fans of a closed, consistently oriented polygon mesh close up.
void expect_closed_and_oriented(const std::vector<Triangle>& triangles) {
  std::multiset<std::pair<std::uint32_t, std::uint32_t>> directed;
  for (const Triangle& t : triangles)
    for (std::size_t k = 0; k < 3; ++k) directed.emplace(t[k], t[(k + 1) % 3]);
  for (const auto& [a, b] : directed) {
    EXPECT_EQ(directed.count({a, b}), 1u) << a << "->" << b;
    EXPECT_EQ(directed.count({b, a}), 1u) << b << "->" << a;
  }
}

TEST(Polygons, CorpusQuadCubes) {
  const std::filesystem::path dir = bad_meshes_or_skip();
  if (dir.empty()) GTEST_SKIP() << "shared/meshes/bad not found (set DELMESH_SHARED)";
  // f 1 4 3 2 / 5 6 7 8 / 1 2 6 5 / 2 3 7 6 / 3 4 8 7 / 4 1 5 8 (the OFF
  // file lists the same faces 0-based).
  const std::vector<Triangle> triangles = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7},
                                           {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                                           {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (const char* file : {"quad_mesh_cube.obj", "quad_mesh_cube.off"}) {
    SCOPED_TRACE(file);
    const ReadResult r = read_mesh(dir / file, kPolygons);
    EXPECT_EQ(r.mesh.positions.size(), 8u);
    EXPECT_EQ(r.mesh.triangles, triangles);
    EXPECT_EQ(fans_of(r), (Fans{{0, 4}, {2, 4}, {4, 4}, {6, 4}, {8, 4}, {10, 4}}));
    expect_closed_and_oriented(r.mesh.triangles);
  }
}

TEST(Polygons, CorpusMixedPrism) {
  const std::filesystem::path dir = bad_meshes_or_skip();
  if (dir.empty()) GTEST_SKIP() << "shared/meshes/bad not found (set DELMESH_SHARED)";
  // f 5 4 3 2 1, then the quads 1 2 7 6, 2 3 8 7, 3 4 9 8, 4 5 10 9,
  // 5 1 6 10, then the triangles 6 7 8, 6 8 9, 6 9 10.
  const std::vector<Triangle> triangles = {
      {4, 3, 2}, {4, 2, 1}, {4, 1, 0},                         // pentagon
      {0, 1, 6}, {0, 6, 5}, {1, 2, 7}, {1, 7, 6}, {2, 3, 8},   // quads
      {2, 8, 7}, {3, 4, 9}, {3, 9, 8}, {4, 0, 5}, {4, 5, 9},   //
      {5, 6, 7}, {5, 7, 8}, {5, 8, 9}};                        // triangles
  const ReadResult r = read_mesh(dir / "mixed_tri_quad_pentagon.obj", kPolygons);
  EXPECT_EQ(r.mesh.positions.size(), 10u);
  EXPECT_EQ(r.mesh.triangles, triangles);
  EXPECT_EQ(fans_of(r), (Fans{{0, 5}, {3, 4}, {5, 4}, {7, 4}, {9, 4}, {11, 4}}));
  expect_closed_and_oriented(r.mesh.triangles);
}

}  // namespace
}  // namespace delmesh
