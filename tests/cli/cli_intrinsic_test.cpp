// delmesh idt and check --intrinsic: the JSON keys scripts read, and the
// duality of Section 3 (a Delaunay mesh is its own intrinsic Delaunay
// triangulation, so it needs no intrinsic flip).

#include <string>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

using cli_intrinsic = CliTest;

TEST_F(cli_intrinsic, MakeOutputNeedsNoIntrinsicFlip) {
  for (const char* family : {"bumpy-torus", "noisy-sphere", "hemisphere", "torus-knot"}) {
    const fs::path in = tmp(std::string(family) + ".obj");
    const fs::path out = tmp(std::string(family) + "_out.obj");
    ASSERT_EQ(run_delmesh({"generate", family, "-o", in.string()}).exit_code, 0);
    const RunResult before = run_delmesh({"check", "--intrinsic", "--json", in.string()});
    ASSERT_NE(find_dotted(parse_json(before.out), "intrinsic_flips"), nullptr) << before.describe();
    ASSERT_EQ(run_delmesh({"make", in.string(), "-o", out.string(), "-q"}).exit_code, 0);
    const RunResult after = run_delmesh({"check", "--intrinsic", "--json", out.string()});
    ASSERT_EQ(after.exit_code, 0) << after.describe();
    const nlohmann::json j = parse_json(after.out);
    EXPECT_EQ(j["intrinsic_flips"], 0) << family;
    EXPECT_TRUE(j["delaunay"].get<bool>()) << family;
  }
  // A non-Delaunay input does need intrinsic flips.
  const fs::path plane = tmp("plane.obj");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", plane.string()}).exit_code, 0);
  const RunResult p = run_delmesh({"check", "--intrinsic", "--json", plane.string()});
  EXPECT_GT(parse_json(p.out)["intrinsic_flips"].get<int>(), 0) << p.describe();
}

TEST_F(cli_intrinsic, IdtJsonCountsMatchTheirDetails) {
  const fs::path knot = tmp("knot.obj");  // thin necks: an improper intrinsic triangulation
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", knot.string()}).exit_code, 0);
  const RunResult r = run_delmesh({"idt", "--json", knot.string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  for (const char* key : {"flips", "proper", "ties", "violations.repeated_vertex_triangles",
                          "violations.low_valence_vertices", "violations.multi_edges",
                          "details.repeated_vertex_triangles", "details.low_valence_vertices",
                          "details.multi_edges"})
    ASSERT_NE(find_dotted(j, key), nullptr) << key;
  std::size_t total = 0;
  for (const char* kind : {"repeated_vertex_triangles", "low_valence_vertices", "multi_edges"}) {
    EXPECT_EQ(j["violations"][kind].get<std::size_t>(), j["details"][kind].size()) << kind;
    total += j["violations"][kind].get<std::size_t>();
  }
  EXPECT_EQ(j["proper"].get<bool>(), total == 0);
  EXPECT_GT(j["flips"].get<int>(), 0);
  EXPECT_GT(total, 0u) << "the knot's necks should make the intrinsic triangulation improper";
}

// The phases are disjoint parts of the run: each present and non-negative,
// together no more than the whole command.
TEST_F(cli_intrinsic, IdtJsonSecondsArePhasesOfTheTotal) {
  const fs::path knot = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "--faces", "40000", "-o", knot.string()})
                .exit_code,
            0);
  const RunResult r = run_delmesh({"idt", "--json", knot.string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_NE(find_dotted(j, "seconds.total"), nullptr) << r.out;
  const double total = j["seconds"]["total"].get<double>();
  double sum = 0.0;
  for (const char* phase : {"read", "build", "setup", "flips", "verify", "proper"}) {
    ASSERT_NE(find_dotted(j, std::string("seconds.") + phase), nullptr) << phase;
    const double s = j["seconds"][phase].get<double>();
    EXPECT_GE(s, 0.0) << phase;
    sum += s;
  }
  EXPECT_GT(j["seconds"]["flips"].get<double>(), 0.0) << "a run with flips takes time";
  EXPECT_LE(sum, total);
}

}  // namespace
}  // namespace delmesh::cli_test
