// Round trips through every writer and reader, format detection, and the
// behaviour of write_mesh / read_mesh on the file system.

#include "delmesh/io/mesh_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/validate.h"
#include "delmesh/generate/generate.h"
#include "io/io_test_util.h"

namespace delmesh {
namespace {

using io_test::expect_identical;
using io_test::random_mesh;
using io_test::rounded_to_float;

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool any_contains(const std::vector<std::string>& warnings, const std::string& needle) {
  for (const auto& w : warnings) {
    if (w.find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(FormatFromPath, ExtensionsAnyCase) {
  EXPECT_EQ(format_from_path("a/b/mesh.obj"), MeshFormat::obj);
  EXPECT_EQ(format_from_path("MESH.OBJ"), MeshFormat::obj);
  EXPECT_EQ(format_from_path("x.Off"), MeshFormat::off);
  EXPECT_EQ(format_from_path("x.PlY"), MeshFormat::ply);
  EXPECT_EQ(format_from_path("x.stl"), MeshFormat::stl);
  EXPECT_STREQ(to_string(MeshFormat::ply), "ply");
  EXPECT_THROW(format_from_path("mesh.txt"), InputError);
  EXPECT_THROW(format_from_path("mesh"), InputError);
  try {
    format_from_path("dir/mesh.xyz");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.xyz"), std::string::npos) << e.what();
  }
}

// Text formats and binary double PLY must give back exactly the doubles
// written, including denormals, extreme exponents and -0.0, and keep
// unreferenced vertices at their indices.
class ExactRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(ExactRoundTrip, BitIdentical) {
  const int mode = GetParam();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const IndexedMesh mesh = random_mesh(seed, 300);
    MeshFormat format = MeshFormat::obj;
    WriteOptions options;
    switch (mode) {
      case 0: format = MeshFormat::obj; break;
      case 1: format = MeshFormat::off; break;
      case 2: format = MeshFormat::ply; break;
      default: format = MeshFormat::ply; options.ply_ascii = true; break;
    }
    const std::string bytes = write_mesh_to_memory(format, mesh.positions, mesh.triangles, options);
    const ReadResult back = read_mesh_from_memory(bytes, format, "roundtrip");
    EXPECT_EQ(back.format, format);
    expect_identical(mesh, back.mesh);
  }
}

std::string mode_name(const ::testing::TestParamInfo<int>& info) {
  static const char* const modes[] = {"obj", "off", "ply_binary", "ply_ascii"};
  return modes[info.param];
}

INSTANTIATE_TEST_SUITE_P(Formats, ExactRoundTrip, ::testing::Values(0, 1, 2, 3), mode_name);

TEST(FloatRoundTrip, PlyFloatBinaryAndAscii) {
  // Keep the values inside the float range: the float writer refuses others.
  IndexedMesh mesh = random_mesh(7, 200);
  for (auto& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(p[k]) < 1e30)) p[k] = 1e30 * (p[k] < 0 ? -1 : 1);
    }
  }
  const IndexedMesh expected = rounded_to_float(mesh);
  for (const bool ascii : {false, true}) {
    const WriteOptions options{.ply_float = true, .ply_ascii = ascii};
    const std::string bytes = write_mesh_to_memory(MeshFormat::ply, mesh.positions, mesh.triangles, options);
    EXPECT_NE(bytes.find("property float x"), std::string::npos);
    const ReadResult back = read_mesh_from_memory(bytes, MeshFormat::ply, "float.ply");
    expect_identical(expected, back.mesh);
    // Writing the float mesh again is exact.
    const std::string again =
        write_mesh_to_memory(MeshFormat::ply, back.mesh.positions, back.mesh.triangles, options);
    expect_identical(expected, read_mesh_from_memory(again, MeshFormat::ply, "again.ply").mesh);
  }
}

// A tetrahedron whose corners first appear in index order, so that STL's
// welding gives back vertex i at index i.
IndexedMesh tetrahedron(const std::vector<Vec3>& p) {
  IndexedMesh mesh;
  mesh.positions = p;
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  return mesh;
}

// STL has no vertex list: vertices at one float point come back as one.
TEST(StlRoundTrip, WarnsWhenVerticesWouldMerge) {
  IndexedMesh mesh = tetrahedron({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  mesh.positions.emplace_back(0, 0, 0);              // 4: vertex 0's point
  mesh.positions.emplace_back(1 + 0x1p-40, 0, 0);    // 5: vertex 1's point in float
  mesh.positions.emplace_back(0, 1, 0);              // 6: unreferenced, not counted
  mesh.triangles[0] = {4, 5, 2};
  const std::string bytes = write_mesh_to_memory(MeshFormat::stl, mesh.positions, mesh.triangles);
  const ReadResult back = read_mesh_from_memory(bytes, MeshFormat::stl, "seam.stl");
  EXPECT_EQ(back.mesh.positions.size(), 4u);  // what the warning predicts: 6 used, 2 merge
  io_test::TempDir dir;
  const std::vector<std::string> warnings =
      write_mesh(dir.path() / "seam.stl", mesh.positions, mesh.triangles);
  EXPECT_TRUE(any_contains(warnings, "2 vertices will merge with another when this file is read "
                                     "back (e.g. vertices 0 and 4"))
      << ::testing::PrintToString(warnings);

  // stl_welded_vertices counts what the reader welded, with the same example.
  const StlWelds welds = stl_welded_vertices(mesh.positions, mesh.triangles);
  EXPECT_EQ(welds.merged, 6 - back.mesh.positions.size());
  EXPECT_EQ(welds.first, 0u);
  EXPECT_EQ(welds.second, 4u);

  // Distinct float points: no such warning.
  const IndexedMesh apart =
      tetrahedron({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  EXPECT_FALSE(any_contains(write_mesh(dir.path() / "apart.stl", apart.positions, apart.triangles),
                            "will merge"));
  EXPECT_EQ(stl_welded_vertices(apart.positions, apart.triangles).merged, 0u);
  // -0 and +0 are one point to the reader (a closed surface must not open
  // along them), so the writer counts them as merging.
  IndexedMesh zeros = tetrahedron({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  zeros.positions.emplace_back(-0.0, 0, 0);
  zeros.triangles[0] = {4, 1, 2};
  EXPECT_EQ(stl_welded_vertices(zeros.positions, zeros.triangles).merged, 1u);
  const std::string zero_bytes =
      write_mesh_to_memory(MeshFormat::stl, zeros.positions, zeros.triangles);
  EXPECT_EQ(read_mesh_from_memory(zero_bytes, MeshFormat::stl, "zeros.stl").mesh.positions.size(),
            4u);
  // An index out of range is an input error, not a crash.
  EXPECT_THROW((void)stl_welded_vertices(apart.positions, std::vector<Triangle>{{0, 1, 9}}),
               InputError);
}

TEST(StlRoundTrip, FloatExactAndWelded) {
  const IndexedMesh mesh = tetrahedron({Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3.0, -0.0, 5e-40),
                                        Vec3(-1e20, 7.0, 1e-3), Vec3(2.5, 2.5, -2.5)});
  io_test::TempDir dir;
  const auto path = dir.path() / "tet.stl";
  const std::vector<std::string> warnings = write_mesh(path, mesh.positions, mesh.triangles);
  EXPECT_TRUE(any_contains(warnings, "STL stores single-precision coordinates; positions were "
                                     "rounded to float"));
  const ReadResult back = read_mesh(path);
  EXPECT_EQ(back.format, MeshFormat::stl);
  expect_identical(rounded_to_float(mesh), back.mesh);
  EXPECT_TRUE(any_contains(back.warnings, "welded 8 of 12")) << ::testing::PrintToString(back.warnings);

  // Float-exact input: no rounding warning; unreferenced vertices are dropped,
  // with a warning that counts them.
  IndexedMesh exact = tetrahedron({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  exact.positions.emplace_back(9, 9, 9);  // unreferenced
  const std::string bytes = write_mesh_to_memory(MeshFormat::stl, exact.positions, exact.triangles);
  EXPECT_EQ(bytes.size(), 84u + 50u * 4u);
  EXPECT_NE(bytes.substr(0, 5), "solid");
  EXPECT_EQ(write_mesh(dir.path() / "exact.stl", exact.positions, exact.triangles),
            std::vector<std::string>{"STL has no vertex list: 1 unreferenced vertices are not written"});
  exact.positions.pop_back();
  expect_identical(exact, read_mesh_from_memory(bytes, MeshFormat::stl, "exact.stl").mesh);
}

TEST(StlWrite, RefusesCoordinatesBeyondFloat) {
  const IndexedMesh mesh = tetrahedron({Vec3(0, 0, 0), Vec3(1e300, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  EXPECT_THROW(write_mesh_to_memory(MeshFormat::stl, mesh.positions, mesh.triangles), InputError);
}

TEST(Write, IndexOutOfRangeIsInputErrorAndCreatesNothing) {
  io_test::TempDir dir;
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::vector<Triangle> t = {{0, 1, 3}};
  EXPECT_THROW(write_mesh(dir.path() / "bad.obj", p, t), InputError);
  EXPECT_THROW(write_mesh_to_memory(MeshFormat::ply, p, t), InputError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Write, TextUsesShortestForm) {
  const std::vector<Vec3> p = {Vec3(0.1, -0.0, 1e-300), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::vector<Triangle> t = {{0, 1, 2}};
  const std::string obj = write_mesh_to_memory(MeshFormat::obj, p, t);
  EXPECT_EQ(obj, "v 0.1 -0 1e-300\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string off = write_mesh_to_memory(MeshFormat::off, p, t);
  EXPECT_EQ(off, "OFF\n3 1 0\n0.1 -0 1e-300\n1 0 0\n0 1 0\n3 0 1 2\n");
}

TEST(WriteMesh, ReplacesExistingFileAndLeavesNoTemporary) {
  io_test::TempDir dir;
  const auto path = dir.path() / "out.OBJ";
  {
    std::ofstream old(path, std::ios::binary);
    old << std::string(100000, 'x');  // longer than what replaces it
  }
  const IndexedMesh mesh = random_mesh(3, 20);
  EXPECT_TRUE(write_mesh(path, mesh.positions, mesh.triangles).empty());
  EXPECT_EQ(slurp(path), write_mesh_to_memory(MeshFormat::obj, mesh.positions, mesh.triangles));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.OBJ"});
  expect_identical(mesh, read_mesh(path).mesh);
}

// A missing folder is a refused path (classify_output_path), like an unknown
// extension: InputError, nothing written.
TEST(WriteMesh, MissingFolderIsRefused) {
  io_test::TempDir dir;
  const IndexedMesh mesh = random_mesh(4, 10);
  EXPECT_THROW(write_mesh(dir.path() / "no" / "such" / "x.ply", mesh.positions, mesh.triangles),
               InputError);
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_THROW(write_mesh(dir.path() / "x.xyz", mesh.positions, mesh.triangles), InputError);
  EXPECT_TRUE(dir.entries().empty());
}

// The mesh overload reads the faces in place; it must write exactly what the
// list overload writes for mesh.triangles(), also after the mesh was edited.
TEST(WriteMesh, HalfedgeMeshOverloadWritesTheSameBytes) {
  const IndexedMesh in = generate(Family::hemisphere, {.seed = 3});  // has a boundary
  HalfedgeMesh mesh = HalfedgeMesh::from_triangles(in.positions.size(), in.triangles);
  std::vector<Vec3> positions = in.positions;
  for (std::uint32_t i = 0; i < mesh.num_edges(); ++i) {
    if (!mesh.can_flip(Edge(i))) continue;
    mesh.flip(Edge(i));
    break;
  }
  for (std::uint32_t i = 0; i < mesh.num_edges(); ++i) {
    const Edge e(i);
    if (!mesh.is_boundary(e)) continue;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    positions.push_back(0.5 * (positions[mesh.tail(h).idx()] + positions[mesh.tip(h).idx()]));
    mesh.split(e);  // a boundary split: new faces and a new boundary halfedge
    break;
  }
  ASSERT_EQ(validate(mesh).to_string(), "");
  const std::vector<Triangle> list = mesh.triangles();
  io_test::TempDir dir;
  for (const char* name : {"m.obj", "m.off", "m.ply", "m.stl"}) {
    SCOPED_TRACE(name);
    const auto path = dir.path() / name;
    write_mesh(path, mesh, positions);
    const std::string expected = write_mesh_to_memory(format_from_path(path), positions, list);
    EXPECT_EQ(slurp(path), expected);
    // The stream overloads (stdout in the CLI) write the same bytes.
    std::ostringstream from_mesh, from_list;
    write_mesh(from_mesh, format_from_path(path), mesh, positions);
    write_mesh(from_list, format_from_path(path), positions, list);
    EXPECT_EQ(from_mesh.str(), expected);
    EXPECT_EQ(from_list.str(), expected);
  }
  positions.pop_back();
  EXPECT_THROW(write_mesh(dir.path() / "short.obj", mesh, positions), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "short.obj"));
  std::ostringstream stream;
  EXPECT_THROW(write_mesh(stream, MeshFormat::obj, mesh, positions), InputError);
  EXPECT_TRUE(stream.str().empty());
}

// The reader takes the whole file in chunks; sizes at and around the chunk
// size (1 MiB) and its multiples must read the same mesh.
TEST(ReadMesh, FileSizesAroundTheReadChunk) {
  const IndexedMesh mesh = random_mesh(7, 30);
  const std::string body = write_mesh_to_memory(MeshFormat::obj, mesh.positions, mesh.triangles);
  io_test::TempDir dir;
  for (const std::size_t total : {std::size_t{1} << 20, (std::size_t{1} << 20) + 1,
                                  (std::size_t{1} << 20) - 1, std::size_t{2} << 20}) {
    SCOPED_TRACE(total);
    const auto path = dir.path() / "padded.obj";
    {
      std::ofstream out(path, std::ios::binary);
      const std::size_t pad = total - body.size() - 3;  // "# " + pad + "\n"
      out << "# " << std::string(pad, 'x') << '\n' << body;
    }
    ASSERT_EQ(std::filesystem::file_size(path), total);
    expect_identical(mesh, read_mesh(path).mesh);
  }
}

TEST(ReadMesh, MissingFileAndFolderAreIoErrors) {
  io_test::TempDir dir;
  EXPECT_THROW(read_mesh(dir.path() / "absent.obj"), IoError);
  std::filesystem::create_directory(dir.path() / "folder.obj");
  EXPECT_THROW(read_mesh(dir.path() / "folder.obj"), IoError);
}

TEST(ReadMesh, ErrorsNameTheFile) {
  io_test::TempDir dir;
  const auto path = dir.path() / "empty.off";
  { std::ofstream touch(path); }
  try {
    read_mesh(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("empty file"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace delmesh
