// Every mesh of the shared corpus reads with the vertex and face counts of
// shared/meshes/MANIFEST.md (from an independent checker); every bad file
// whose problem is at the parsing level is rejected with a message that names
// the file and the problem; topological defects parse (they are rejected
// later, by HalfedgeMesh::from_triangles).

#include <gtest/gtest.h>

#include "delmesh/core/errors.h"
#include "delmesh/io/mesh_io.h"
#include "io/io_test_util.h"

namespace delmesh {
namespace {

std::filesystem::path meshes_or_skip() {
  const auto shared = io_test::shared_dir();
  if (!shared || !std::filesystem::is_directory(*shared / "meshes")) return {};
  return *shared / "meshes";
}

#define MESHES_OR_SKIP(var)                                                              \
  const std::filesystem::path var = meshes_or_skip();                                   \
  if (var.empty()) GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)"

struct Expected {
  const char* file;
  std::size_t vertices;
  std::size_t faces;
};

// V and F from MANIFEST.md. cow.obj is there too: its defect (a pinched
// vertex) is topological and not the reader's business.
constexpr Expected corpus[] = {
    {"knot_orig.ply", 12800, 25600},         {"knot_vcg_simplified.ply", 800, 1600},
    {"coarse/knot_coarse.off", 399, 798},    {"horse.ply", 48485, 96966},
    {"coarse/horse_coarse.off", 501, 998},   {"igea.ply", 134345, 268686},
    {"coarse/igea_coarse.off", 601, 1198},   {"stanford-bunny.obj", 35947, 69451},
    {"armadillo.obj", 43243, 86482},         {"elephant-50kv.off", 24955, 49918},
    {"fandisk.off", 7229, 14454},            {"camelhead.off", 11381, 22704},
    {"fertility.off", 4494, 9000},           {"3holes.off", 3596, 7200},
    {"decimated-knight.off", 502, 1000},     {"beetle.off", 19887, 38656},
    {"spot.obj", 2930, 5856},                {"cow.obj", 2903, 5804},
    {"nefertiti-peyre.off", 299, 562},       {"plane_holes.obj", 8519, 16747},
    {"hand_lowres.obj", 810, 1602},          {"torus.obj", 2304, 4608},
    {"bob_small.ply", 250, 500},             {"sphere_small.ply", 162, 320},
    {"cube_no_bottom.obj", 25, 40},
};

TEST(Corpus, CountsMatchManifest) {
  MESHES_OR_SKIP(dir);
  for (const Expected& e : corpus) {
    SCOPED_TRACE(e.file);
    const auto path = dir / e.file;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << "missing corpus file " << path;
      continue;
    }
    const ReadResult r = read_mesh(path);
    EXPECT_EQ(r.mesh.positions.size(), e.vertices);
    EXPECT_EQ(r.mesh.triangles.size(), e.faces);
    for (const Triangle& t : r.mesh.triangles) {
      for (const std::uint32_t v : t) ASSERT_LT(v, r.mesh.positions.size());
    }
    for (const Vec3& p : r.mesh.positions) ASSERT_TRUE(p.allFinite());
  }
}

TEST(Corpus, EveryMeshFileIsCovered) {
  MESHES_OR_SKIP(dir);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().parent_path().filename() == "bad") continue;
    const std::string ext = entry.path().extension().string();
    if (ext == ".md") continue;
    ++files;
    const std::string rel = std::filesystem::relative(entry.path(), dir).generic_string();
    bool listed = false;
    for (const Expected& e : corpus) listed = listed || rel == e.file;
    EXPECT_TRUE(listed) << rel << " is not in the expected table";
  }
  EXPECT_EQ(files, std::size(corpus));
}

TEST(Corpus, IgeaTristripsAreOriented) {
  // igea.ply's strips decode to a closed surface: with consistent orientation
  // every directed edge appears once, and its reverse once.
  MESHES_OR_SKIP(dir);
  const ReadResult r = read_mesh(dir / "igea.ply");
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * r.mesh.triangles.size());
  for (const Triangle& t : r.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      directed.push_back(std::uint64_t{t[static_cast<std::size_t>(k)]} << 32 |
                         t[static_cast<std::size_t>((k + 1) % 3)]);
    }
  }
  std::sort(directed.begin(), directed.end());
  EXPECT_EQ(std::adjacent_find(directed.begin(), directed.end()), directed.end())
      << "a directed edge appears twice: strips decoded with the wrong orientation";
  for (const std::uint64_t e : directed) {
    const std::uint64_t reverse = (e << 32) | (e >> 32);
    ASSERT_TRUE(std::binary_search(directed.begin(), directed.end(), reverse));
  }
}

struct Bad {
  const char* file;
  const char* keyword;  // the problem, as the message must name it
};

constexpr Bad parse_level[] = {
    {"empty.obj", "empty file"},
    {"empty.off", "empty file"},
    {"truncated.off", "truncated: header promises 12 faces"},
    {"truncated_mid_vertex.obj", "coordinate"},
    {"garbage.obj", "unexpected byte"},
    {"garbage_after_off_header.off", "vertex count"},
    {"nan_coordinate.obj", "non-finite"},
    {"nan_coordinate.off", "non-finite"},
    {"inf_coordinate.obj", "non-finite"},
    {"face_index_out_of_range.obj", "vertex index 9 is out of range"},
    {"face_index_out_of_range.off", "out of range"},
    {"face_index_zero.obj", "vertex index 0"},
    {"quad_mesh_cube.obj", "not a triangle mesh: face at line 10 has 4 vertices"},
    {"quad_mesh_cube.off", "not a triangle mesh"},
    {"mixed_tri_quad_pentagon.obj", "not a triangle mesh"},
    {"not_a_mesh.ply", "element count"},
    {"header_only.off", "empty mesh"},
    {"no_faces_points_only.off", "empty mesh"},
    {"binary_ply_face_count_too_large.ply", "truncated"},
    {"binary_ply_face_count_too_small_trailing_bytes.ply", "13 trailing bytes"},
    {"binary_ply_truncated_body.ply", "truncated"},
    {"binary_ply_vertex_count_too_large.ply", "element face 0: face has 0 vertices"},
};

// Parse fine here; HalfedgeMesh::from_triangles rejects them.
constexpr const char* topological[] = {
    "nonmanifold_edge_three_faces.obj",   "nonmanifold_vertex_two_cones.obj",
    "nonmanifold_vertex_bowtie.obj",      "duplicated_face.off",
    "zero_area_face_collinear.off",       "zero_area_face_coincident_vertices.obj",
    "repeated_vertex_index_in_face.obj",  "inconsistent_orientation.obj",
    "moebius_strip_nonorientable.obj",    "isolated_vertices.obj",
    "unwelded_seam_duplicate_vertices.obj",
};

TEST(Corpus, ParseLevelDefectsAreInputErrors) {
  MESHES_OR_SKIP(dir);
  for (const Bad& b : parse_level) {
    SCOPED_TRACE(b.file);
    const auto path = dir / "bad" / b.file;
    try {
      (void)read_mesh(path);
      ADD_FAILURE() << "read without error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find(b.keyword), std::string::npos) << what;
    }
  }
}

TEST(Corpus, TopologicalDefectsParse) {
  MESHES_OR_SKIP(dir);
  for (const char* file : topological) {
    SCOPED_TRACE(file);
    const ReadResult r = read_mesh(dir / "bad" / file);
    EXPECT_FALSE(r.mesh.triangles.empty());
  }
  const ReadResult repeated = read_mesh(dir / "bad" / "repeated_vertex_index_in_face.obj");
  EXPECT_EQ(repeated.mesh.triangles.back(), (Triangle{0, 1, 1}));
}

TEST(Corpus, ControlsLoad) {
  MESHES_OR_SKIP(dir);
  for (const char* file : {"valid_tetrahedron.obj", "valid_tetrahedron_binary.ply"}) {
    SCOPED_TRACE(file);
    const ReadResult r = read_mesh(dir / "bad" / file);
    EXPECT_EQ(r.mesh.positions.size(), 4u);
    EXPECT_EQ(r.mesh.triangles.size(), 4u);
    EXPECT_TRUE(r.warnings.empty());
  }
}

TEST(Corpus, EveryBadFileIsClassified) {
  MESHES_OR_SKIP(dir);
  for (const auto& entry : std::filesystem::directory_iterator(dir / "bad")) {
    const std::string name = entry.path().filename().string();
    bool known = name.rfind("valid_", 0) == 0;
    for (const Bad& b : parse_level) known = known || name == b.file;
    for (const char* t : topological) known = known || name == t;
    EXPECT_TRUE(known) << name << " is in neither list";
  }
}

}  // namespace
}  // namespace delmesh
