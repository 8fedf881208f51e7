// Attributes in files: what each reader keeps (values written by hand in the
// file, compared with the values a reader must give), round trips through
// every writer that can store an attribute (bit for bit), what writers and
// readers report as dropped, malformed attribute data, and corpus files.

#include <gtest/gtest.h>

#include <bit>
#include <sstream>

#include <fmt/format.h>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/io/mesh_io.h"
#include "io/io_test_util.h"

// Designated initializers below leave out the members a case does not need
// (empty vectors), which is what they are for.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace delmesh {
namespace {

using io_test::expect_identical;

std::ostringstream sink_;  // for writes whose bytes a test does not look at

ReadResult read(const std::string& data, MeshFormat format) {
  return read_mesh_from_memory(data, format, "f");
}

std::string error_of(const std::string& data, MeshFormat format) {
  try {
    read(data, format);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR_HAS(data, format, needle)                                      \
  do {                                                                              \
    const std::string message_ = error_of(data, format);                            \
    EXPECT_NE(message_.find(needle), std::string::npos) << "message: " << message_; \
  } while (false)

bool any_warning_has(const std::vector<std::string>& warnings, const std::string& needle) {
  for (const std::string& w : warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<std::string>& warnings) {
  std::string s;
  for (const std::string& w : warnings) s += w + "\n";
  return s;
}

const VertexAttribute* vertex_attribute(const MeshAttributes& a, const std::string& name) {
  for (const VertexAttribute& v : a.vertex)
    if (v.name == name) return &v;
  return nullptr;
}

const CornerAttribute* corner_attribute(const MeshAttributes& a, const std::string& name) {
  for (const CornerAttribute& c : a.corner)
    if (c.name == name) return &c;
  return nullptr;
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]))
        << "value " << i << ": " << a[i] << " vs " << b[i];
}

// The per-corner values of a corner attribute: what a face shows, whatever
// the table's layout (a writer may share or split entries).
std::vector<double> corner_values(const CornerAttribute& c) {
  std::vector<double> out;
  for (const auto& face : c.corners)
    for (const std::uint32_t e : face)
      for (std::size_t k = 0; k < c.width(); ++k) out.push_back(c.values[e * c.width() + k]);
  return out;
}

void expect_same_vertex(const VertexAttribute& a, const VertexAttribute& b) {
  SCOPED_TRACE(a.name);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_EQ(a.type, b.type);
  expect_same_bits(a.values, b.values);
}

// The unit tetrahedron (4 vertices, 4 faces).
IndexedMesh tetrahedron() {
  IndexedMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

ReadResult round_trip(const IndexedMesh& mesh, const MeshAttributes& a, MeshFormat format,
                      WriteOptions options = {}) {
  options.attributes = &a;
  const std::string bytes = write_mesh_to_memory(format, mesh.positions, mesh.triangles, options);
  return read(bytes, format);
}

// --- OBJ -------------------------------------------------------------------

TEST(ObjAttributes, TexcoordsNormalsMaterialsColours) {
  const std::string obj =
      "mtllib a.mtl b.mtl\n"
      "v 0 0 0 1 0 0\n"
      "v 1 0 0 0 1 0\n"
      "v 0 1 0 0 0 1\n"
      "v 0 0 1 0.5 0.5 0.5\n"
      "vt 0.25 0.5\n"
      "vt 0.75 1\n"
      "vt 1 0\n"
      "vn 0 0 -1\n"
      "vn 0 -1 0\n"
      "f 1/1/1 3/2/1 2/3/1\n"
      "usemtl red\n"
      "f 1/1/2 2/3/2 -1/-1/-1\n"  // relative: vertex 4, vt 3, vn 2
      "usemtl blue\n"
      "f 1/2/2 4/2/2 3/2/2\n"
      "usemtl red\n"
      "f 2/1/1 3/1/1 4/1/1\n";
  const ReadResult r = read(obj, MeshFormat::obj);
  expect_identical(tetrahedron(), r.mesh);
  EXPECT_TRUE(r.warnings.empty()) << all(r.warnings);
  const MeshAttributes& a = r.attributes;
  EXPECT_EQ(a.material_libraries, (std::vector<std::string>{"a.mtl", "b.mtl"}));
  EXPECT_EQ(a.materials, (std::vector<std::string>{"red", "blue"}));
  EXPECT_EQ(a.face_material, (std::vector<std::uint32_t>{kNoMaterial, 0, 1, 0}));
  const CornerAttribute* vt = corner_attribute(a, "texcoord");
  ASSERT_NE(vt, nullptr);
  EXPECT_EQ(vt->kind, AttributeKind::texcoord);
  EXPECT_EQ(vt->channels, (std::vector<std::string>{"u", "v"}));
  EXPECT_EQ(vt->values, (std::vector<double>{0.25, 0.5, 0.75, 1, 1, 0}));
  EXPECT_EQ(vt->corners, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 2}, {1, 1, 1}, {0, 0, 0}}));
  const CornerAttribute* vn = corner_attribute(a, "normal");
  ASSERT_NE(vn, nullptr);
  EXPECT_EQ(vn->kind, AttributeKind::normal);
  EXPECT_EQ(vn->values, (std::vector<double>{0, 0, -1, 0, -1, 0}));
  EXPECT_EQ(vn->corners, (std::vector<std::array<std::uint32_t, 3>>{{0, 0, 0}, {1, 1, 1}, {1, 1, 1}, {0, 0, 0}}));
  const VertexAttribute* color = vertex_attribute(a, "color");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->kind, AttributeKind::color);
  EXPECT_EQ(color->channels, (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_EQ(color->values, (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0.5, 0.5}));
}

TEST(ObjAttributes, SlashFormsAndThreeValueTexcoords) {
  // v/t and v//n forms, and vt with w (a missing w is 0).
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::string f = "f 1/1 3/2 2/1\nf 1/1 2/1 4/2\nf 1/2 4/2 3/2\nf 2/1 3/1 4/1\n";
  const ReadResult r = read(v + "vt 0.5 0.5 0.25\nvt 1 1\n" + f, MeshFormat::obj);
  const CornerAttribute* vt = corner_attribute(r.attributes, "texcoord");
  ASSERT_NE(vt, nullptr);
  EXPECT_EQ(vt->channels, (std::vector<std::string>{"u", "v", "w"}));
  EXPECT_EQ(vt->values, (std::vector<double>{0.5, 0.5, 0.25, 1, 1, 0}));
  EXPECT_EQ(corner_attribute(r.attributes, "normal"), nullptr);
  const ReadResult n = read(v + "vn 0 0 1\nf 1//1 3//1 2//1\nf 1//1 2//1 4//1\nf 1//1 4//1 3//1\nf 2//1 3//1 4//1\n",
                            MeshFormat::obj);
  EXPECT_EQ(corner_attribute(n.attributes, "texcoord"), nullptr);
  ASSERT_NE(corner_attribute(n.attributes, "normal"), nullptr);
  EXPECT_EQ(corner_attribute(n.attributes, "normal")->corners.size(), 4u);
}

TEST(ObjAttributes, FacesWithoutTexcoordsDropThemWithAWarning) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\n"
      "f 1/1 3/1 2/1\nf 1 2 4\nf 1/1 4/1 3/1\nf 2/1 3/1 4/1\n";
  const ReadResult r = read(obj, MeshFormat::obj);
  EXPECT_TRUE(r.attributes.corner.empty());
  EXPECT_TRUE(any_warning_has(r.warnings, "dropped the texture indices: 3 faces give them but 1 do "
                                          "not (the first, line 7)"))
      << all(r.warnings);
  EXPECT_TRUE(any_warning_has(r.warnings, "texture coordinates (vt lines): 1")) << all(r.warnings);
}

TEST(ObjAttributes, GroupsAndUnusedDataAreReportedDropped) {
  const std::string obj =
      "o thing\ng part\ns 1\nv 0 0 0\nv 1 0 0 1.5\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const ReadResult r = read(obj, MeshFormat::obj);
  EXPECT_TRUE(r.attributes.empty());
  ASSERT_EQ(r.warnings.size(), 1u);
  for (const char* part : {"groups and objects (g, o lines): 2", "smoothing groups (s lines): 1",
                           "texture coordinates (vt lines): 1", "normals (vn lines): 1",
                           "v lines with values after x y z"})
    EXPECT_NE(r.warnings[0].find(part), std::string::npos) << part << " in " << r.warnings[0];
}

TEST(ObjAttributes, MalformedAttributeData) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR_HAS(v + "vt 0 0\nf 1/1 2/1 3/2\n", MeshFormat::obj,
                   "f:5: texture index 2 is out of range (OBJ counts from 1): the file has 1");
  EXPECT_ERROR_HAS(v + "vn 0 0 1\nf 1//1 2//1 3//-2\n", MeshFormat::obj,
                   "f:5: relative normal index -2 is out of range");
  EXPECT_ERROR_HAS(v + "vt 0 0\nf 1/1 2 3/1\n", MeshFormat::obj,
                   "f:5: face at line 5 gives a texture index for some corners only");
  EXPECT_ERROR_HAS(v + "vt 0 0\nf 1/0 2/1 3/1\n", MeshFormat::obj, "f:5: texture or normal index 0");
  EXPECT_ERROR_HAS(v + "vn 0 1\nf 1 2 3\n", MeshFormat::obj, "f:4: line ends where a normal");
  EXPECT_ERROR_HAS(v + "vt 0 0 0 0\nf 1 2 3\n", MeshFormat::obj, "f:4: more than 3 values");
  // A non-finite attribute value drops that attribute with a warning naming
  // it (it would be carried and written back into a file no reader takes);
  // the mesh reads, its other attributes kept.
  const auto dropped = [](const std::string& file, std::string_view warning) {
    const ReadResult r = read_mesh_from_memory(file, MeshFormat::obj, "f");
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    EXPECT_TRUE(io_test::has_warning(r.warnings, warning));
    return r.attributes;
  };
  EXPECT_TRUE(dropped(v + "vt 0 nan\nf 1/1 2/1 3/1\n",
                      "dropped the texture coordinates: line 4 has the non-finite value 'nan'")
                  .corner.empty());
  EXPECT_TRUE(dropped(v + "vt 0 1e400\nf 1/1 2/1 3/1\n",
                      "dropped the texture coordinates: line 4 has the value '1e400', beyond the "
                      "range of the doubles")
                  .corner.empty());
  const MeshAttributes kept = dropped(v + "vt 0 0\nvn nan 0 1\nf 1/1/1 2/1/1 3/1/1\n",
                                      "dropped the normal coordinates: line 5");
  ASSERT_EQ(kept.corner.size(), 1u);
  EXPECT_EQ(kept.corner[0].name, "texcoord");
  EXPECT_TRUE(dropped("v 0 0 0 nan 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n",
                      "dropped the vertex colours: the value 'nan' after the coordinates of "
                      "vertex 1")
                  .vertex.empty());
  EXPECT_TRUE(dropped("v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 -inf 0\nf 1 2 3\n",
                      "the value '-inf' after the coordinates of vertex 3")
                  .vertex.empty());
  // A name no OBJ line can write back (found by fuzz_read_mesh): lone '\r's
  // stay in a file with a NUL byte (here in a comment), as in a binary file.
  EXPECT_ERROR_HAS(v + "usemtl a\r\rb\nf 1 2 3\n# " + '\0' + "\n", MeshFormat::obj,
                   "f:4: material name 'a\\x0d\\x0db' holds a carriage return");
}

TEST(ObjAttributes, RoundTripKeepsEveryValueAndTheFaceOrder) {
  std::mt19937_64 rng(7);
  const IndexedMesh mesh = io_test::random_mesh(3, 40);
  const std::size_t nv = mesh.positions.size(), nf = mesh.triangles.size();
  const std::vector<double> d = io_test::awkward_doubles(rng, 4 * nv + 3 * 60 + 3 * 30);
  MeshAttributes a;
  a.vertex.push_back({.name = "color", .kind = AttributeKind::color,
                      .channels = {"red", "green", "blue", "alpha"},
                      .values = std::vector<double>(d.begin(), d.begin() + 4 * nv)});
  std::uniform_int_distribution<std::uint32_t> tex(0, 59), nor(0, 29), mat(0, 3);
  CornerAttribute vt{.name = "texcoord", .kind = AttributeKind::texcoord,
                     .channels = {"u", "v", "w"},
                     .values = std::vector<double>(d.begin() + 4 * nv, d.begin() + 4 * nv + 180)};
  CornerAttribute vn{.name = "normal", .kind = AttributeKind::normal,
                     .channels = {"nx", "ny", "nz"},
                     .values = std::vector<double>(d.begin() + 4 * nv + 180, d.end())};
  for (std::size_t f = 0; f < nf; ++f) {
    vt.corners.push_back({tex(rng), tex(rng), tex(rng)});
    vn.corners.push_back({nor(rng), nor(rng), nor(rng)});
  }
  a.corner = {vt, vn};
  a.materials = {"m0", "m1", "m2"};
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t m = mat(rng);
    a.face_material.push_back(m == 3 ? kNoMaterial : m);
  }
  a.face_material[0] = 1;  // a material before any other: all three are used
  a.face_material[1] = 0;
  a.face_material[2] = 2;
  a.material_libraries = {"x.mtl", "y.mtl"};
  const ReadResult r = round_trip(mesh, a, MeshFormat::obj);
  EXPECT_TRUE(r.warnings.empty()) << all(r.warnings);
  expect_identical(mesh, r.mesh);
  ASSERT_EQ(r.attributes.vertex.size(), 1u);
  expect_same_vertex(a.vertex[0], r.attributes.vertex[0]);
  for (const CornerAttribute& c : a.corner) {
    const CornerAttribute* back = corner_attribute(r.attributes, c.name);
    ASSERT_NE(back, nullptr) << c.name;
    EXPECT_EQ(back->channels, c.channels);
    expect_same_bits(c.values, back->values);  // the table, in order
    EXPECT_EQ(c.corners, back->corners);
  }
  EXPECT_EQ(r.attributes.material_libraries, a.material_libraries);
  EXPECT_EQ(r.attributes.materials, (std::vector<std::string>{"m1", "m0", "m2"}));
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t m = a.face_material[f];
    const std::uint32_t back = r.attributes.face_material[f];
    ASSERT_EQ(m == kNoMaterial ? std::string("-") : a.materials[m],
              back == kNoMaterial ? std::string("-") : r.attributes.materials[back])
        << "face " << f;
  }
}

TEST(ObjAttributes, VertexNormalsAndTexcoordsAreWrittenAsTables) {
  const IndexedMesh mesh = tetrahedron();
  MeshAttributes a;
  a.vertex.push_back({.name = "normal", .kind = AttributeKind::normal,
                      .channels = {"nx", "ny", "nz"},
                      .values = {0, 0, 1, 0, 1, 0, 1, 0, 0, 0.5, 0.5, 0.5}});
  a.vertex.push_back({.name = "texcoord", .kind = AttributeKind::texcoord, .channels = {"u", "v"},
                      .values = {0, 0, 1, 0, 0, 1, 1, 1}});
  a.vertex.push_back({.name = "quality", .channels = {"quality"}, .values = {1, 2, 3, 4}});
  const ReadResult r = round_trip(mesh, a, MeshFormat::obj);
  EXPECT_TRUE(r.warnings.empty()) << all(r.warnings);
  const std::string text = write_mesh_to_memory(MeshFormat::obj, mesh.positions, mesh.triangles,
                                                {.attributes = &a});
  EXPECT_NE(text.find("f 1/1/1 3/3/3 2/2/2\n"), std::string::npos) << text;
  const std::vector<std::string> w = write_mesh(sink_, MeshFormat::obj,
                                                mesh.positions, mesh.triangles, {.attributes = &a});
  EXPECT_TRUE(any_warning_has(w, "OBJ cannot store these attributes; dropped: vertex attribute "
                                 "'quality'"))
      << all(w);
  EXPECT_EQ(w.size(), 1u) << all(w);
  // Read back: corner attributes whose corner k of a face is its vertex.
  for (const char* name : {"normal", "texcoord"}) {
    const CornerAttribute* c = corner_attribute(r.attributes, name);
    ASSERT_NE(c, nullptr) << name;
    const VertexAttribute* v = vertex_attribute(a, name);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t ch = 0; ch < v->width(); ++ch)
          EXPECT_EQ(c->values[c->corners[f][k] * c->width() + ch],
                    v->values[mesh.triangles[f][k] * v->width() + ch]);
  }
}

// --- PLY -------------------------------------------------------------------

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
    "property float s\nproperty float t\n"
    "property double quality\nproperty int flags\n"
    "element face 4\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
    "property int flags\nend_header\n";
const std::string kPlyVertices =
    "0 0 0 0 0 -1 255 0 0 255 0 0 0.5 7\n"
    "1 0 0 0 -1 0 0 255 0 128 1 0 0.25 -3\n"
    "0 1 0 -1 0 0 0 0 255 0 0 1 1e-300 0\n"
    "0 0 1 1 1 1 10 20 30 40 0.1 0.2 -2 2147483647\n";
const std::string kPlyFaces =
    "3 0 2 1 6 0 0 0 1 1 0 1\n3 0 1 3 6 0 0 1 0 0 1 0\n3 0 3 2 6 0 0 0 1 1 1 2\n"
    "3 1 2 3 6 1 0 0 1 0 0 3\n";

TEST(PlyAttributes, VertexGroupsGenericPropertiesAndFaceTexcoord) {
  const ReadResult r = read(kPlyHeader + kPlyVertices + kPlyFaces, MeshFormat::ply);
  expect_identical(tetrahedron(), r.mesh);
  const MeshAttributes& a = r.attributes;
  ASSERT_EQ(a.vertex.size(), 5u);
  const VertexAttribute* n = vertex_attribute(a, "normal");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->kind, AttributeKind::normal);
  EXPECT_EQ(n->type, ScalarType::float32);
  EXPECT_EQ(n->values, (std::vector<double>{0, 0, -1, 0, -1, 0, -1, 0, 0, 1, 1, 1}));
  const VertexAttribute* c = vertex_attribute(a, "color");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->type, ScalarType::uint8);
  EXPECT_EQ(c->channels, (std::vector<std::string>{"red", "green", "blue", "alpha"}));
  EXPECT_EQ(c->values, (std::vector<double>{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 10, 20, 30, 40}));
  const VertexAttribute* t = vertex_attribute(a, "texcoord");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->channels, (std::vector<std::string>{"s", "t"}));
  // float properties read as their float value, as coordinates are.
  EXPECT_EQ(t->values, (std::vector<double>{0, 0, 1, 0, 0, 1, static_cast<double>(0.1f),
                                            static_cast<double>(0.2f)}));
  const VertexAttribute* q = vertex_attribute(a, "quality");
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->kind, AttributeKind::generic);
  EXPECT_EQ(q->type, ScalarType::float64);
  EXPECT_EQ(q->values, (std::vector<double>{0.5, 0.25, 1e-300, -2}));
  const VertexAttribute* flags = vertex_attribute(a, "flags");
  ASSERT_NE(flags, nullptr);
  EXPECT_EQ(flags->type, ScalarType::int32);
  EXPECT_EQ(flags->values, (std::vector<double>{7, -3, 0, 2147483647}));
  const CornerAttribute* tc = corner_attribute(a, "texcoord");
  ASSERT_NE(tc, nullptr);
  EXPECT_EQ(tc->entries(), 12u);
  EXPECT_EQ(tc->corners[3], (std::array<std::uint32_t, 3>{9, 10, 11}));
  EXPECT_EQ(corner_values(*tc), (std::vector<double>{0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 1,
                                                     0, 0, 0, 1, 1, 1, 1, 0, 0, 1, 0, 0}));
  // The face's flags are not kept, and the warning says so.
  EXPECT_TRUE(any_warning_has(r.warnings, "face.flags")) << all(r.warnings);
  EXPECT_EQ(r.warnings.size(), 1u) << all(r.warnings);
}

TEST(PlyAttributes, RoundTripBinaryAndAsciiInEveryType) {
  const IndexedMesh mesh = io_test::random_mesh(11, 30);
  const std::size_t nv = mesh.positions.size(), nf = mesh.triangles.size();
  std::mt19937_64 rng(5);
  MeshAttributes a;
  const std::vector<double> d = io_test::awkward_doubles(rng, 3 * nv);
  a.vertex.push_back({.name = "normal", .kind = AttributeKind::normal,
                      .channels = {"nx", "ny", "nz"}, .type = ScalarType::float64, .values = d});
  const std::array<ScalarType, 7> types = {ScalarType::int8,  ScalarType::uint8,  ScalarType::int16,
                                           ScalarType::uint16, ScalarType::int32, ScalarType::uint32,
                                           ScalarType::float32};
  for (const ScalarType t : types) {
    VertexAttribute g{.name = fmt::format("p{}", static_cast<int>(t)), .channels = {}, .type = t};
    g.channels = {g.name};
    for (std::size_t i = 0; i < nv; ++i) {
      // Values the type holds exactly, the type's extremes included.
      double x = 0;
      switch (t) {
        case ScalarType::int8: x = static_cast<double>(static_cast<std::int8_t>(rng())); break;
        case ScalarType::uint8: x = static_cast<double>(static_cast<std::uint8_t>(rng())); break;
        case ScalarType::int16: x = static_cast<double>(static_cast<std::int16_t>(rng())); break;
        case ScalarType::uint16: x = static_cast<double>(static_cast<std::uint16_t>(rng())); break;
        case ScalarType::int32: x = static_cast<double>(static_cast<std::int32_t>(rng())); break;
        case ScalarType::uint32: x = static_cast<double>(static_cast<std::uint32_t>(rng())); break;
        default: {  // any finite float
          float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
          while (!std::isfinite(f)) f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
          x = static_cast<double>(f);
        }
      }
      if (i == 0 && t != ScalarType::float32) x = t == ScalarType::uint32 ? 4294967295.0 : 0;
      g.values.push_back(x);
    }
    a.vertex.push_back(std::move(g));
  }
  a.vertex.push_back({.name = "color", .kind = AttributeKind::color,
                      .channels = {"red", "green", "blue"}, .type = ScalarType::uint8,
                      .values = std::vector<double>(3 * nv, 255.0)});
  CornerAttribute tc{.name = "texcoord", .kind = AttributeKind::texcoord, .channels = {"u", "v"},
                     .type = ScalarType::float64};
  const std::vector<double> uv = io_test::awkward_doubles(rng, 2 * 3 * nf);
  tc.values = uv;
  for (std::uint32_t f = 0; f < nf; ++f) tc.corners.push_back({3 * f, 3 * f + 1, 3 * f + 2});
  a.corner.push_back(tc);
  for (const bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    const ReadResult r = round_trip(mesh, a, MeshFormat::ply, {.ply_ascii = ascii});
    EXPECT_TRUE(r.warnings.empty()) << all(r.warnings);
    expect_identical(mesh, r.mesh);
    ASSERT_EQ(r.attributes.vertex.size(), a.vertex.size());
    for (const VertexAttribute& v : a.vertex) {
      const VertexAttribute* back = vertex_attribute(r.attributes, v.name);
      ASSERT_NE(back, nullptr) << v.name;
      expect_same_vertex(v, *back);
    }
    const CornerAttribute* back = corner_attribute(r.attributes, "texcoord");
    ASSERT_NE(back, nullptr);
    EXPECT_EQ(back->type, ScalarType::float64);
    expect_same_bits(corner_values(tc), corner_values(*back));
  }
  // float32 attributes round to float, with a warning that counts them.
  MeshAttributes f32;
  f32.vertex.push_back({.name = "quality", .channels = {"quality"}, .type = ScalarType::float32,
                        .values = std::vector<double>(nv, 0.1)});
  const std::vector<std::string> w =
      write_mesh(sink_, MeshFormat::ply, mesh.positions, mesh.triangles,
                 {.attributes = &f32});
  EXPECT_TRUE(any_warning_has(w, fmt::format("PLY: {} attribute values were rounded", nv))) << all(w);
  const ReadResult r = round_trip(mesh, f32, MeshFormat::ply);
  EXPECT_EQ(r.attributes.vertex[0].values, std::vector<double>(nv, static_cast<double>(0.1f)));
}

// An ascii file can hold an integer its property's type cannot; kept, it
// would be written back clamped (the input's value lost).
TEST(PlyAttributes, AsciiIntegersOutsideTheirTypeAreRefused) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property short q\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string face = "3 0 1 2\n";
  EXPECT_ERROR_HAS(head + "0 0 0 0 0 0 0\n1 0 0 256 0 0 0\n0 1 0 0 0 0 0\n" + face, MeshFormat::ply,
                   "element vertex 1: value 256 of property red is outside its type's range [0, 255]");
  EXPECT_ERROR_HAS(head + "0 0 0 0 0 -1 0\n1 0 0 0 0 0 0\n0 1 0 0 0 0 0\n" + face, MeshFormat::ply,
                   "element vertex 0: value -1 of property blue is outside its type's range [0, 255]");
  EXPECT_ERROR_HAS(head + "0 0 0 0 0 0 0\n1 0 0 0 0 0 0\n0 1 0 0 0 0 -32769\n" + face, MeshFormat::ply,
                   "element vertex 2: value -32769 of property q is outside its type's range [-32768, 32767]");
  const ReadResult r = read(head + "0 0 0 255 0 0 -32768\n1 0 0 0 0 0 32767\n0 1 0 0 0 0 0\n" + face,
           MeshFormat::ply);
  ASSERT_EQ(r.attributes.vertex.size(), 2u);
}

// An ascii value beyond float's range, in a float property, becomes inf:
// named as out of range, not as a non-finite value the file never held.
TEST(PlyAttributes, AsciiFloatOverflowIsNamedAsOutOfRange) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float q\nproperty double w\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string face = "3 0 1 2\n";
  const ReadResult r = read(head + "0 0 0 0 0\n1 0 0 1e39 1e39\n0 1 0 0 0\n" + face, MeshFormat::ply);
  EXPECT_TRUE(io_test::has_warning(
      r.warnings, "vertex 1 (counting from 0) has the value 1e+39, beyond the range of its type "
                  "float, in property q"));
  // The double property holds 1e39; only q is dropped.
  ASSERT_EQ(r.attributes.vertex.size(), 1u);
  EXPECT_EQ(r.attributes.vertex[0].values[1], 1e39);
  EXPECT_ERROR_HAS(head + "0 0 0 0 0\n1e39 0 0 0 0\n0 1 0 0 0\n" + face, MeshFormat::ply,
                   "out-of-range (beyond float) coordinate '1e39' in vertex 1");
  EXPECT_ERROR_HAS(head + "0 0 0 0 0\nnan 0 0 0 0\n0 1 0 0 0\n" + face, MeshFormat::ply,
                   "non-finite coordinate 'nan' in vertex 1");
  EXPECT_ERROR_HAS(head + "0 0 0 0 0\n1e400 0 0 0 0\n0 1 0 0 0\n" + face, MeshFormat::ply,
                   "out-of-range (beyond double) coordinate '1e400' in vertex 1");
}

// Beyond the doubles (1e400, in a float or a double property) the value read
// is inf too: the message gives it as written, not as a non-finite value;
// inf and nan as written are still called non-finite.
TEST(PlyAttributes, AsciiDoubleOverflowIsNamedAsWritten) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float q\nproperty double w\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string face = "3 0 1 2\n";
  const ReadResult r =
      read(head + "0 0 0 0 0\n1 0 0 -1e400 1e400\n0 1 0 0 0\n" + face, MeshFormat::ply);
  EXPECT_TRUE(io_test::has_warning(r.warnings,
                                   "vertex 1 (counting from 0) has the value '-1e400', beyond the "
                                   "range of the doubles, in property q"));
  EXPECT_TRUE(io_test::has_warning(r.warnings,
                                   "vertex 1 (counting from 0) has the value '1e400', beyond the "
                                   "range of the doubles, in property w"));
  EXPECT_TRUE(r.attributes.vertex.empty());
  const ReadResult written = read(head + "0 0 0 0 0\n1 0 0 inf -nan\n0 1 0 0 0\n" + face,
                                  MeshFormat::ply);
  EXPECT_TRUE(io_test::has_warning(
      written.warnings, "vertex 1 (counting from 0) has the non-finite value inf in property q"));
  EXPECT_TRUE(io_test::has_warning(
      written.warnings, "vertex 1 (counting from 0) has the non-finite value"));
}

TEST(PlyAttributes, MalformedTexcoordListsNameTheElement) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_ERROR_HAS(header + "3 0 1 2 4 0 0 1 1\n", MeshFormat::ply,
                   "element face 0: texcoord list of 4 values: a triangle's texcoord needs 6");
  io_test::Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nproperty float quality\nelement face 1\n"
         "property list uchar int vertex_indices\nproperty list uchar float texcoord\n"
         "end_header\n");
  for (int i = 0; i < 12; ++i) b.put(i == 3 ? std::numeric_limits<float>::infinity() : 0.0f);
  b.put(std::uint8_t{3}).put(0).put(1).put(2).put(std::uint8_t{2}).put(0.0f).put(1.0f);
  // The infinite quality only drops that attribute (Ply.NonFiniteAttribute-
  // ValuesDropTheirAttributeOnly); the short list is the error.
  EXPECT_ERROR_HAS(b.data, MeshFormat::ply, "element face 0: texcoord list of 2 values");
}

TEST(PlyAttributes, WriterDropsMaterialsAndCornerNormals) {
  const IndexedMesh mesh = tetrahedron();
  MeshAttributes a;
  a.corner.push_back({.name = "normal", .kind = AttributeKind::normal,
                      .channels = {"nx", "ny", "nz"}, .values = {0, 0, 1},
                      .corners = std::vector<std::array<std::uint32_t, 3>>(4, {0, 0, 0})});
  a.materials = {"m"};
  a.face_material = {0, 0, kNoMaterial, 0};
  std::ostringstream out;
  const auto w = write_mesh(out, MeshFormat::ply, mesh.positions, mesh.triangles, {.attributes = &a});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_NE(w[0].find("PLY cannot store these attributes; dropped: corner attribute 'normal', "
                      "face materials (1 names)"),
            std::string::npos)
      << w[0];
  // What it wrote is the file without attributes.
  EXPECT_EQ(out.str(), write_mesh_to_memory(MeshFormat::ply, mesh.positions, mesh.triangles));
}

// A channel name a PLY header cannot hold as one word is dropped with its
// attribute, and the file reads back; a name with bytes from 0x80 is kept.
TEST(PlyAttributes, WriterDropsChannelNamesThatAreNotHeaderWords) {
  const IndexedMesh mesh = tetrahedron();
  for (const std::string& bad : {std::string("x\vy"), std::string("x\fy"), std::string("x\0y", 3),
                                std::string("x\x7fy"), std::string("x y")}) {
    MeshAttributes a;
    a.vertex.push_back({.name = "q", .kind = AttributeKind::generic, .channels = {bad},
                        .values = {1, 2, 3, 4}});
    a.vertex.push_back({.name = "k", .kind = AttributeKind::generic, .channels = {"caf\xe9"},
                        .values = {5, 6, 7, 8}});
    std::ostringstream out;
    const auto warnings =
        write_mesh(out, MeshFormat::ply, mesh.positions, mesh.triangles, {.attributes = &a});
    EXPECT_TRUE(io_test::has_warning(warnings, "vertex attribute 'q'")) << all(warnings);
    const ReadResult r = read(out.str(), MeshFormat::ply);
    ASSERT_EQ(r.attributes.vertex.size(), 1u);
    EXPECT_EQ(r.attributes.vertex[0].channels, std::vector<std::string>{"caf\xe9"});
    EXPECT_EQ(r.attributes.vertex[0].values, (std::vector<double>{5, 6, 7, 8}));
  }
}

// --- OFF -------------------------------------------------------------------

TEST(OffAttributes, PrefixesInTheSpecsOrder) {
  const std::string body =
      "4 4 0\n"
      "0 0 0  0 0 -1  255 0 0 255  0.5 0.25\n"
      "1 0 0  0 -1 0  0 255 0 128  1 0\n"
      "0 1 0  -1 0 0  0 0 255 0  0 1\n"
      "0 0 1  1 1 1  10 20 30 40  1 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3 255 0 0\n";
  const ReadResult r = read("STCNOFF\n" + body, MeshFormat::off);
  expect_identical(tetrahedron(), r.mesh);
  const VertexAttribute* n = vertex_attribute(r.attributes, "normal");
  const VertexAttribute* c = vertex_attribute(r.attributes, "color");
  const VertexAttribute* t = vertex_attribute(r.attributes, "texcoord");
  ASSERT_TRUE(n != nullptr && c != nullptr && t != nullptr);
  EXPECT_EQ(n->values, (std::vector<double>{0, 0, -1, 0, -1, 0, -1, 0, 0, 1, 1, 1}));
  EXPECT_EQ(c->type, ScalarType::uint8);
  EXPECT_EQ(c->channels.size(), 4u);
  EXPECT_EQ(c->values, (std::vector<double>{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 10, 20, 30, 40}));
  EXPECT_EQ(t->values, (std::vector<double>{0.5, 0.25, 1, 0, 0, 1, 1, 1}));
  // The face colour is dropped with a warning.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("on 0 vertex and 1 face lines"), std::string::npos) << r.warnings[0];
  // Float colours, 3 values.
  const ReadResult f = read("COFF\n4 4 0\n0 0 0 1 0.5 0\n1 0 0 0 0 1.0\n0 1 0 1 1 1\n0 0 1 0 0 0\n"
                            "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
                            MeshFormat::off);
  ASSERT_EQ(f.attributes.vertex.size(), 1u);
  EXPECT_EQ(f.attributes.vertex[0].type, ScalarType::float64);
  EXPECT_EQ(f.attributes.vertex[0].values, (std::vector<double>{1, 0.5, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0}));
}

TEST(OffAttributes, WrongCountsOfValuesNameTheLine) {
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_ERROR_HAS("COFF\n4 4 0\n0 0 0 1 0 0\n1 0 0 1 0\n0 1 0 1 1 1\n0 0 1 0 0 0\n" + faces,
                   MeshFormat::off, "f:4: vertex 1 (counting from 0) has 2 values after its position");
  EXPECT_ERROR_HAS("COFF\n4 4 0\n0 0 0 1 0 0\n1 0 0 1 0 0 1\n0 1 0 1 1 1\n0 0 1 0 0 0\n" + faces,
                   MeshFormat::off, "f:4: vertex 1 (counting from 0) has a colour of 4 values, the vertices before it 3");
  // Many more values than a colour and texcoords take (found by fuzzing).
  EXPECT_ERROR_HAS("STCNOFF\n4 4 0\n0 0 0 0 0 1 1 1 1 0 0\n1 0 0 0 0 1 "
                   "1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1"  // 20 values
                   "\n0 1 0 0 0 1 1 1 1 0 0\n0 0 1 0 0 1 1 1 1 0 0\n" + faces,
                   MeshFormat::off, "f:4: vertex 1 (counting from 0) has 23 values after its position");
  EXPECT_ERROR_HAS("NOFF\n4 4 0\n0 0 0 1 0 0\n1 0 0 1 0\n0 1 0 1 1 1\n0 0 1 0 0 0\n" + faces,
                   MeshFormat::off, "f:4: line ends where a normal's nz");
  EXPECT_ERROR_HAS("STOFF\n4 4 0\n0 0 0 1 0\n1 0 0 1\n0 1 0 1 1\n0 0 1 0 0\n" + faces,
                   MeshFormat::off, "f:4: vertex 1 (counting from 0) lacks its 2 texture coordinates");
}

TEST(OffAttributes, RoundTripAndWhatOffCannotStore) {
  const IndexedMesh mesh = io_test::random_mesh(2, 25);
  const std::size_t nv = mesh.positions.size();
  std::mt19937_64 rng(9);
  const std::vector<double> d = io_test::awkward_doubles(rng, 5 * nv);
  for (const ScalarType color_type : {ScalarType::uint8, ScalarType::float64}) {
    MeshAttributes a;
    a.vertex.push_back({.name = "normal", .kind = AttributeKind::normal,
                        .channels = {"nx", "ny", "nz"},
                        .values = std::vector<double>(d.begin(), d.begin() + 3 * nv)});
    VertexAttribute c{.name = "color", .kind = AttributeKind::color,
                      .channels = {"red", "green", "blue", "alpha"}, .type = color_type};
    for (std::size_t i = 0; i < 4 * nv; ++i)
      c.values.push_back(color_type == ScalarType::uint8 ? static_cast<double>(rng() % 256)
                                                         : static_cast<double>(i % 3) / 2.0);
    a.vertex.push_back(c);
    a.vertex.push_back({.name = "texcoord", .kind = AttributeKind::texcoord, .channels = {"u", "v"},
                        .values = std::vector<double>(d.begin() + 3 * nv, d.end())});
    const ReadResult r = round_trip(mesh, a, MeshFormat::off);
    EXPECT_TRUE(r.warnings.empty()) << all(r.warnings);
    expect_identical(mesh, r.mesh);
    ASSERT_EQ(r.attributes.vertex.size(), 3u);
    for (const VertexAttribute& v : a.vertex) {
      const VertexAttribute* back = vertex_attribute(r.attributes, v.name);
      ASSERT_NE(back, nullptr) << v.name;
      expect_same_vertex(v, *back);
    }
  }
  MeshAttributes drop;
  drop.corner.push_back({.name = "texcoord", .channels = {"u", "v"}, .values = {0, 0},
                         .corners = std::vector<std::array<std::uint32_t, 3>>(mesh.triangles.size())});
  drop.vertex.push_back({.name = "quality", .channels = {"quality"}, .values = std::vector<double>(nv)});
  drop.materials = {"m"};
  drop.face_material.assign(mesh.triangles.size(), 0);
  std::ostringstream out;
  const auto w = write_mesh(out, MeshFormat::off, mesh.positions, mesh.triangles, {.attributes = &drop});
  ASSERT_EQ(w.size(), 1u) << all(w);
  for (const char* part : {"OFF cannot store", "vertex attribute 'quality'", "corner attribute 'texcoord'",
                           "face materials"})
    EXPECT_NE(w[0].find(part), std::string::npos) << part << " in " << w[0];
  EXPECT_EQ(out.str(), write_mesh_to_memory(MeshFormat::off, mesh.positions, mesh.triangles));
}

// --- every writer ------------------------------------------------------------

TEST(WriteAttributes, StlDropsEverythingAndSaysSo) {
  const IndexedMesh mesh = tetrahedron();
  MeshAttributes a;
  a.vertex.push_back({.name = "normal", .kind = AttributeKind::normal,
                      .channels = {"nx", "ny", "nz"}, .values = std::vector<double>(12, 0.0)});
  a.material_libraries = {"a.mtl"};
  std::ostringstream out;
  const auto w = write_mesh(out, MeshFormat::stl, mesh.positions, mesh.triangles, {.attributes = &a});
  EXPECT_TRUE(any_warning_has(w, "STL cannot store these attributes; dropped: vertex attribute "
                                 "'normal', material libraries (1)"))
      << all(w);
}

TEST(WriteAttributes, NoOrEmptyAttributesWriteTheSameBytes) {
  const MeshAttributes empty;
  for (const MeshFormat f : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply, MeshFormat::stl}) {
    // STL holds floats only: a mesh whose coordinates fit.
    const IndexedMesh mesh = f == MeshFormat::stl ? tetrahedron() : io_test::random_mesh(4, 20);
    for (const bool ascii : {false, true}) {
      const WriteOptions plain{.ply_ascii = ascii};
      const WriteOptions with{.ply_ascii = ascii, .attributes = &empty};
      EXPECT_EQ(write_mesh_to_memory(f, mesh.positions, mesh.triangles, plain),
                write_mesh_to_memory(f, mesh.positions, mesh.triangles, with))
          << to_string(f);
    }
  }
}

TEST(WriteAttributes, InconsistentAttributesAreRefusedBeforeWriting) {
  const IndexedMesh mesh = tetrahedron();
  const auto refused = [&](const MeshAttributes& a, const std::string& needle) {
    try {
      (void)write_mesh_to_memory(MeshFormat::ply, mesh.positions, mesh.triangles, {.attributes = &a});
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  MeshAttributes a;
  a.vertex.push_back({.name = "q", .channels = {"q"}, .values = {1, 2, 3}});
  refused(a, "vertex attribute 'q': 3 values for 4 vertices");
  MeshAttributes c;
  c.corner.push_back({.name = "texcoord", .channels = {"u", "v"}, .values = {0, 0},
                      .corners = {{0, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 0}}});
  refused(c, "face 2 uses entry 1 of 1");
  MeshAttributes m;
  m.materials = {"a"};
  m.face_material = {0, 0, 1, 0};
  refused(m, "face 2 uses material 1 of 1");
  MeshAttributes bad_name;
  bad_name.material_libraries = {"a.mtl\nv 1 2 3"};
  refused(bad_name, "cannot write material library name 'a.mtl\\x0av 1 2 3': it holds a line end");
}

// Across formats: what the target stores survives, the rest is named.
TEST(WriteAttributes, PlyToObjAndOffKeepsWhatTheyStore) {
  const ReadResult ply = read(kPlyHeader + kPlyVertices + kPlyFaces, MeshFormat::ply);
  const IndexedMesh& mesh = ply.mesh;
  std::ostringstream obj_out;
  const auto w = write_mesh(obj_out, MeshFormat::obj, mesh.positions, mesh.triangles,
                            {.attributes = &ply.attributes});
  ASSERT_EQ(w.size(), 1u) << all(w);
  for (const char* part : {"vertex attribute 'quality'", "vertex attribute 'flags'",
                           "vertex attribute 'texcoord'"})  // the corner texcoord wins
    EXPECT_NE(w[0].find(part), std::string::npos) << part << " in " << w[0];
  const ReadResult obj = read(obj_out.str(), MeshFormat::obj);
  EXPECT_TRUE(obj.warnings.empty()) << all(obj.warnings);
  // uchar colours become OBJ's 0..1, the per-vertex normal a vn table.
  const VertexAttribute* c = vertex_attribute(obj.attributes, "color");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->values[7], 128.0 / 255.0);
  const CornerAttribute* n = corner_attribute(obj.attributes, "normal");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->values[3 * n->corners[1][2] + 2], 1.0);  // face 1's corner 2 is vertex 3: normal (1,1,1)
  expect_same_bits(corner_values(*corner_attribute(ply.attributes, "texcoord")),
                   corner_values(*corner_attribute(obj.attributes, "texcoord")));

  std::ostringstream off_out;
  const auto wo = write_mesh(off_out, MeshFormat::off, mesh.positions, mesh.triangles,
                             {.attributes = &ply.attributes});
  ASSERT_EQ(wo.size(), 1u) << all(wo);
  EXPECT_NE(wo[0].find("corner attribute 'texcoord'"), std::string::npos) << wo[0];
  const ReadResult off = read(off_out.str(), MeshFormat::off);
  for (const char* name : {"normal", "color", "texcoord"}) {
    const VertexAttribute* back = vertex_attribute(off.attributes, name);
    ASSERT_NE(back, nullptr) << name;
    EXPECT_EQ(back->values, vertex_attribute(ply.attributes, name)->values) << name;
  }
  EXPECT_EQ(vertex_attribute(off.attributes, "color")->type, ScalarType::uint8);
}

// --- corpus ------------------------------------------------------------------

std::filesystem::path meshes_dir() {
  const auto shared = io_test::shared_dir();
  if (!shared || !std::filesystem::is_directory(*shared / "meshes")) return {};
  return *shared / "meshes";
}

void expect_same_attributes(const MeshAttributes& a, const MeshAttributes& b) {
  ASSERT_EQ(a.vertex.size(), b.vertex.size());
  for (std::size_t i = 0; i < a.vertex.size(); ++i) expect_same_vertex(a.vertex[i], b.vertex[i]);
  ASSERT_EQ(a.corner.size(), b.corner.size());
  for (std::size_t i = 0; i < a.corner.size(); ++i) {
    EXPECT_EQ(a.corner[i].name, b.corner[i].name);
    EXPECT_EQ(a.corner[i].channels, b.corner[i].channels);
    expect_same_bits(corner_values(a.corner[i]), corner_values(b.corner[i]));
  }
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.face_material, b.face_material);
  EXPECT_EQ(a.material_libraries, b.material_libraries);
}

TEST(CorpusAttributes, ReadWriteReadBack) {
  const std::filesystem::path dir = meshes_dir();
  if (dir.empty()) GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  struct Case {
    const char* file;
    const char* vertex;  // an attribute it must have, or ""
    const char* corner;
    std::size_t entries;  // of the corner attribute (0: not checked)
    const char* dropped;  // in a read warning, or ""
  };
  for (const Case& c : {Case{"spot.obj", "", "texcoord", 3225, ""},
                        Case{"cube_no_bottom.obj", "", "normal", 0, ""},
                        Case{"horse.ply", "normal", "", 0, ""},
                        Case{"knot_orig.ply", "flags", "", 0, "face.flags"}}) {
    SCOPED_TRACE(c.file);
    if (!std::filesystem::exists(dir / c.file)) {
      ADD_FAILURE() << "missing " << c.file;
      continue;
    }
    const ReadResult r = read_mesh(dir / c.file);
    if (*c.vertex != '\0') {
      EXPECT_NE(vertex_attribute(r.attributes, c.vertex), nullptr);
    }
    if (*c.corner != '\0') {
      const CornerAttribute* a = corner_attribute(r.attributes, c.corner);
      ASSERT_NE(a, nullptr);
      if (c.entries != 0) {
        EXPECT_EQ(a->entries(), c.entries);
      }
    }
    if (*c.dropped != '\0') {
      EXPECT_TRUE(any_warning_has(r.warnings, c.dropped)) << all(r.warnings);
    }
    const std::string bytes = write_mesh_to_memory(r.format, r.mesh.positions, r.mesh.triangles,
                                                   {.attributes = &r.attributes});
    const ReadResult back = read(bytes, r.format);
    expect_identical(r.mesh, back.mesh);
    expect_same_attributes(r.attributes, back.attributes);
  }
  const ReadResult cube = read_mesh(dir / "cube_no_bottom.obj");
  EXPECT_NE(corner_attribute(cube.attributes, "texcoord"), nullptr);
}

// Across formats, on real files: what the target stores comes back equal,
// the rest is named in the writer's warning.
TEST(CorpusAttributes, AcrossFormats) {
  const std::filesystem::path dir = meshes_dir();
  if (dir.empty()) GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  const auto convert = [](const ReadResult& r, MeshFormat to, std::vector<std::string>& warnings) {
    std::ostringstream out;
    warnings = write_mesh(out, to, r.mesh.positions, r.mesh.triangles, {.attributes = &r.attributes});
    return read(out.str(), to);
  };
  std::vector<std::string> w;
  if (std::filesystem::exists(dir / "spot.obj")) {
    const ReadResult spot = read_mesh(dir / "spot.obj");
    const ReadResult ply = convert(spot, MeshFormat::ply, w);
    EXPECT_TRUE(w.empty()) << all(w);
    expect_same_bits(corner_values(*corner_attribute(spot.attributes, "texcoord")),
                     corner_values(*corner_attribute(ply.attributes, "texcoord")));
    (void)convert(spot, MeshFormat::off, w);
    EXPECT_TRUE(any_warning_has(w, "OFF cannot store these attributes; dropped: corner attribute "
                                   "'texcoord'"))
        << all(w);
  }
  if (std::filesystem::exists(dir / "cube_no_bottom.obj")) {
    const ReadResult cube = read_mesh(dir / "cube_no_bottom.obj");
    const ReadResult ply = convert(cube, MeshFormat::ply, w);
    EXPECT_TRUE(any_warning_has(w, "PLY cannot store these attributes; dropped: corner attribute "
                                   "'normal'"))
        << all(w);
    EXPECT_NE(corner_attribute(ply.attributes, "texcoord"), nullptr);
  }
  if (std::filesystem::exists(dir / "horse.ply")) {
    const ReadResult horse = read_mesh(dir / "horse.ply");
    const VertexAttribute* n = vertex_attribute(horse.attributes, "normal");
    ASSERT_NE(n, nullptr);
    for (const MeshFormat to : {MeshFormat::off, MeshFormat::obj}) {
      const ReadResult back = convert(horse, to, w);
      EXPECT_TRUE(w.empty()) << all(w);
      if (to == MeshFormat::off) {
        ASSERT_NE(vertex_attribute(back.attributes, "normal"), nullptr);
        expect_same_bits(n->values, vertex_attribute(back.attributes, "normal")->values);
      } else {  // OBJ: a vn table indexed by vertex
        const CornerAttribute* c = corner_attribute(back.attributes, "normal");
        ASSERT_NE(c, nullptr);
        for (std::size_t f = 0; f < back.mesh.triangles.size(); ++f)
          for (std::size_t k = 0; k < 3; ++k)
            ASSERT_EQ(c->corners[f][k], back.mesh.triangles[f][k]);
        expect_same_bits(n->values, c->values);
      }
    }
  }
}

}  // namespace
}  // namespace delmesh
