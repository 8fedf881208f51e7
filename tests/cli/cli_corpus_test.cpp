// Every mesh in ../shared/meshes (top level and coarse/): `make` converges
// in at most five passes (the paper's claim, Section 5),
// `check` accepts the output, the statistics agree with the files, and the
// input vertices come out bit-identical. One test per mesh so that ctest runs
// them in parallel, each with its own timeout.

#include <string>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

// Paths relative to the meshes folder ("coarse/knot_coarse.off").
std::vector<std::string> corpus() {
  std::vector<std::string> names;
  if (const auto dir = meshes_dir()) {
    for (const auto& p : mesh_files(*dir)) names.push_back(p.filename().string());
    for (const auto& p : mesh_files(*dir / "coarse"))
      names.push_back("coarse/" + p.filename().string());
  }
  if (names.empty()) names.emplace_back("none");  // the test then skips
  return names;
}

class CorpusTest : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(CorpusTest, MakeConvergesAndCheckAgrees) {
  DELMESH_REQUIRE_MESHES(meshes);
  const fs::path input = meshes / GetParam();
  // Same format as the input, so that every writer is exercised.
  const fs::path out = tmp("out" + input.extension().string());
  const fs::path stats = tmp("stats.json");
  const RunResult r = run_delmesh(
      {"make", input.string(), "-o", out.string(), "--stats", stats.string(), "--quiet"});

  if (input.filename() == "cow.obj") {  // MANIFEST: one pinched vertex
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "non-manifold vertex")) << r.describe();
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(stats));
    return;
  }

  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(read_bytes(stats));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["nld_edges"]["after"], 0);
  // Section 5: "at most 5" passes of Algorithm 1 on the paper's models.
  EXPECT_LE(j["passes"].get<int>(), 5) << "more passes than the paper reports";

  const ReadResult in_mesh = read_mesh(input);
  const ReadResult out_mesh = read_mesh(out);
  const auto n_in = j["input"]["vertices"].get<std::size_t>();
  const auto n_out = j["output"]["vertices"].get<std::size_t>();
  EXPECT_EQ(n_in, in_mesh.mesh.positions.size()) << "input.vertices differs from the file";
  EXPECT_EQ(j["input"]["faces"].get<std::size_t>(), in_mesh.mesh.triangles.size());
  EXPECT_GE(n_out, n_in);
  EXPECT_EQ(n_out, out_mesh.mesh.positions.size());
  EXPECT_EQ(j["output"]["faces"].get<std::size_t>(), out_mesh.mesh.triangles.size());
  EXPECT_EQ(j["vertices_added"].get<std::size_t>(), n_out - n_in);
  EXPECT_TRUE(same_positions_prefix(in_mesh.mesh.positions, out_mesh.mesh.positions, n_in));

  const RunResult c = run_delmesh({"check", "--json", out.string()});
  EXPECT_EQ(c.exit_code, 0) << c.describe();
  const nlohmann::json cj = parse_json(c.out);
  EXPECT_EQ(cj["delaunay"], true);
  EXPECT_EQ(cj["nld_interior_edges"], 0);
  EXPECT_EQ(cj["obtuse_boundary_edges"], 0);
  EXPECT_EQ(cj["vertices"].get<std::size_t>(), n_out);
}

INSTANTIATE_TEST_SUITE_P(cli, CorpusTest, ::testing::ValuesIn(corpus()),
                         [](const auto& param_info) { return param_name(param_info.param); });

}  // namespace
}  // namespace delmesh::cli_test
