// make's growth bound (--max-vertices) on input whose refinement would run
// for minutes: a tetrahedron with x multiplied by 1e150 and y by 1e-150.

#include <string>
#include <vector>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

class cli_termination : public CliTest {};

std::string wild_scale_tetrahedron_obj() {
  return "v 0 0 0\n"
         "v 1e150 0 0\n"
         "v 5e149 8.66e-151 0\n"
         "v 5e149 2.89e-151 0.816\n"
         "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
}

TEST_F(cli_termination, WildScaleTetrahedronStopsAtTheGrowthBoundWithAMessage) {
  const fs::path in = tmp("wild.obj"), out = tmp("out.obj");
  write_file(in, wild_scale_tetrahedron_obj());
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--stats", "-"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "stopped: the mesh grew to 10064 vertices, the --max-vertices "
                                 "bound"))
      << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["status"], "max_vertices_reached");
  EXPECT_EQ(j["options"]["max_vertices"], 0);  // as given: automatic
  EXPECT_EQ(j["options"]["max_vertices_used"], 16 * 4 + 10'000);
  EXPECT_LE(j["output"]["vertices"].get<std::size_t>(), 10'064u);
  // Far from the operation guard that stopped it before (10^6 operations).
  EXPECT_LT(j["swaps"].get<std::size_t>() + j["refined"]["total"].get<std::size_t>(), 100'000u);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 3);  // not Delaunay
}

TEST_F(cli_termination, MaxVerticesIsObeyedByMakeAndTable) {
  const fs::path in = tmp("wild.obj");
  write_file(in, wild_scale_tetrahedron_obj());
  const RunResult r = run_delmesh({"make", in.string(), "-o", tmp("o.obj").string(),
                                   "--max-vertices", "40", "--stats", "-", "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["options"]["max_vertices_used"], 40);
  EXPECT_LE(j["output"]["vertices"].get<std::size_t>(), 40u);
  EXPECT_GT(j["output"]["vertices"].get<std::size_t>(), 4u);
  const RunResult t =
      run_delmesh({"table", in.string(), "--max-vertices", "40", "--format", "json", "--quiet",
                   "--no-error"});  // the error of this mesh trips a CGAL precondition in Debug
  const nlohmann::json tj = parse_json(t.out);
  ASSERT_TRUE(tj.is_array() && tj.size() == 1) << t.describe();
  EXPECT_EQ(tj[0]["status"], "max_vertices_reached");
  EXPECT_LE(tj[0]["output"]["vertices"].get<std::size_t>(), 40u);
  const RunResult help = run_delmesh({"make", "--help"});
  EXPECT_TRUE(contains_ci(help.out, "--max-vertices")) << help.out;
}

}  // namespace
}  // namespace delmesh::cli_test
