// make --surface-report and check --surface-report: the "surface" keys of the
// stats, the summary line, and agreement with check on the written output.

#include <string>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

// Two outward-oriented tetrahedra in one file; the second one's apex pokes
// through the first one's bottom face: 3 intersecting face pairs (worked out
// in tests/stats/surface_quality_test.cpp, poked_tetrahedra).
std::string poked_tetrahedra_obj() {
  return "v 0 0 0\nv 4 0 0\nv 0 4 0\nv 0 0 4\n"
         "v 1 1 1\nv 0.5 0.5 -1\nv 2 0.5 -1\nv 0.5 2 -1\n"
         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
         "f 6 8 7\nf 5 8 6\nf 5 7 8\nf 5 6 7\n";
}

using cli_surface_report = CliTest;  // suite names start with "cli" for ctest -R cli

TEST_F(cli_surface_report, MakeStatsHaveSurfaceKeys) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("out.obj");
  const RunResult r =
      run_delmesh({"make", in.string(), "-o", out.string(), "--surface-report", "--stats", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  for (const char* key :
       {"surface.folded_edges", "surface.self_intersections.input",
        "surface.self_intersections.output", "seconds.surface", "swaps", "angles.after.max"}) {
    EXPECT_NE(find_dotted(j, key), nullptr) << "missing key " << key;
  }
  EXPECT_EQ(j["surface"]["folded_edges"], 0);
  EXPECT_EQ(j["surface"]["self_intersections"]["input"], 0);
  EXPECT_EQ(j["surface"]["self_intersections"]["output"], 0);
  EXPECT_NE(r.err.find("self-intersecting face pairs: input 0, output 0"), std::string::npos)
      << r.err;

  // Without the flag: no "surface" object, and nothing on stderr about it.
  const RunResult plain = run_delmesh({"make", in.string(), "-o", out.string(), "--stats", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.describe();
  EXPECT_EQ(find_dotted(parse_json(plain.out), "surface"), nullptr);
  EXPECT_EQ(plain.err.find("self-intersecting"), std::string::npos);
}

TEST_F(cli_surface_report, MakeReportsInputIntersectionsAndAgreesWithCheck) {
  const fs::path in = tmp("poked.obj");
  write_file(in, poked_tetrahedra_obj());
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh(
      {"make", in.string(), "-o", out.string(), "--surface-report", "--stats", "-", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.contains("surface")) << r.out;
  const nlohmann::json& s = j["surface"];
  EXPECT_EQ(s["self_intersections"]["input"], 3);
  // --quiet: no summary line.
  EXPECT_EQ(r.err.find("self-intersecting"), std::string::npos) << r.err;

  // check on the input: the same 3 pairs; and on the written output, the
  // numbers make reported for it.
  const RunResult ci = run_delmesh({"check", "--json", "--surface-report", in.string()});
  ASSERT_TRUE(ci.exit_code == 0 || ci.exit_code == 3) << ci.describe();
  const nlohmann::json jin = parse_json(ci.out);
  EXPECT_EQ(jin["self_intersections"], 3);
  EXPECT_EQ(jin["folded_edges"], s["folded_edges_input"]);

  const RunResult co = run_delmesh({"check", "--json", "--surface-report", out.string()});
  ASSERT_EQ(co.exit_code, 0) << co.describe();
  const nlohmann::json jout = parse_json(co.out);
  EXPECT_EQ(jout["folded_edges"], s["folded_edges"]);
  EXPECT_EQ(jout["self_intersections"], s["self_intersections"]["output"]);
}

TEST_F(cli_surface_report, CheckHasFoldedEdgesAlwaysAndIntersectionsOnRequest) {
  const fs::path in = tmp("poked.obj");
  write_file(in, poked_tetrahedra_obj());
  const RunResult r = run_delmesh({"check", "--json", in.string()});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.contains("folded_edges")) << r.out;
  // The first tetrahedron's three edges at its slanted face fold (normals
  // 125.3 degrees apart); the edges through the origin meet at exactly 90.
  EXPECT_GE(j["folded_edges"].get<int>(), 3);
  EXPECT_FALSE(j.contains("self_intersections"));
  EXPECT_TRUE(j.contains("delaunay"));  // existing keys stay

  const RunResult text = run_delmesh({"check", "--surface-report", in.string()});
  EXPECT_NE(text.out.find("self-intersecting face pairs: 3"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace delmesh::cli_test
