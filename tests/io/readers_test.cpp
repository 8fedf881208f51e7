// Format details of each reader, on small hand-written files, and the errors
// for malformed ones.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/io/mesh_io.h"
#include "io/io_test_util.h"

namespace delmesh {
namespace {

using io_test::Bytes;
using io_test::expect_identical;
using io_test::has_warning;

ReadResult read(const std::string& data, MeshFormat format, const std::string& name = "test") {
  return read_mesh_from_memory(data, format, name);
}

// The InputError message of reading `data`, or "" if it reads.
std::string error_of(const std::string& data, MeshFormat format, const std::string& name = "f") {
  try {
    read(data, format, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR_HAS(data, format, needle)                                  \
  do {                                                                          \
    const std::string message_ = error_of(data, format);                        \
    EXPECT_NE(message_.find(needle), std::string::npos) << "message: " << message_; \
  } while (false)

IndexedMesh unit_tetrahedron() {
  IndexedMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

// --- OBJ -------------------------------------------------------------------

TEST(Obj, SlashFormsNegativeIndicesAndIgnoredLines) {
  const std::string obj =
      "# comment\r\n"
      "mtllib x.mtl\r\n"
      "o thing\r\n"
      "v 0 0 0\r\n"
      "v 1 0 0 1.0\r\n"       // weight
      "vt 0.5 0.5\r\n"
      "vn 0 0 1\r\n"
      "v 0 1 0 0.2 0.3 0.4\r\n"  // colour
      "g group\r\n"
      "usemtl m\r\n"
      "s off\r\n"
      "f 1/1/1 3/1/1 2/1/1\r\n"
      "   \t\r\n"
      "v +0 0 1\r\n"
      "f -4//1 -3//1 -1//1   # trailing comment\r\n"
      "f 1/1 4/1 3/1\r\n"
      "f -3 -2 -1";  // no final newline
  const ReadResult r = read(obj, MeshFormat::obj);
  expect_identical(unit_tetrahedron(), r.mesh);
  // Kept: the material library and the material (every face after usemtl m).
  EXPECT_EQ(r.attributes.material_libraries, std::vector<std::string>{"x.mtl"});
  EXPECT_EQ(r.attributes.materials, std::vector<std::string>{"m"});
  EXPECT_EQ(r.attributes.face_material, std::vector<std::uint32_t>(4, 0));
  // Texture and normal indices on only some faces, a weight and a colour on
  // only some v lines: dropped, and the warnings say what was dropped,
  // counted by hand from the file above.
  EXPECT_TRUE(r.attributes.vertex.empty());
  EXPECT_TRUE(r.attributes.corner.empty());
  std::string w;
  for (const std::string& s : r.warnings) w += s + "\n";
  for (const char* part :
       {"texture coordinates (vt lines): 1", "normals (vn lines): 1",
        "v lines with values after x y z (not 1, 3 or 4 on every v line): 2",
        "dropped the texture indices: 2 faces give them but 2 do not (the first, line 15)",
        "dropped the normal indices: 2 faces give them but 2 do not (the first, line 16)",
        "groups and objects (g, o lines): 2", "smoothing groups (s lines): 1"})
    EXPECT_NE(w.find(part), std::string::npos) << part << " in: " << w;
  EXPECT_EQ(w.find("unknown"), std::string::npos) << w;
}

TEST(Obj, PlainFileHasNoWarning) {
  EXPECT_TRUE(read("v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 3\n", MeshFormat::obj).warnings.empty());
}

TEST(Obj, ForwardReferencesAllowedButCheckedAtEnd) {
  EXPECT_EQ(read("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::obj).mesh.triangles.size(), 1u);
  EXPECT_ERROR_HAS("f 1 2 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::obj,
                   "f:1: vertex index 4 is out of range");
}

TEST(Obj, Errors) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR_HAS(v3 + "f 1 2 3 1\n", MeshFormat::obj,
                   "f:4: not a triangle mesh: face at line 4 has 4 vertices");
  EXPECT_ERROR_HAS(v3 + "f 1 2\n", MeshFormat::obj, "has 2 vertices");
  EXPECT_ERROR_HAS(v3 + "f 0 1 2\n", MeshFormat::obj, "f:4: vertex index 0 is invalid");
  EXPECT_ERROR_HAS(v3 + "f -4 1 2\n", MeshFormat::obj, "relative vertex index -4");
  EXPECT_ERROR_HAS(v3 + "f 1 2 x\n", MeshFormat::obj, "'x'");
  EXPECT_ERROR_HAS(v3 + "f 1 2 3/\\x\n", MeshFormat::obj, "f:4:");
  EXPECT_ERROR_HAS(v3 + "f 1 2 99999999999\n", MeshFormat::obj, "out of range");
  EXPECT_ERROR_HAS("v 0 0 nan\n", MeshFormat::obj, "f:1: non-finite coordinate 'nan'");
  EXPECT_ERROR_HAS("v 0 0 -inf\n", MeshFormat::obj, "non-finite");
  // Each message says how it counts: OBJ's vertex numbers from 1, as the file.
  EXPECT_ERROR_HAS("v 0 0 0\nv 0 0 nan\n", MeshFormat::obj,
                   "in vertex 2 (counting from 1, as OBJ)");
  EXPECT_ERROR_HAS("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MeshFormat::obj,
                   "vertex index 4 is out of range (OBJ counts from 1)");
  // A number beyond the doubles is named so, not as a non-finite value.
  EXPECT_ERROR_HAS("v 0 0 1e999\n", MeshFormat::obj,
                   "f:1: out-of-range (beyond double) coordinate '1e999'");
  EXPECT_ERROR_HAS("v 0 0 -.5E400\n", MeshFormat::obj, "out-of-range (beyond double)");
  EXPECT_ERROR_HAS("v 0 0 1.5.5\n", MeshFormat::obj, "'1.5.5'");
  EXPECT_ERROR_HAS("v 0 0\nf 1 1 1\n", MeshFormat::obj, "f:1: line ends where a z coordinate");
  EXPECT_ERROR_HAS("v 0 0", MeshFormat::obj, "truncated");
  EXPECT_ERROR_HAS(v3, MeshFormat::obj, "empty mesh");
  EXPECT_ERROR_HAS("", MeshFormat::obj, "empty file");
  EXPECT_ERROR_HAS(std::string("v 0 0 0\n\x01\x00 f\n", 13), MeshFormat::obj, "f:2: unexpected byte");
}

// A line ending with '\' (blanks and the line end's '\r' aside) goes on on
// the next one, as in the OBJ spec's "long lines": the file reads as the one
// written without, attributes and materials too. Later lines keep their
// numbers; a comment's '\' is text (a Windows path).
TEST(Obj, BackslashContinuesALine) {
  const std::string plain =
      "mtllib a.mtl b.mtl\n"
      "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 0.5 0.5 0.5\n"
      "vt 0.25 0.5\nvt 0.75 1\nvt 1 0\n"
      "vn 0 0 -1\nvn 0 -1 0\n"
      "f 1/1/1 3/2/1 2/3/1\n"
      "usemtl red\n"
      "f 1/1/2 2/3/2 -1/-1/-1\nf 1/2/2 4/2/2 3/2/2\nf 2/1/1 3/1/1 4/1/1\n";
  const std::string continued =
      "mtllib a.mtl \\\nb.mtl\n"
      "v 0 0 0 1 0 0\nv 1 \\\n0 0 0 1 0\nv 0 1 0 \\\r\n0 0 1\nv 0 0 1 0.5 0.5 0.5\n"
      "vt 0.25 \\  \t\n0.5\nvt 0.75 1\nvt \\\n1 \\\n0\n"
      "vn 0 0 -1\nvn 0 \\\n-1 0\n"
      "f 1/1/1 \\\n  3/2/1 2/3/1\n"
      "usemtl \\\nred\n"
      "f 1/1/2 2/3/2 -1/-1/-1\nf 1/2/2 \\\r\n4/2/2 \\\r\n3/2/2\nf 2/1/1 3/1/1 4/1/1 \\";
  const auto written = [](const ReadResult& r) {
    return write_mesh_to_memory(MeshFormat::obj, r.mesh.positions, r.mesh.triangles,
                                {.attributes = &r.attributes});
  };
  const ReadResult expected = read(plain, MeshFormat::obj);
  ASSERT_EQ(expected.attributes.corner.size(), 2u);
  ASSERT_EQ(expected.attributes.vertex.size(), 1u);
  const ReadResult r = read(continued, MeshFormat::obj);
  expect_identical(expected.mesh, r.mesh);
  EXPECT_EQ(r.attributes.material_libraries, expected.attributes.material_libraries);
  EXPECT_EQ(r.attributes.materials, expected.attributes.materials);
  EXPECT_EQ(written(r), written(expected));
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();

  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR_HAS("v 0 \\\n0 0\nv 1 0 \\\n\\\n0\nv x 0 0\n", MeshFormat::obj, "f:6: ");
  EXPECT_ERROR_HAS("v 0 0 0\nv 1 \\\nx 0\n", MeshFormat::obj, "f:2: ");  // where it starts
  EXPECT_ERROR_HAS(v3 + "f 1 \\\n2\n", MeshFormat::obj, "f:4: face at line 4 has 2 vertices");
  EXPECT_ERROR_HAS(v3 + "f 1 2 \\ 3\n", MeshFormat::obj, "f:4: ");  // not at the line's end
  const ReadResult commented =
      read("# C:\\models\\\n" + v3 + "f 1 2 3  # c \\\nf 1 3 2\n", MeshFormat::obj);
  EXPECT_EQ(commented.mesh.positions.size(), 3u);
  EXPECT_EQ(commented.mesh.triangles.size(), 2u);
  // A name whose last byte is '\' would take the next line along when read
  // back: not written, and not read (before a comment, say) to be refused later.
  EXPECT_ERROR_HAS(v3 + "usemtl red\\ # c\nf 1 2 3\n", MeshFormat::obj,
                   "f:4: material name 'red\\x5c' ends with a backslash");
  EXPECT_ERROR_HAS("mtllib a\\ b.mtl\n" + v3 + "f 1 2 3\n", MeshFormat::obj,
                   "f:1: material library name 'a\\x5c' ends with a backslash");
  for (const std::string name : {"red\\", "red\\ "}) {
    MeshAttributes a = expected.attributes;
    a.materials[0] = name;
    EXPECT_THROW((void)write_mesh_to_memory(MeshFormat::obj, r.mesh.positions, r.mesh.triangles,
                                            {.attributes = &a}),
                 InputError);
    a = expected.attributes;
    a.material_libraries[1] = name;
    EXPECT_THROW((void)write_mesh_to_memory(MeshFormat::obj, r.mesh.positions, r.mesh.triangles,
                                            {.attributes = &a}),
                 InputError);
  }
}

TEST(Obj, UnknownKeywordsWarn) {
  const ReadResult r = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nfoo bar\nf 1 2 3\n", MeshFormat::obj);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("line 4"), std::string::npos) << r.warnings[0];
}

// --- OFF -------------------------------------------------------------------

TEST(Off, HeaderVariants) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  for (const std::string header :
       {"OFF\n4 4 0\n", "OFF\n4 4 6\n", "OFF 4 4 0\n", "OFF\r\n\r\n# c\n4 4 1500\n\n", "4 4 0\n",
        "OFF\n4 4\n"}) {
    SCOPED_TRACE(header);
    expect_identical(unit_tetrahedron(), read(header + body, MeshFormat::off).mesh);
  }
  // Blank lines and comments anywhere, colours after the values.
  const std::string spaced =
      "OFF\n4 4 0\n\n0 0 0 # a\n1 0 0 255 0 0\n\n0 1 0\n0 0 1\n# faces\n3 0 2 1 1 0 0\n3 0 1 3\n"
      "3 0 3 2\n\n3 1 2 3\n\n";
  const ReadResult r = read(spaced, MeshFormat::off);
  expect_identical(unit_tetrahedron(), r.mesh);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("on 1 vertex and 1 face lines"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(read("OFF\n" + std::string("4 4 0\n") + body, MeshFormat::off).warnings.empty());
}

// --- line ends and byte order marks, for every format --------------------------

// The same file with its line ends turned into old Mac OS carriage returns
// reads to the same mesh, and a UTF-8 byte order mark in front changes nothing.
TEST(TextForms, CarriageReturnLineEndsAndByteOrderMark) {
  IndexedMesh tet = unit_tetrahedron();
  // A coordinate whose binary double holds the byte 0x0D, which a binary body
  // must keep: 1 + 13 * 2^-52 is 0D 00 00 00 00 00 F0 3F in little endian.
  tet.positions[1].x() = 1.0 + 13 * 0x1.0p-52;
  const auto cr_only = [](std::string text) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') {
        out += '\r';
      } else {
        out += text[i];
      }
    }
    return out;
  };
  struct Case {
    MeshFormat format;
    WriteOptions options;
    const char* name;
  };
  for (const Case& c : {Case{MeshFormat::obj, {}, "obj"}, Case{MeshFormat::off, {}, "off"},
                        Case{MeshFormat::ply, {.ply_ascii = true}, "ascii ply"}}) {
    SCOPED_TRACE(c.name);
    const std::string lf = write_mesh_to_memory(c.format, tet.positions, tet.triangles, c.options);
    expect_identical(tet, read(cr_only(lf), c.format).mesh);
    expect_identical(tet, read("\xEF\xBB\xBF" + lf, c.format).mesh);
    expect_identical(tet, read("\xEF\xBB\xBF" + cr_only(lf), c.format).mesh);
  }
  // Line ends mixed in one file: '\r\n', lone '\r' and '\n'.
  for (const Case& c : {Case{MeshFormat::obj, {}, "obj"}, Case{MeshFormat::off, {}, "off"},
                        Case{MeshFormat::ply, {.ply_ascii = true}, "ascii ply"}}) {
    SCOPED_TRACE(std::string("mixed ") + c.name);
    std::string text = write_mesh_to_memory(c.format, tet.positions, tet.triangles, c.options);
    int k = 0;
    std::string mixed;
    for (const char ch : text) {
      if (ch == '\n') {
        mixed += ++k % 3 == 0 ? "\r" : k % 3 == 1 ? "\r\n" : "\n";
      } else {
        mixed += ch;
      }
    }
    expect_identical(tet, read(mixed, c.format).mesh);
  }
  // Binary PLY: only the header's line ends are carriage returns.
  const std::string binary = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles);
  const std::size_t body = binary.find("end_header\n") + 11;
  ASSERT_NE(binary.find('\r', body), std::string::npos) << "the body must hold a 0x0D byte";
  const std::string cr_header = cr_only(binary.substr(0, body)) + binary.substr(body);
  expect_identical(tet, read(cr_header, MeshFormat::ply).mesh);
  expect_identical(tet, read("\xEF\xBB\xBF" + binary, MeshFormat::ply).mesh);
  // ASCII STL (welded, so compared by its triangles' corners).
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  const ReadResult from_lf = read(stl, MeshFormat::stl);
  const ReadResult from_cr = read(cr_only(stl), MeshFormat::stl);
  expect_identical(from_lf.mesh, from_cr.mesh);
  EXPECT_EQ(from_cr.mesh.triangles.size(), 1u);
}

// A CRLF file converted to CRLF again ends its lines "\r\r\n": one line end
// (the '\r's before a '\n' belong to it), so a binary PLY body starts right
// after end_header's, whatever bytes it starts with, and line numbers count
// such a line end once.
TEST(TextForms, RunsOfCarriageReturnsBeforeALineFeedAreOneLineEnd) {
  // `text` with its first `until` bytes' '\n's made `end`.
  const auto with_line_end = [](const std::string& text, std::size_t until,
                                const std::string& end) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (i < until && text[i] == '\n') {
        out += end;
      } else {
        out += text[i];
      }
    }
    return out;
  };
  // 1 + 13 * 2^-52 and 1 + 10 * 2^-52 start (little endian) with the bytes
  // 0x0D and 0x0A: on vertex 0, the first byte of the body.
  for (const double first_x : {0.0, 1.0 + 13 * 0x1.0p-52, 1.0 + 10 * 0x1.0p-52}) {
    IndexedMesh tet = unit_tetrahedron();
    tet.positions[0].x() = first_x;
    tet.positions[1].x() = 1.0 + 13 * 0x1.0p-52;  // a 0x0D byte inside the body
    const std::string binary = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles);
    const std::size_t body = binary.find("end_header\n") + 11;
    for (const std::string end : {"\r\r\n", "\r\r\r\n"}) {
      SCOPED_TRACE(::testing::Message() << "x " << first_x << ", line ends of " << end.size()
                                        << " bytes");
      expect_identical(tet, read(with_line_end(binary, body, end), MeshFormat::ply).mesh);
      // Mixed with the other line ends in the header: the first line's, '\n',
      // then a lone '\r' too.
      std::string mixed = with_line_end(binary, body, end);
      mixed.replace(mixed.find(end), end.size(), "\n");
      expect_identical(tet, read(mixed, MeshFormat::ply).mesh);
      mixed.replace(mixed.find(end), end.size(), "\r");
      expect_identical(tet, read(mixed, MeshFormat::ply).mesh);
    }
    // Old Mac OS line ends (each a lone '\r') leave end_header's one byte: a
    // body starting with 0x0A or 0x0D keeps it.
    SCOPED_TRACE("lone carriage returns");
    expect_identical(tet, read(with_line_end(binary, body, "\r"), MeshFormat::ply).mesh);
  }
  // Text files: the same mesh, and errors on the line the file has them.
  const IndexedMesh tet = unit_tetrahedron();
  for (const MeshFormat format : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply}) {
    SCOPED_TRACE(to_string(format));
    const std::string lf =
        write_mesh_to_memory(format, tet.positions, tet.triangles, {.ply_ascii = true});
    const std::string crcrlf = with_line_end(lf, lf.size(), "\r\r\n");
    expect_identical(tet, read(crcrlf, format).mesh);
    expect_identical(tet, read(crcrlf + "\r\r\n", format).mesh);
  }
  EXPECT_ERROR_HAS("v 0 0 0\r\r\nv 1 0 0\r\r\nv 0 x 0\r\r\n", MeshFormat::obj, "f:3: ");
  EXPECT_ERROR_HAS("OFF\r\r\n3 1 0\r\r\n0 0 0\r\r\n1 0 0\r\r\n0 one 0\r\r\n", MeshFormat::off,
                   "f:5: ");
  EXPECT_ERROR_HAS(
      "ply\r\r\nformat ascii 1.0\r\r\nelement vertex 3\r\r\nproperty float x\r\r\nfoo\r\r\n",
      MeshFormat::ply, "f:5: ");
}

TEST(Off, Errors) {
  const std::string v4 = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  EXPECT_ERROR_HAS("OFF\n4 1 0\n" + v4 + "4 0 1 2 3\n", MeshFormat::off,
                   "f:7: not a triangle mesh: face at line 7 has 4 vertices");
  EXPECT_ERROR_HAS("OFF\n4 1 0\n" + v4 + "3 0 1 -1\n", MeshFormat::off, "vertex index -1 is out of range");
  EXPECT_ERROR_HAS("OFF\n4 1 0\n" + v4 + "3 0 1 4\n", MeshFormat::off, "vertex index 4 is out of range");
  EXPECT_ERROR_HAS("OFF\n4 2 0\n" + v4 + "3 0 1 2\n", MeshFormat::off,
                   "truncated: header promises 2 faces, file ends after 1 face");
  EXPECT_ERROR_HAS("OFF\n4 2 0\n" + v4 + "3 0 1 2\n3 0", MeshFormat::off,
                   "truncated: header promises 2 faces, file ends in face 1 (counting from 0)");
  EXPECT_ERROR_HAS("OFF\n5 1 0\n" + v4, MeshFormat::off, "truncated: header promises 5 vertices");
  EXPECT_ERROR_HAS("OFF\n4 1 0\n" + v4 + "3 0 1 2\n3 0 1 3\n", MeshFormat::off, "counts are wrong");
  EXPECT_ERROR_HAS("OFF\nfour four zero\n", MeshFormat::off, "f:2: expected the vertex count, found 'four'");
  EXPECT_ERROR_HAS("OFF\n-4 1 0\n", MeshFormat::off, "negative");
  EXPECT_ERROR_HAS("OFF\n4 0 0\n" + v4, MeshFormat::off, "empty mesh");
  EXPECT_ERROR_HAS("NOPE\n", MeshFormat::off, "not an OFF file");
  EXPECT_ERROR_HAS("4OFF\n", MeshFormat::off, "only 3D");
  EXPECT_ERROR_HAS("OFF\n1 1 0\ninf 0 0\n", MeshFormat::off, "f:3: non-finite coordinate 'inf'");
  EXPECT_ERROR_HAS("OFF\n1 1 0\n1e400 0 0\n", MeshFormat::off,
                   "f:3: out-of-range (beyond double) coordinate '1e400'");
  EXPECT_ERROR_HAS("OFF\n2 1 0\n0 0 0\ninf 0 0\n", MeshFormat::off, "in vertex 1 (counting from 0)");
}

// --- PLY -------------------------------------------------------------------

// A PLY with awkward types: x float, y double, z short; an extra vertex
// property; faces with a ushort count and uint indices plus an extra
// property; an extra element with a list before the faces.
const char* const awkward_header_tail =
    "element vertex 4\n"
    "property float x\nproperty double y\nproperty int16 z\nproperty uchar red\n"
    "element material 2\nproperty list uchar float weights\nproperty int id\n"
    "element face 4\nproperty int8 flags\nproperty list ushort uint vertex_indices\n"
    "end_header\n";

struct AwkwardVertex {
  float x;
  double y;
  std::int16_t z;
};
const AwkwardVertex awkward_vertices[4] = {{0.5f, -0.25, 3}, {1.25f, 1e-310, -7}, {-3.0f, 1e300, 0}, {0.0f, -0.0, 32767}};

IndexedMesh awkward_expected() {
  IndexedMesh m = unit_tetrahedron();
  for (int i = 0; i < 4; ++i) {
    m.positions[static_cast<std::size_t>(i)] =
        Vec3(awkward_vertices[i].x, awkward_vertices[i].y, awkward_vertices[i].z);
  }
  return m;
}

std::string awkward_binary(bool big) {
  Bytes b(big);
  b.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\ncomment hand made\n" + awkward_header_tail);
  for (const AwkwardVertex& v : awkward_vertices) b.put(v.x).put(v.y).put(v.z).put(std::uint8_t{200});
  b.put(std::uint8_t{2}).put(1.5f).put(2.5f).put(std::int32_t{7});
  b.put(std::uint8_t{0}).put(std::int32_t{8});
  for (const Triangle& t : unit_tetrahedron().triangles) {
    b.put(std::int8_t{-1}).put(std::uint16_t{3});
    for (const std::uint32_t v : t) b.put(v);
  }
  return b.data;
}

std::string awkward_ascii() {
  std::string s = std::string("ply\r\nformat ascii 1.0\r\n") + awkward_header_tail;
  s += "0.5 -0.25 3 200\n1.25 1e-310 -7 200\n-3 1e300 0 200\n0 -0 32767 200\n";
  s += "2 1.5 2.5 7\n0 8\n";
  s += "-1 3 0 2 1\n-1 3 0 1 3\n-1\n3\n0\n3 2\n-1 3 1 2 3\n";  // items may wrap lines
  return s;
}

TEST(Ply, AsciiLittleAndBigEndianAgree) {
  const IndexedMesh expected = awkward_expected();
  const ReadResult ascii = read(awkward_ascii(), MeshFormat::ply);
  const ReadResult little = read(awkward_binary(false), MeshFormat::ply);
  const ReadResult big = read(awkward_binary(true), MeshFormat::ply);
  expect_identical(expected, ascii.mesh);
  expect_identical(expected, little.mesh);
  expect_identical(expected, big.mesh);
  // A lone `red` is no colour: a generic attribute of its own, in its type.
  for (const ReadResult* r : {&ascii, &little, &big}) {
    ASSERT_EQ(r->attributes.vertex.size(), 1u);
    EXPECT_EQ(r->attributes.vertex[0].name, "red");
    EXPECT_EQ(r->attributes.vertex[0].kind, AttributeKind::generic);
    EXPECT_EQ(r->attributes.vertex[0].type, ScalarType::uint8);
    EXPECT_EQ(r->attributes.vertex[0].values, std::vector<double>(4, 200.0));
  }
  ASSERT_FALSE(big.warnings.empty());
  EXPECT_EQ(big.warnings[0].find("vertex.red"), std::string::npos) << big.warnings[0];
  EXPECT_NE(big.warnings[0].find("material"), std::string::npos) << big.warnings[0];
}

TEST(Ply, BigEndianDoubleFile) {
  // Built by hand, byte by byte, rather than by our writer.
  Bytes b(true);
  b.text("ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float64 x\n"
         "property float64 y\nproperty float64 z\nelement face 1\n"
         "property list uint8 int32 vertex_index\nend_header\n");
  const double c[9] = {0.1, 0.2, 0.3, -1e-320, 4e300, -0.0, 1, 2, 3};
  for (const double v : c) b.put(v);
  b.put(std::uint8_t{3}).put(std::int32_t{2}).put(std::int32_t{0}).put(std::int32_t{1});
  const ReadResult r = read(b.data, MeshFormat::ply);
  IndexedMesh expected;
  expected.positions = {Vec3(0.1, 0.2, 0.3), Vec3(-1e-320, 4e300, -0.0), Vec3(1, 2, 3)};
  expected.triangles = {{2, 0, 1}};
  expect_identical(expected, r.mesh);
}

// Vertices 0..5; strip A = 0 1 2 3, restart, strip B = 3 4 5 5 1 2 with a
// degenerate joint at 5 5.
std::vector<std::int32_t> strip_indices() { return {0, 1, 2, 3, -1, 3, 4, 5, 5, 1, 2}; }
std::vector<Triangle> strip_triangles() {
  // A: k=0 (0,1,2), k=1 (2,1,3). B: k=0 (3,4,5), k=1 (5,4,5) and k=2 (5,5,1)
  // dropped, k=3 (1,5,2).
  return {{0, 1, 2}, {2, 1, 3}, {3, 4, 5}, {1, 5, 2}};
}

TEST(Ply, TristripsBinaryAndAscii) {
  const std::string header_tail =
      " 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  Bytes b;
  b.text("ply\nformat binary_little_endian" + header_tail);
  std::string ascii = "ply\nformat ascii" + header_tail;
  for (int i = 0; i < 6; ++i) {
    b.put(static_cast<float>(i)).put(0.5f).put(-1.0f);
    ascii += std::to_string(i) + " 0.5 -1\n";
  }
  const auto s = strip_indices();
  b.put(static_cast<std::int32_t>(s.size()));
  ascii += std::to_string(s.size());
  for (const std::int32_t v : s) {
    b.put(v);
    ascii += " " + std::to_string(v);
  }
  ascii += "\n";
  for (const std::string& data : {b.data, ascii}) {
    const ReadResult r = read(data, MeshFormat::ply);
    ASSERT_EQ(r.mesh.positions.size(), 6u);
    EXPECT_EQ(r.mesh.triangles, strip_triangles());
  }
}

TEST(Ply, FaceAndStripIndexRange) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string v = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string strip = "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  EXPECT_ERROR_HAS(head + face + v + "3 0 1 3\n", MeshFormat::ply, "vertex index 3 is out of range");
  EXPECT_ERROR_HAS(head + face + v + "3 0 1 -1\n", MeshFormat::ply, "vertex index -1 is out of range");
  EXPECT_ERROR_HAS(head + face + v + "4 0 1 2 0\n", MeshFormat::ply,
                   "f:13: not a triangle mesh: face at line 13 has 4 vertices");
  EXPECT_ERROR_HAS(head + strip + v + "3 0 1 -2\n", MeshFormat::ply, "vertex index -2 is out of range");
  EXPECT_ERROR_HAS(head + face + v + "3 0 1 2\n7\n", MeshFormat::ply, "after the last element");
  EXPECT_ERROR_HAS(head + face + v + "3 0 1", MeshFormat::ply, "truncated");
  EXPECT_ERROR_HAS(head + face + "0 0 nan\n", MeshFormat::ply, "non-finite");
  EXPECT_ERROR_HAS(head + face + v, MeshFormat::ply, "truncated: header promises 1 face elements");
}

TEST(Ply, BinaryErrorsNameTheElement) {
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  Bytes b;
  b.text(head);
  for (int i = 0; i < 9; ++i) b.put(static_cast<float>(i % 3 == 0));
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  const std::string one_face = b.data;
  EXPECT_ERROR_HAS(one_face, MeshFormat::ply,
                   "f: element face 1: truncated: header promises 2 face elements");
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  EXPECT_NO_THROW(read(b.data, MeshFormat::ply));
  EXPECT_ERROR_HAS(b.data + "xyz", MeshFormat::ply, "3 trailing bytes after the last element");
  Bytes quad;
  quad.text(head);
  for (int i = 0; i < 9; ++i) quad.put(0.0f);
  quad.put(std::uint8_t{4}).put(0).put(1).put(2).put(0);
  quad.put(std::uint8_t{3}).put(0).put(1).put(2);
  EXPECT_ERROR_HAS(quad.data, MeshFormat::ply, "f: element face 0: not a triangle mesh: face has 4 vertices");
  Bytes range;
  range.text(head);
  for (int i = 0; i < 9; ++i) range.put(0.0f);
  range.put(std::uint8_t{3}).put(0).put(1).put(2);
  range.put(std::uint8_t{3}).put(0).put(1).put(3);
  EXPECT_ERROR_HAS(range.data, MeshFormat::ply, "f: element face 1: vertex index 3 is out of range");
  Bytes inf;
  inf.text(head);
  for (int i = 0; i < 9; ++i) inf.put(i == 4 ? std::numeric_limits<float>::infinity() : 0.0f);
  inf.put(std::uint8_t{3}).put(0).put(1).put(2);
  inf.put(std::uint8_t{3}).put(0).put(1).put(2);
  EXPECT_ERROR_HAS(inf.data, MeshFormat::ply, "f: element vertex 1: non-finite coordinate");
}

TEST(Ply, HeaderErrors) {
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nelement vertex two\nend_header\n", MeshFormat::ply,
                   "f:3: header parse error: element count 'two'");
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
                   MeshFormat::ply, "lacks an x, y or z");
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nelement vertex 0\n", MeshFormat::ply, "end_header");
  EXPECT_ERROR_HAS("ply\nformat xml 1.0\n", MeshFormat::ply, "unknown PLY format");
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nproperty float x\n", MeshFormat::ply, "before any");
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nelement v 1\nproperty quad x\n", MeshFormat::ply,
                   "unknown property type");
  EXPECT_ERROR_HAS("plx\n", MeshFormat::ply, "not a PLY file");
  EXPECT_ERROR_HAS("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list float int vertex_indices\n"
                   "end_header\n",
                   MeshFormat::ply, "integer");
}

// A header of millions of property lines is refused before it costs memory
// (a 52 MB one once took 300 MB); real meshes have a handful.
TEST(Ply, HugeHeadersAreRefused) {
  std::string many_properties = "ply\nformat ascii 1.0\nelement vertex 0\n";
  for (int i = 0; i < 20000; ++i) many_properties += "property float p" + std::to_string(i) + "\n";
  many_properties += "end_header\n";
  EXPECT_ERROR_HAS(many_properties, MeshFormat::ply, "more than 16384 properties");
  std::string many_elements = "ply\nformat ascii 1.0\n";
  for (int i = 0; i < 2000; ++i) many_elements += "element e" + std::to_string(i) + " 0\n";
  many_elements += "end_header\n";
  EXPECT_ERROR_HAS(many_elements, MeshFormat::ply, "more than 1024 elements");
  // Thousands of skipped (face) properties make one short warning.
  std::string skipped = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                        "property float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\n";
  for (int i = 0; i < 3000; ++i) skipped += "property uchar p" + std::to_string(i) + "\n";
  skipped += "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2";
  for (int i = 0; i < 3000; ++i) skipped += " 7";
  skipped += "\n";
  const ReadResult r = read(skipped, MeshFormat::ply);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_LT(r.warnings[0].size(), 400u) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("and 2984 more"), std::string::npos) << r.warnings[0];
  // Comments cost nothing and are not limited.
  std::string comments = "ply\nformat ascii 1.0\n";
  for (int i = 0; i < 20000; ++i) comments += "comment " + std::to_string(i) + "\n";
  comments +=
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(read(comments, MeshFormat::ply).mesh.triangles.size(), 1u);
}

// --- STL -------------------------------------------------------------------

std::string binary_stl_tetrahedron(const std::string& header80) {
  Bytes b;
  std::string header = header80;
  header.resize(80, ' ');
  b.text(header);
  const IndexedMesh tet = unit_tetrahedron();
  b.put(static_cast<std::uint32_t>(tet.triangles.size()));
  for (const Triangle& t : tet.triangles) {
    b.put(0.0f).put(0.0f).put(0.0f);
    for (const std::uint32_t v : t) {
      for (int k = 0; k < 3; ++k) b.put(static_cast<float>(tet.positions[v][k]));
    }
    b.put(std::uint16_t{0});
  }
  return b.data;
}

TEST(Stl, BinaryTetrahedronIsWelded) {
  for (const std::string header : {"made by hand", "solid but binary"}) {
    const ReadResult r = read(binary_stl_tetrahedron(header), MeshFormat::stl);
    EXPECT_EQ(r.mesh.positions.size(), 4u);
    EXPECT_EQ(r.mesh.triangles.size(), 4u);
    // First-appearance order: the tetrahedron's corners appear as 0, 2, 1, 3.
    IndexedMesh expected;
    const IndexedMesh tet = unit_tetrahedron();
    expected.positions = {tet.positions[0], tet.positions[2], tet.positions[1], tet.positions[3]};
    expected.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}};
    expect_identical(expected, r.mesh);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("welded 8 of 12"), std::string::npos) << r.warnings[0];
  }
}

TEST(Stl, Ascii) {
  const std::string stl =
      "solid tet\n"
      "  facet normal 0 0 -1\n    outer loop\n      vertex 0 0 0\n      vertex 0 1 0\n"
      "      vertex 1 0 0\n    endloop\n  endfacet\n"
      "  FACET NORMAL nan nan nan\n    OUTER LOOP\n      VERTEX 0 0 0\n      VERTEX 1 0 0\n"
      "      VERTEX 0 0 1\n    ENDLOOP\n  ENDFACET\n"
      "endsolid tet\nsolid second\n facet normal 0 0 0\n outer loop\n vertex 0 0 0\n vertex 0 0 1\n"
      " vertex 0 1 0\n endloop\n endfacet\n facet normal 1 1 1\n outer loop\n vertex 1 0 0\n"
      " vertex 0 1 0\n vertex 0 0 1\n endloop\n endfacet\nendsolid second\n";
  const ReadResult r = read(stl, MeshFormat::stl);
  IndexedMesh expected;
  expected.positions = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
  expected.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}};
  expect_identical(expected, r.mesh);
}

TEST(Stl, Errors) {
  const std::string good = binary_stl_tetrahedron("x");
  EXPECT_ERROR_HAS(good.substr(0, good.size() - 7), MeshFormat::stl, "wrong size");
  EXPECT_ERROR_HAS(good + "z", MeshFormat::stl, "wrong size");
  EXPECT_ERROR_HAS("hello", MeshFormat::stl, "not an STL file");
  EXPECT_ERROR_HAS("solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                   "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n",
                   MeshFormat::stl, "not a triangle mesh: facet at line 2 has 4 vertices");
  EXPECT_ERROR_HAS("solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0", MeshFormat::stl,
                   "truncated");
  EXPECT_ERROR_HAS("solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 inf\n",
                   MeshFormat::stl, "non-finite");
  EXPECT_ERROR_HAS("solid x\nendsolid x\n", MeshFormat::stl, "empty mesh");
  std::string nan_stl = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_stl.data() + 84 + 50 * 2 + 12 + 4, &nan, 4);
  EXPECT_ERROR_HAS(nan_stl, MeshFormat::stl, "f: element facet 2: non-finite coordinate");
}

// --- robustness --------------------------------------------------------------

// Every prefix and many random corruptions of small valid files either read
// or throw delmesh::Error; nothing else escapes and nothing crashes.
TEST(Robustness, PrefixesAndCorruptions) {
  const IndexedMesh tet = unit_tetrahedron();
  struct Sample {
    MeshFormat format;
    std::string data;
  };
  std::vector<Sample> samples = {
      {MeshFormat::obj, write_mesh_to_memory(MeshFormat::obj, tet.positions, tet.triangles)},
      {MeshFormat::off, write_mesh_to_memory(MeshFormat::off, tet.positions, tet.triangles)},
      {MeshFormat::ply, write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles)},
      {MeshFormat::ply, write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles, {.ply_ascii = true})},
      {MeshFormat::ply, awkward_binary(true)},
      {MeshFormat::ply, awkward_ascii()},
      {MeshFormat::stl, write_mesh_to_memory(MeshFormat::stl, tet.positions, tet.triangles)},
  };
  std::mt19937 rng(12345);
  for (const Sample& s : samples) {
    for (std::size_t n = 0; n < s.data.size(); ++n) {
      try {
        (void)read(s.data.substr(0, n), s.format);
      } catch (const Error&) {
      }
    }
    for (int trial = 0; trial < 300; ++trial) {
      std::string d = s.data;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int i = 0; i < flips; ++i) d[rng() % d.size()] = static_cast<char>(rng() & 0xff);
      try {
        (void)read(d, s.format);
      } catch (const Error&) {
      }
    }
  }
}

// A review's silent corruption: a comment saying "format ascii" (or
// "end_header") made the line-end repair treat a binary body as text, and
// turn its 0x0D bytes into 0x0A. The header is now read line by line.
TEST(Ply, CommentsThatLookLikeHeaderLinesLeaveABinaryBodyAlone) {
  IndexedMesh tet = unit_tetrahedron();
  tet.positions[1].x() = 1.0 + 13 * 0x1.0p-52;  // holds the byte 0x0D
  const std::string binary = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles);
  const std::size_t format_end = binary.find('\n', binary.find("format")) + 1;
  for (const std::string comment :
       {"comment format ascii 1.0\n", "comment end_header\n", "obj_info format ascii\n"}) {
    SCOPED_TRACE(comment);
    std::string with = binary;
    with.insert(format_end, comment);
    ASSERT_NE(with.find('\r', with.find("end_header\n", format_end + comment.size())),
              std::string::npos);
    expect_identical(tet, read(with, MeshFormat::ply).mesh);
    // A lone CR in the header still makes the header's line ends LF.
    std::string cr = with;
    cr[cr.find('\n')] = '\r';
    expect_identical(tet, read(cr, MeshFormat::ply).mesh);
  }
}

// PLY header comments and obj_info lines come back from the PLY writer (a
// TextureFile comment is the file's texture link); other formats name them
// as dropped.
TEST(Ply, HeaderCommentsSurviveAPlyRoundTripAndAreNamedWhenDropped) {
  const IndexedMesh tet = unit_tetrahedron();
  std::string ply = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles,
                                         {.ply_ascii = true});
  const std::size_t at = ply.find('\n', ply.find("format")) + 1;
  ply.insert(at, "comment TextureFile skin.png\nobj_info  made by hand \n");
  const ReadResult r = read(ply, MeshFormat::ply);
  const std::string ours = "comment written by delmesh";
  EXPECT_EQ(r.attributes.comments,
            (std::vector<std::string>{"comment TextureFile skin.png", "obj_info  made by hand", ours}));
  EXPECT_TRUE(r.attributes.empty());  // comments alone are no attribute
  for (const bool ascii : {true, false}) {
    const std::string again = write_mesh_to_memory(MeshFormat::ply, r.mesh.positions,
                                                   r.mesh.triangles,
                                                   {.ply_ascii = ascii, .attributes = &r.attributes});
    // Ours once, then the file's, on every round trip.
    const std::vector<std::string> expected = {ours, "comment TextureFile skin.png",
                                               "obj_info  made by hand"};
    const ReadResult back = read(again, MeshFormat::ply);
    EXPECT_EQ(back.attributes.comments, expected);
    EXPECT_EQ(read(write_mesh_to_memory(MeshFormat::ply, back.mesh.positions, back.mesh.triangles,
                                        {.attributes = &back.attributes}),
                   MeshFormat::ply)
                  .attributes.comments,
              expected);
  }
  // OBJ and OFF keep them as comment lines, and read as before; STL says.
  for (const MeshFormat f : {MeshFormat::obj, MeshFormat::off}) {
    std::ostringstream out;
    EXPECT_TRUE(
        write_mesh(out, f, r.mesh.positions, r.mesh.triangles, {.attributes = &r.attributes}).empty());
    EXPECT_NE(out.str().find("# comment TextureFile skin.png\n# obj_info  made by hand\n"),
              std::string::npos)
        << out.str();
    expect_identical(r.mesh, read(out.str(), f).mesh);
  }
  std::ostringstream stl;
  EXPECT_TRUE(has_warning(write_mesh(stl, MeshFormat::stl, r.mesh.positions, r.mesh.triangles,
                                     {.attributes = &r.attributes}),
                          "PLY header comments (2)"));  // ours not counted
}

// STL corners at -0 and +0 are one point (a closed surface must not open
// along them); the first corner's bits are kept.
TEST(Stl, SignedZerosAreOnePoint) {
  const std::string stl =
      "solid t\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex -0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 -0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 -0\nvertex 0 0 1\nendloop\nendfacet\n"
      "endsolid t\n";
  const ReadResult r = read(stl, MeshFormat::stl);
  ASSERT_EQ(r.mesh.positions.size(), 4u);
  for (const Vec3& p : r.mesh.positions)
    for (int k = 0; k < 3; ++k) EXPECT_FALSE(std::signbit(p[k])) << "the first corner's bits";
  IndexedMesh expected;
  expected.positions = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
  expected.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}};
  expect_identical(expected, r.mesh);
}

// Per-facet attribute bytes (colours in some programs' files) are not kept:
// said in a warning, as every other dropped attribute is.
TEST(Stl, AttributeBytesAreNamedAsNotKept) {
  std::string stl = binary_stl_tetrahedron("made by hand");
  EXPECT_EQ(read(stl, MeshFormat::stl).warnings.size(), 1u);  // the weld's only
  stl[84 + 48] = '\x1f';  // the first facet's attribute
  std::vector<std::string> w = read(stl, MeshFormat::stl).warnings;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[1].find("attribute bytes of 1 of 4 facets"), std::string::npos) << w[1];
  std::string colored = binary_stl_tetrahedron("COLOR=\x80\x80\x80\xff");
  w = read(colored, MeshFormat::stl).warnings;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[1].find("COLOR="), std::string::npos) << w[1];
}

// An ascii STL may start with a byte order mark, as the other text formats.
TEST(Stl, AsciiAfterAByteOrderMark) {
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  expect_identical(read(stl, MeshFormat::stl).mesh, read("\xEF\xBB\xBF" + stl, MeshFormat::stl).mesh);
}

// A NaN in an attribute (normals of isolated or degenerate vertices, from
// some exporters) spoils that attribute, not the mesh: it is dropped with a
// warning naming the value, in ascii and binary files alike.
TEST(Ply, NonFiniteAttributeValuesDropTheirAttributeOnly) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body =
      "0 0 0 0 0 1 1 2 3\n1 0 0 0 0 1 4 5 6\n0 1 0 nan nan nan 7 8 9\n0 0 1 0 0 1 10 11 12\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const ReadResult r = read(header + body, MeshFormat::ply);
  EXPECT_EQ(r.mesh.positions.size(), 4u);
  ASSERT_EQ(r.attributes.vertex.size(), 1u);
  EXPECT_EQ(r.attributes.vertex[0].name, "color");
  EXPECT_EQ(r.attributes.vertex[0].values[7], 8.0);
  EXPECT_TRUE(has_warning(r.warnings, "dropped vertex attribute 'normal': vertex 2"));
  // A binary file: a float property after the three doubles.
  IndexedMesh tet = unit_tetrahedron();
  MeshAttributes a;
  a.vertex.push_back({"quality", AttributeKind::generic, {"quality"}, ScalarType::float32,
                      {1, 2, 3, 4}});
  std::string file = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles,
                                          {.attributes = &a});
  // The third vertex's quality, a float after its three doubles, made NaN.
  const std::size_t body_at = file.find("end_header\n") + 11;
  const std::size_t at = body_at + 2 * (3 * 8 + 4) + 3 * 8;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(file.data() + at, &nan, 4);
  const ReadResult b = read(file, MeshFormat::ply);
  EXPECT_TRUE(b.attributes.vertex.empty());
  expect_identical(tet, b.mesh);
}

// OFF as PLY: a NaN normal drops the normals, the colours stay.
TEST(Off, NonFiniteAttributeValuesDropTheirAttributeOnly) {
  const std::string off =
      "CNOFF\n4 4 0\n0 0 0 0 0 1 10 20 30\n1 0 0 nan 0 1 40 50 60\n0 1 0 0 0 1 70 80 90\n"
      "0 0 1 0 0 1 1 2 3\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const ReadResult r = read(off, MeshFormat::off);
  expect_identical(unit_tetrahedron(), r.mesh);
  ASSERT_EQ(r.attributes.vertex.size(), 1u);
  EXPECT_EQ(r.attributes.vertex[0].name, "color");
  EXPECT_EQ(r.attributes.vertex[0].values[4], 50.0);
  EXPECT_TRUE(has_warning(r.warnings, "dropped vertex attribute 'normal': vertex 1"));
}

// From a second review: the pre-scan's blanks are the reader's ('\f', '\v'),
// so a binary body after "end_header\f" is left alone; a comment with a NUL
// byte (which no writer gives back) is skipped with a warning, not kept to
// fail every later write; our own comment is not counted as the file's.
TEST(Ply, HeaderPreScanAndCommentsAgreeWithTheReader) {
  IndexedMesh tet = unit_tetrahedron();
  tet.positions[1].x() = 1.0 + 13 * 0x1.0p-52;  // holds the byte 0x0D
  const std::string binary = write_mesh_to_memory(MeshFormat::ply, tet.positions, tet.triangles);
  std::string cr;  // every header line end a lone '\r', end_header followed by '\f'
  const std::size_t body = binary.find("end_header\n") + 11;
  for (std::size_t k = 0; k < body; ++k) cr += binary[k] == '\n' ? '\r' : binary[k];
  cr.insert(body - 1, "\f");
  cr += binary.substr(body);
  expect_identical(tet, read(cr, MeshFormat::ply).mesh);

  std::string nul = binary;
  nul.insert(nul.find('\n', nul.find("format")) + 1, std::string("comment a\0b\n", 12));
  const ReadResult r = read(nul, MeshFormat::ply);
  expect_identical(tet, r.mesh);
  EXPECT_EQ(r.attributes.comments, std::vector<std::string>{"comment written by delmesh"});
  EXPECT_TRUE(has_warning(r.warnings, "NUL byte"));
  for (const MeshFormat f : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply, MeshFormat::stl}) {
    std::ostringstream out;
    for (const std::string& w :
         write_mesh(out, f, r.mesh.positions, r.mesh.triangles, {.attributes = &r.attributes}))
      EXPECT_EQ(w.find("comments"), std::string::npos) << w;
  }
  // Only COLOR= in a binary STL's header: said so, without "0 of 4 facets".
  const std::vector<std::string> w =
      read(binary_stl_tetrahedron("COLOR=\x80\x80\x80\xff"), MeshFormat::stl).warnings;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1].find("facets"), std::string::npos) << w[1];
}

}  // namespace
}  // namespace delmesh
