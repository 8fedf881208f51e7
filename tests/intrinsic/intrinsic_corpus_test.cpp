// Duality, checked (Section 3): a Delaunay mesh is its own intrinsic Delaunay
// triangulation. For every manifold mesh of ../shared/meshes (and coarse/) and
// for every generator family with several seeds, the output of make_delaunay
// (default options, as `delmesh make`) needs no intrinsic flip: converged and
// flips == 0, exact ties included. One test per mesh, so that ctest runs them
// in parallel, each with its own timeout.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/io/mesh_io.h"
#include "support/fixtures.h"
#include "support/sanitized.h"

// Under AddressSanitizer (CI, Debug) make_delaunay and the reader are some 20
// times slower: the whole corpus takes about 20 s there, igea.ply alone 7 s.
// Meshes above 100'000 faces (igea.ply) are then skipped, with a message.

namespace delmesh {
namespace {

namespace fs = std::filesystem;

#ifdef DELMESH_TEST_SANITIZED
constexpr std::size_t kMaxFacesSanitized = 100'000;
#endif

// The mesh files (.obj .off .ply .stl) directly in `dir`, sorted.
std::vector<fs::path> mesh_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Paths relative to the meshes folder ("coarse/knot_coarse.off").
std::vector<std::string> corpus() {
  std::vector<std::string> names;
  if (const auto shared = test::shared_dir()) {
    const fs::path dir = *shared / "meshes";
    for (const auto& p : mesh_files(dir)) names.push_back(p.filename().string());
    for (const auto& p : mesh_files(dir / "coarse")) {
      names.push_back("coarse/" + p.filename().string());
    }
  }
  if (names.empty()) names.emplace_back("none");  // the test then skips
  return names;
}

std::string param_name(const std::string& s) {
  std::string name;
  for (const char c : s) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// make_delaunay, then intrinsic_delaunay on its output.
void expect_own_intrinsic_delaunay(test::MeshWithPositions m, const std::string& what) {
  const MakeDelaunayReport made = make_delaunay(m.mesh, m.positions);
  ASSERT_TRUE(made.converged()) << what << ": make_delaunay did not converge";
  const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
  EXPECT_TRUE(r.converged()) << what;
  EXPECT_EQ(r.flips, 0u) << what << ": the Delaunay mesh needs intrinsic flips";
  EXPECT_EQ(r.nld_edges_remaining, 0u) << what;
  EXPECT_EQ(r.unflippable, 0u) << what;
  // Ties aside no more: the intrinsic ties are exactly the extrinsic ones.
  std::size_t ties = 0;
  for (std::uint32_t i = 0; i < m.mesh.num_edges(); ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0);
    if (m.mesh.is_boundary(Edge(i))) continue;
    const Positions& p = m.positions;
    ties += delaunay_sign(p[m.mesh.tail(h)], p[m.mesh.tip(h)], p[m.mesh.tip(m.mesh.next(h))],
                          p[m.mesh.tip(m.mesh.next(HalfedgeMesh::twin(h)))]) == Sign::zero;
  }
  EXPECT_EQ(r.ties, ties) << what;
}

class IntrinsicCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(IntrinsicCorpus, MakeOutputIsItsOwnIntrinsicDelaunayTriangulation) {
  const auto shared = test::shared_dir();
  if (!shared || GetParam() == "none") {
    GTEST_SKIP() << "../shared/meshes not found (set DELMESH_SHARED)";
  }
  const fs::path path = *shared / "meshes" / GetParam();
  const ReadResult read = read_mesh(path);
#ifdef DELMESH_TEST_SANITIZED
  if (read.mesh.triangles.size() > kMaxFacesSanitized) {
    GTEST_SKIP() << GetParam() << ": " << read.mesh.triangles.size() << " faces; meshes above "
                 << kMaxFacesSanitized << " faces are skipped under AddressSanitizer (too slow)";
  }
#endif
  test::MeshWithPositions m;
  try {
    m = test::build(read.mesh);
  } catch (const Error& e) {
    // What `delmesh make` refuses with exit 2 (cow.obj: a pinched vertex).
    GTEST_SKIP() << GetParam() << " is refused by make: " << e.what();
  }
  expect_own_intrinsic_delaunay(std::move(m), GetParam());
}

INSTANTIATE_TEST_SUITE_P(intrinsic, IntrinsicCorpus, ::testing::ValuesIn(corpus()),
                         [](const auto& param_info) { return param_name(param_info.param); });

// Family names ("torus-knot"), so that ctest lists them readably.
std::vector<std::string> family_names() {
  std::vector<std::string> names;
  for (const Family f : all_families()) names.emplace_back(to_string(f));
  return names;
}

class IntrinsicGenerated : public ::testing::TestWithParam<std::string> {};

// Family defaults and about 4000 faces, five seeds each.
TEST_P(IntrinsicGenerated, MakeOutputIsItsOwnIntrinsicDelaunayTriangulation) {
  const Family family = family_from_string(GetParam());
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    for (const std::size_t faces : {std::size_t{0}, std::size_t{4000}}) {
      const std::string what =
          GetParam() + " seed " + std::to_string(seed) + " target_faces " + std::to_string(faces);
      SCOPED_TRACE(what);
      expect_own_intrinsic_delaunay(
          test::build(generate(family, {.seed = seed, .target_faces = faces})), what);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(intrinsic, IntrinsicGenerated, ::testing::ValuesIn(family_names()),
                         [](const auto& param_info) { return param_name(param_info.param); });

}  // namespace
}  // namespace delmesh
