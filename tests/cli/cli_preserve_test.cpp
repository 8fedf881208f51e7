// delmesh make --preserve-geometry and --split-rule: the stats keys issue 3
// fixes ("mode", refined.*, split_points), the surface kept (check and
// distance on the output), and bad option values refused with exit 2.

#include <string>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

using cli_preserve = CliTest;

TEST_F(cli_preserve, ModeKeyAndSplitCountsAndSurfaceKept) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  for (const std::string rule : {"lens", "shell"}) {
    SCOPED_TRACE(rule);
    const fs::path out = tmp("out-" + rule + ".obj");
    const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--preserve-geometry",
                                     "--split-rule", rule, "--stats", "-", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const nlohmann::json j = parse_json(r.out);
    EXPECT_EQ(j["mode"], "preserve-geometry");
    EXPECT_EQ(j["options"]["split_rule"], rule);
    EXPECT_EQ(j["options"]["preserve_geometry"], true);
    EXPECT_EQ(j["surface_swaps"], 0);
    EXPECT_EQ(j["converged"], true);
    const auto added = j["vertices_added"].get<std::size_t>();
    EXPECT_GT(added, 0u) << "the knot has NLD creases";
    const auto removed = j["vertices_removed"].get<std::size_t>();
    EXPECT_EQ(j["refined"]["total"].get<std::size_t>(), added + removed);
    EXPECT_EQ(j["split_points"]["total"].get<std::size_t>(), added + removed);
    EXPECT_EQ(j["options"]["prune"], true);
    if (rule == "shell") {
      EXPECT_EQ(j["split_points"]["lens_shell"], 0);
      EXPECT_EQ(j["split_points"]["lens_free"], 0);
    }
    const RunResult c = run_delmesh({"check", "--json", out.string()});
    EXPECT_EQ(c.exit_code, 0) << c.describe();
    const RunResult d = run_delmesh({"distance", in.string(), out.string(), "--json"});
    ASSERT_EQ(d.exit_code, 0) << d.describe();
    EXPECT_LE(parse_json(d.out)["hausdorff_pct"].get<double>(), 1e-10);
  }
}

TEST_F(cli_preserve, PruningRemovesVerticesAndNoPruneKeepsThem) {
  // The generated torus knot's creases leave some added vertices redundant
  // (measured when this test was written: 49 of 889 removed again).
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  nlohmann::json j[2];
  for (int keep = 0; keep < 2; ++keep) {
    const fs::path out = tmp(keep ? "kept.obj" : "pruned.obj");
    std::vector<std::string> cmd = {
        "make", in.string(), "-o", out.string(), "--preserve-geometry", "--stats", "-", "--quiet"};
    if (keep) cmd.push_back("--no-prune");
    const RunResult r = run_delmesh(cmd);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(r.err, "");
    j[keep] = parse_json(r.out);
    EXPECT_EQ(j[keep]["options"]["prune"], keep == 0);
    EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 0) << "not a Delaunay mesh";
    const RunResult d = run_delmesh({"distance", in.string(), out.string(), "--json"});
    ASSERT_EQ(d.exit_code, 0) << d.describe();
    EXPECT_LE(parse_json(d.out)["hausdorff_pct"].get<double>(), 1e-10);
  }
  EXPECT_EQ(j[1]["vertices_removed"], 0);
  const auto removed = j[0]["vertices_removed"].get<std::size_t>();
  EXPECT_GT(removed, 0u);
  // The same splits; pruning only takes vertices away.
  EXPECT_EQ(j[0]["refined"]["total"], j[1]["refined"]["total"]);
  EXPECT_EQ(j[0]["vertices_added"].get<std::size_t>() + removed,
            j[1]["vertices_added"].get<std::size_t>());
}

TEST_F(cli_preserve, NoPruneWithoutEffectWarns) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{}, {"--preserve-geometry", "--split-rule", "shell"}}) {
    std::vector<std::string> cmd = {"make",    in.string(), "-o", tmp("w.obj").string(),
                                    "--quiet", "--no-prune"};
    cmd.insert(cmd.end(), extra.begin(), extra.end());
    const RunResult r = run_delmesh(cmd);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_NE(r.err.find("--no-prune has no effect"), std::string::npos) << r.err;
  }
}

TEST_F(cli_preserve, SwapModeSaysSwap) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"make", in.string(), "-o", tmp("o.obj").string(), "--stats", "-", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(parse_json(r.out)["mode"], "swap");
}

TEST_F(cli_preserve, UnknownSplitRuleIsAUsageError) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const fs::path out = tmp("o.obj");
  const RunResult r = run_delmesh(
      {"make", in.string(), "-o", out.string(), "--preserve-geometry", "--split-rule", "middle"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(cli_preserve, TableTakesThePreserveOption) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult r = run_delmesh(
      {"table", in.string(), "--preserve-geometry", "--format", "json", "--no-error"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["mode"], "preserve-geometry");
}

// The surface report reaches table's JSON too (docs/results.md reads it).
TEST_F(cli_preserve, TableSurfaceReport) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult r = run_delmesh(
      {"table", in.string(), "--surface-report", "--format", "json", "--no-error"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_TRUE(j[0].contains("surface")) << r.out;
  EXPECT_TRUE(j[0]["surface"]["self_intersections"].contains("input"));
  EXPECT_TRUE(j[0]["surface"]["self_intersections"].contains("output"));
  EXPECT_GE(j[0]["surface"]["folded_edges"].get<int>(), 0);
}

}  // namespace
}  // namespace delmesh::cli_test
