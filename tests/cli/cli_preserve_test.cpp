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
    EXPECT_EQ(j["refined"]["total"].get<std::size_t>(), added);
    EXPECT_EQ(j["split_points"]["total"].get<std::size_t>(), added);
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
