// `delmesh repair`: what it writes, what --json says, what it refuses.

#include <string>
#include <vector>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

using cli_repair = CliTest;

// A square pyramid: a quad base, four sides, one of them reversed, and the
// apex's copy where the last side should meet it (an unwelded vertex).
constexpr const char* kPyramid =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nv 0.5 0.5 1\n"
    "f 1 4 3 2\n"  // the base, facing down
    "f 1 2 5\nf 2 3 5\nf 3 4 5\n"
    "f 1 4 6\n";  // reversed, and on the copy of the apex

TEST_F(cli_repair, RepairsWritesAndReportsInJson) {
  const fs::path in = tmp("pyramid.obj"), out = tmp("fixed.ply");
  write_file(in, kPyramid);
  const RunResult r = run_delmesh({"repair", in.string(), out.string(), "--json", "--origins"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  const nlohmann::json& rep = j["repair"];
  EXPECT_TRUE(rep["changed"].get<bool>());
  EXPECT_EQ(rep["triangulated"]["faces"], nlohmann::json::array({0}));
  EXPECT_EQ(rep["welded"]["vertices"], nlohmann::json::parse("[[5, 4]]"));
  EXPECT_EQ(rep["flipped_faces"]["faces"], nlohmann::json::array({4}));
  EXPECT_EQ(rep["closed_components"], 1);
  EXPECT_EQ(j["faces"]["input"], 5);
  EXPECT_EQ(j["faces"]["output"], 6);
  EXPECT_EQ(j["vertices"]["output"], 6);  // the welded copy keeps its index, unused
  ASSERT_EQ(rep["face_origin"].size(), 6u);
  EXPECT_EQ(rep["face_origin"][0], 0);
  EXPECT_EQ(rep["face_origin"][1], 0);  // the base's two triangles
  EXPECT_EQ(rep["vertex_origin"].size(), 6u);
  // A valid, closed mesh now: make takes it as it is.
  const RunResult c = run_delmesh({"check", "--json", out.string()});
  EXPECT_NE(c.exit_code, 2) << c.describe();
  EXPECT_EQ(parse_json(c.out)["boundary_edges"], 0);
  EXPECT_TRUE(contains_ci(r.err, "1 polygon triangulated")) << r.describe();
}

// --json lists every warning the run printed: the reader's and the
// repair's too, not only the writer's (a review found them missing).
TEST_F(cli_repair, JsonListsTheReadersAndTheRepairsWarnings) {
  const fs::path in = tmp("seam.obj"), out = tmp("seam_fixed.obj");
  // Two triangles meeting at coincident vertices with different colours,
  // and a group the reader drops.
  write_file(in,
             "g part\n"
             "v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 1 1 0 1 0 0\n"
             "v 0 0 0 0 0 1\nv 1 1 0 0 0 1\nv 0 1 0 0 0 1\n"
             "f 1 2 3\nf 4 5 6\n");
  const RunResult r = run_delmesh({"repair", in.string(), out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["repair"]["merged_attributes"], nlohmann::json::parse(R"({"color": 2})"));
  bool group = false, merged = false;
  for (const auto& w : j["warnings"]) {
    group |= contains_ci(w.get<std::string>(), "group");
    merged |= contains_ci(w.get<std::string>(), "'color' values differ");
  }
  EXPECT_TRUE(group) << r.out;
  EXPECT_TRUE(merged) << r.out;
  EXPECT_TRUE(contains_ci(r.err, "'color' values differ")) << r.describe();
}

// Repairing what repair wrote says nothing was changed, in words and in
// --json, and writes the same bytes: the copies it made at a split weld
// back and are split off again, which is no repair (a review found "1 edge
// with more than two faces split apart" and changed: true).
TEST_F(cli_repair, RepairingARepairedMeshChangesNothing) {
  const fs::path in = tmp("fins.obj"), once = tmp("once.obj"), twice = tmp("twice.obj");
  // Three fins on the edge [1, 2], and a bow tie at vertex 1.
  write_file(in,
             "v 0 0 0\nv 0 0 1\nv 1 0 0.5\nv -1 1 0.5\nv -1 -1 0.5\nv 0 2 -1\nv 0 -2 -1\n"
             "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 6 7\n");
  const RunResult first = run_delmesh({"repair", in.string(), once.string(), "--json"});
  ASSERT_EQ(first.exit_code, 0) << first.describe();
  const nlohmann::json j1 = parse_json(first.out)["repair"];
  EXPECT_EQ(j1["nonmanifold_edges"]["count"], 1);
  // The detached fin's ends, vertex 0 also for the bow tie's second fan.
  EXPECT_EQ(j1["split_vertices"]["vertices"], nlohmann::json::parse("[0, 1]")) << j1.dump();
  const RunResult second = run_delmesh({"repair", once.string(), twice.string(), "--json"});
  ASSERT_EQ(second.exit_code, 0) << second.describe();
  const nlohmann::json j2 = parse_json(second.out)["repair"];
  EXPECT_FALSE(j2["changed"].get<bool>()) << j2.dump();
  for (const char* key : {"welded", "nonmanifold_edges", "detached_faces", "split_vertices", "flipped_faces"})
    EXPECT_EQ(j2[key]["count"], 0) << key;
  EXPECT_TRUE(contains_ci(second.err, "nothing to repair")) << second.describe();
  EXPECT_EQ(read_bytes(twice), read_bytes(once));
}

TEST_F(cli_repair, ClosedSurfacesTurnOutwardUnlessTheOrientationIsKept) {
  // A tetrahedron whose every face points inward.
  const fs::path in = tmp("inward.obj"), out = tmp("out.obj");
  write_file(in, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
  const RunResult turned = run_delmesh({"repair", "--json", in.string(), out.string()});
  ASSERT_EQ(turned.exit_code, 0) << turned.describe();
  EXPECT_EQ(parse_json(turned.out)["repair"]["flipped_faces"]["count"], 4);
  const RunResult kept =
      run_delmesh({"repair", "--json", "--keep-orientation", in.string(), out.string()});
  ASSERT_EQ(kept.exit_code, 0) << kept.describe();
  EXPECT_FALSE(parse_json(kept.out)["repair"]["changed"].get<bool>());
}

TEST_F(cli_repair, NothingLeftIsABadInputAndWritesNothing) {
  const fs::path in = tmp("line.obj"), out = tmp("out.obj");
  write_file(in, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"repair", in.string(), out.string()}, {"make", "--repair", in.string(), "-o", out.string()}}) {
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "no face is left after the repair")) << r.describe();
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(cli_repair, RefusesWhatIsNotAMeshAndWritesNothing) {
  const fs::path in = tmp("garbage.obj"), out = tmp("out.obj");
  write_file(in, "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  const RunResult r = run_delmesh({"repair", in.string(), out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(out));
  const fs::path good = tmp("good.obj");
  write_file(good, kPyramid);
  EXPECT_EQ(run_delmesh({"repair", good.string(), out.string(), "--origins"}).exit_code, 2);
  EXPECT_EQ(run_delmesh({"repair", good.string(), good.string()}).exit_code, 2);
  EXPECT_EQ(read_bytes(good), kPyramid) << "the input was touched";
  EXPECT_FALSE(fs::exists(out));
}

// From a review: the repair options without --repair changed nothing and
// said nothing.
TEST_F(cli_repair, RepairOptionsWithoutRepairWarn) {
  const fs::path in = tmp("t.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
  for (const std::vector<std::string>& option :
       {std::vector<std::string>{"--weld-tolerance", "0.1"}, {"--min-component-faces", "3"},
        {"--compact"}, {"--keep-orientation"}}) {
    std::vector<std::string> args{"make", in.string(), "-o", tmp("o.obj").string(), "-q",
                                  "--force", "--stats", "-"};
    args.insert(args.end(), option.begin(), option.end());
    const RunResult r = run_delmesh(args);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, option[0] + " has no effect without --repair")) << r.describe();
    const nlohmann::json j = parse_json(r.out);
    EXPECT_NE(j["warnings"].dump().find(option[0]), std::string::npos) << j["warnings"].dump();
    args.emplace_back("--repair");
    const RunResult with = run_delmesh(args);
    EXPECT_EQ(with.exit_code, 0) << with.describe();
    EXPECT_FALSE(contains_ci(with.err, "has no effect")) << with.describe();
  }
}

TEST_F(cli_repair, MakeNamesRepairWhereItHelpsAndRepairsWithTheFlag) {
  const fs::path in = tmp("pyramid.obj"), out = tmp("out.obj"), stats = tmp("stats.json");
  write_file(in, kPyramid);
  const RunResult plain = run_delmesh({"make", in.string(), "-o", out.string()});
  EXPECT_EQ(plain.exit_code, 2) << plain.describe();
  EXPECT_TRUE(contains_ci(plain.err, "make --repair")) << plain.describe();
  EXPECT_FALSE(fs::exists(out));
  const RunResult r =
      run_delmesh({"make", "--repair", in.string(), "-o", out.string(), "--stats", stats.string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(read_bytes(stats));
  EXPECT_EQ(j["repair"]["triangulated"]["count"], 1);
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 0);
  // check and convert say `delmesh repair`.
  const RunResult c = run_delmesh({"check", in.string()});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_TRUE(contains_ci(c.err, "delmesh repair")) << c.describe();
}

}  // namespace
}  // namespace delmesh::cli_test
