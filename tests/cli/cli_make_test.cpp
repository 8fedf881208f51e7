// delmesh make: exit codes, statistics, path safety, boundary mode, demo.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_test_util.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

const std::vector<std::string> kRequiredStatsKeys = {"input.vertices",
                                                     "input.edges",
                                                     "input.faces",
                                                     "input.isolated_vertices",
                                                     "output.vertices",
                                                     "output.edges",
                                                     "output.faces",
                                                     "swaps",
                                                     "parallel_swaps",
                                                     "passes",
                                                     "refined.exposed2",
                                                     "refined.exposed3",
                                                     "refined.exposed4",
                                                     "refined.boundary",
                                                     "refined.feature",
                                                     "angles.before.min",
                                                     "angles.before.max",
                                                     "angles.before.pct_below_30",
                                                     "angles.before.pct_above_120",
                                                     "angles.after.min",
                                                     "angles.after.max",
                                                     "angles.after.pct_below_30",
                                                     "angles.after.pct_above_120",
                                                     "area.before",
                                                     "area.after",
                                                     "seconds.read",
                                                     "seconds.delaunay",
                                                     "seconds.write",
                                                     "seconds.total",
                                                     "converged",
                                                     "status",
                                                     "mode",
                                                     "vertices_added",
                                                     "nld_edges.before",
                                                     "nld_edges.after",
                                                     "input_path",
                                                     "output_path",
                                                     "options.feature_threshold",
                                                     "options.boundary",
                                                     "options.max_passes"};

using cli_make = CliTest;  // suite names start with "cli" for ctest -R cli

TEST_F(cli_make, StatsToStdoutIsValidJsonWithEveryKey) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--stats", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);  // stdout holds only the JSON
  ASSERT_TRUE(j.is_object());
  for (const auto& key : kRequiredStatsKeys) {
    EXPECT_NE(find_dotted(j, key), nullptr) << "missing key " << key;
  }
  EXPECT_TRUE(j["converged"].is_boolean());
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["mode"], "swap");
  EXPECT_EQ(j["swaps"], 1);
  EXPECT_EQ(j["parallel_swaps"], 0);  // far below the two threads' bound
  EXPECT_EQ(j["input"]["vertices"], 4);
  EXPECT_EQ(j["input"]["edges"], 5);
  EXPECT_EQ(j["input"]["faces"], 2);
  EXPECT_EQ(j["nld_edges"]["before"], 1);
  EXPECT_EQ(j["nld_edges"]["after"], 0);
  EXPECT_TRUE(j["options"]["feature_threshold"].is_null());
  EXPECT_EQ(j["options"]["boundary"], "split");
  EXPECT_EQ(j["input_path"], in.string());
  EXPECT_EQ(j["output_path"], out.string());
  EXPECT_GT(j["angles"]["before"]["max"].get<double>(), j["angles"]["after"]["max"].get<double>());
  EXPECT_TRUE(contains_ci(r.err, "Delaunay mesh after")) << "summary on stderr: " << r.describe();
  EXPECT_FALSE(contains_ci(r.err, "pass 1:")) << "no progress lines for a fast run";
}

TEST_F(cli_make, StatsFileIsWrittenWithoutLeftovers) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r =
      run_delmesh({"make", in.string(), "-o", tmp("out.ply").string(), "--stats",
                   tmp("stats.json").string(), "--feature-threshold", "0.9", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "") << "--quiet prints nothing on success";
  EXPECT_EQ(list_dir(tmp()), (std::vector<std::string>{"diamond.obj", "out.ply", "stats.json"}));
  const nlohmann::json j = parse_json(read_bytes(tmp("stats.json")));
  EXPECT_EQ(j["options"]["feature_threshold"], 0.9);
}

TEST_F(cli_make, UsageErrorsExit2InTheFormOfEveryOtherError) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("out.obj");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"make", in.string(), "-o", out.string(), "--bogus"}, "--bogus"},
      {{"make", in.string(), "-o", out.string(), "--max-passes", "x"}, "--max-passes"}};
  for (const auto& [args, culprit] : cases) {
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_EQ(r.err.rfind("delmesh: error: ", 0), 0u) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, culprit)) << r.describe();
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(cli_make, StatsRecordTheOperationBoundThatApplied) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult def =
      run_delmesh({"make", in.string(), "-o", tmp("a.obj").string(), "--stats", "-", "--quiet"});
  ASSERT_EQ(def.exit_code, 0) << def.describe();
  const nlohmann::json a = parse_json(def.out);
  EXPECT_EQ(a["options"]["max_operations"], 0);  // as given: automatic
  // The documented default: 1'000'000 + 50 * input edges.
  EXPECT_EQ(a["options"]["max_operations_used"],
            1'000'000 + 50 * a["input"]["edges"].get<std::size_t>());
  const RunResult set = run_delmesh({"make", in.string(), "-o", tmp("b.obj").string(),
                                     "--max-operations", "7", "--stats", "-", "--quiet"});
  ASSERT_EQ(set.exit_code, 0) << set.describe();
  EXPECT_EQ(parse_json(set.out)["options"]["max_operations_used"], 7);
}

TEST_F(cli_make, NotConvergedExits3AndStillWrites) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh(
      {"make", in.string(), "-o", out.string(), "--max-passes", "0", "--stats", "-", "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(contains_ci(r.err, "not converged")) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["converged"], false);
  EXPECT_EQ(j["status"], "max_passes_reached");
  EXPECT_EQ(j["nld_edges"]["after"], 1);
  // The output is the unchanged input, so check says no.
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 3);
}

TEST_F(cli_make, MaxOperationsExits3) {
  const fs::path in = tmp("planar.obj");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", in.string()}).exit_code, 0);
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh(
      {"make", in.string(), "-o", out.string(), "--max-operations", "1", "--stats", "-"});
  const nlohmann::json j = parse_json(r.out);
  ASSERT_GT(j["nld_edges"]["before"].get<int>(), 1)
      << "the generated mesh needs more than one swap";
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_EQ(j["status"], "max_operations_reached");
  EXPECT_TRUE(fs::exists(out));
}

// A boundary corner three subnormals wide at the origin of a unit-sized mesh.
// The geometry-preserving split rules work in the mesh's units, where its
// squared lengths are 0, so they find no split point (docs/design.md): make
// stops, names the edge, writes the output and exits 3; before, the NaN split
// point crashed it. (Swaps and Algorithm 1's splits scale each split to its
// edge and converge here.)
TEST_F(cli_make, UnsplittableEdgeExits3AndNamesIt) {
  const fs::path in = tmp("tiny.obj");
  write_file(in,
             "v 0 0 0\nv 1.5e-323 0 0\nv 5e-324 5e-324 0\nv -1 1 0\nv 0 -1 0\n"
             "f 1 2 3\nf 1 3 4\nf 1 4 5\n");
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--preserve-geometry",
                                   "--stats", "-", "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(contains_ci(r.err, "cannot be split in double precision")) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "vertices 0 and 1")) << r.describe();
  // This edge is short (3 subnormals), and the message says so.
  EXPECT_TRUE(contains_ci(r.err, "ulps of its coordinates long")) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["status"], "split_not_representable");
  EXPECT_EQ(j["unsplittable_edge"], nlohmann::json::array({0, 1}));
  EXPECT_EQ(j["unsplittable_reason"], "rule_rounded");
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 3);
  // Algorithm 1 splits the corner and converges.
  EXPECT_EQ(run_delmesh({"make", in.string(), "-o", out.string(), "--quiet"}).exit_code, 0);
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 0);
}

// A TetRefine cascade on a thin slab whose coordinates are rounded to
// eighths and nudged by a few ulps (near-ties): a 2-exposed crossing falls
// within rounding of one end of an edge about 0.25 long, and the run stops
// there. The message blamed "an edge a few ulps long"; it must give the
// edge's length as the output has it and not call the edge short.
TEST_F(cli_make, UnsplittableLongEdgeIsNotCalledShort) {
  IndexedMesh slab = generate(Family::thin_slab, {.seed = 1, .target_faces = 40});
  std::size_t i = 0;
  for (Vec3& p : slab.positions) {
    for (int k = 0; k < 3; ++k, ++i) {
      double c = std::round(p[k] * 8) / 8;
      const int ulps = static_cast<int>(i * 7 % 9) - 4;
      for (int n = 0; n < std::abs(ulps); ++n)
        c = std::nextafter(c, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
      p[k] = c;
    }
  }
  const fs::path in = tmp("slab.obj"), out = tmp("out.obj");
  write_mesh(in, slab.positions, slab.triangles);
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--stats", "-", "-q"});
  ASSERT_EQ(r.exit_code, 3) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_EQ(j["status"], "split_not_representable") << r.describe();
  EXPECT_GT(j["refined"]["exposed2"].get<std::size_t>(), 0u);  // a TetRefine cascade
  const ReadResult o = read_mesh(out);
  const Vec3 a = o.mesh.positions.at(j["unsplittable_edge"][0].get<std::size_t>());
  const Vec3 b = o.mesh.positions.at(j["unsplittable_edge"][1].get<std::size_t>());
  const double length = (b - a).norm();
  ASSERT_GT(length, 0x1p-20 * std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()))
      << "the input no longer reaches the status on a long edge";
  EXPECT_TRUE(contains_ci(r.err, fmt::format("{:.3g} long", length))) << r.err;
  for (const char* claim : {"ulps", "too short", "tiny"})
    EXPECT_FALSE(contains_ci(r.err, claim)) << claim << ": " << r.err;
  // The reason is one of the report's, and the message says it.
  const std::string reason = j["unsplittable_reason"].get<std::string>();
  EXPECT_TRUE(reason == "on_endpoint" || reason == "zero_area_face") << reason;
  EXPECT_TRUE(contains_ci(
      r.err, reason == "on_endpoint" ? "rounds onto one of its endpoints" : "face of zero area"))
      << r.err;
}

// STL stores floats: make warns, and its exit code says whether the rounded
// mesh it wrote is still Delaunay.
TEST_F(cli_make, StlOutputWarnsAndVerifiesTheRoundedMesh) {
  const fs::path in = tmp("planar.obj");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", in.string()}).exit_code, 0);
  const fs::path out = tmp("out.stl");
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--stats", "-", "-q"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "warning")) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "float")) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["output_delaunay"], r.exit_code == 0);
  EXPECT_TRUE(fs::exists(out));
}

// Two vertices a float apart: a Delaunay mesh in double, but its STL file,
// read back, welds them into one (a bow-tie). make says so and exits 3.
TEST_F(cli_make, StlOutputThatWeldsVerticesExits3) {
  // Two tetrahedra sharing no vertex, one nudged onto the other's corner by
  // less than a float's spacing (each is Delaunay on its own).
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
      "v 1.0000000000001 0 0\nv 2 0 0\nv 1 1 0\nv 1 0 1\n"
      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
      "f 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n";
  const fs::path in = tmp("two.obj");
  write_file(in, obj);
  const fs::path ply = tmp("two.ply"), stl = tmp("two.stl");
  const RunResult exact = run_delmesh({"make", in.string(), "-o", ply.string(), "-q"});
  EXPECT_EQ(exact.exit_code, 0) << exact.describe();
  const RunResult r = run_delmesh({"make", in.string(), "-o", stl.string(), "--stats", "-", "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "merged 1 vertices")) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["output_delaunay"], false);
  ASSERT_TRUE(fs::exists(stl));
  // What the message warns of: delmesh itself refuses the file.
  EXPECT_EQ(run_delmesh({"check", stl.string()}).exit_code, 2);
}

TEST_F(cli_make, InputEqualsOutputIsRefused) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  fs::create_directory(tmp("sub"));
  for (const std::string& spelling :
       {in.string(), (tmp("sub") / ".." / "diamond.obj").string(), std::string("diamond.obj")}) {
    const RunResult r = run_delmesh({"make", in.string(), "-o", spelling}, tmp());
    EXPECT_EQ(r.exit_code, 2) << spelling << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "overwrite the input")) << r.describe();
    EXPECT_EQ(read_bytes(in), nld_diamond_obj()) << "input changed";
  }
  // Nor may the stats file be the input: named as a mesh it is refused by
  // its name, so through a link named as stats.
  fs::create_symlink(in, tmp("stats.json"));
  const RunResult s = run_delmesh(
      {"make", in.string(), "-o", tmp("out.obj").string(), "--stats", tmp("stats.json").string()});
  EXPECT_EQ(s.exit_code, 2) << s.describe();
  EXPECT_TRUE(contains_ci(s.err, "overwrite the input")) << s.describe();
  EXPECT_EQ(read_bytes(in), nld_diamond_obj());
  EXPECT_FALSE(fs::exists(tmp("out.obj")));
}

TEST_F(cli_make, MissingInputExits2) {
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh({"make", tmp("nope.obj").string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "nope.obj")) << r.describe();
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(cli_make, UsageErrorsExit2AndWriteNothing) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const std::vector<std::vector<std::string>> cases = {
      {"make", in.string()},                                          // no -o
      {"make", in.string(), "-o", tmp("out.xyz").string()},           // unknown extension
      {"make", tmp("in.txt").string(), "-o", tmp("o.obj").string()},  // unknown input extension
      {"make", in.string(), "-o", tmp("o.obj").string(), "--boundary", "maybe"},
      {"make", in.string(), "-o", tmp("o.obj").string(), "--max-passes", "-1"},
      {"make", in.string(), "-o", tmp("o.obj").string(), "--max-passes", "abc"},
      {"make", in.string(), "-o", tmp("o.obj").string(), "--max-operations", "-5"},
      {"make", in.string(), "-o", tmp("o.obj").string(), "--feature-threshold", "high"},
      {"make", in.string(), "-o", tmp("o.obj").string(), "--no-such-option"},
      {"make", in.string(), "-o", tmp().string()},  // a folder
      {"frobnicate"},
      {},
  };
  for (const auto& args : cases) {
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args) << ": " << r.describe();
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
  // A mistyped command is named, not reported as a missing one.
  const RunResult typo = run_delmesh({"mkae", in.string()});
  EXPECT_EQ(typo.exit_code, 2) << typo.describe();
  EXPECT_TRUE(contains_ci(typo.err, "unknown command 'mkae'")) << typo.describe();
  // ... with every command --help lists (repair was left out).
  const RunResult help = run_delmesh({"--help"});
  ASSERT_EQ(help.exit_code, 0) << help.describe();
  const std::size_t listed = help.out.find("Subcommands:\n");
  ASSERT_NE(listed, std::string::npos) << help.out;
  std::istringstream lines(help.out.substr(listed + 13));
  std::size_t commands = 0;
  for (std::string line; std::getline(lines, line) && !line.empty();) {
    std::istringstream words(line);
    std::string first;
    if (words >> first) {
      ++commands;
      EXPECT_NE(typo.err.find(" " + first + (first == "render" ? " " : ",")), std::string::npos)
          << first << ": " << typo.err;
    }
  }
  EXPECT_EQ(commands, 12u) << help.out;
  // table checks its limits like make.
  for (const auto& bad : {std::vector<std::string>{"--max-operations", "-5"},
                          std::vector<std::string>{"--max-passes", "-1"}}) {
    const RunResult t = run_delmesh({"table", in.string(), bad[0], bad[1]});
    EXPECT_EQ(t.exit_code, 2) << t.describe();
    EXPECT_TRUE(contains_ci(t.err, "non-negative integer")) << t.describe();
  }
}

// The stats file may not be the mesh output either, and says so (the two
// named without an extension, which --stats would refuse were it a mesh's).
TEST_F(cli_make, StatsEqualsOutputIsRefused) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r = run_delmesh({"make", in.string(), "--mesh-format", "obj", "-o",
                                   tmp("out").string(), "--stats", tmp("out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "the same file as the output")) << r.describe();
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
}

// Decision (documented in `make --help`): a missing output folder is a usage
// error, detected before any work: exit 2, nothing written.
TEST_F(cli_make, OutputInMissingFolderExits2) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("missing") / "out.obj";
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "does not exist")) << r.describe();
  EXPECT_FALSE(fs::exists(tmp("missing")));
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
  const RunResult s = run_delmesh({"make", in.string(), "-o", tmp("out.obj").string(), "--stats",
                                   (tmp("missing") / "s.json").string()});
  EXPECT_EQ(s.exit_code, 2) << s.describe();
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
}

TEST_F(cli_make, OutputBesideAFileExits2) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r = run_delmesh({"make", in.string(), "-o", (in / "out.obj").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "is not a folder")) << r.describe();
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
}

// Options that change nothing in the run are named on stderr and in the
// stats; the same options where they act are not.
TEST_F(cli_make, OptionsWithoutEffectWarn) {
  const fs::path in = tmp("slab.off");
  ASSERT_EQ(run_delmesh({"generate", "thin-slab", "-o", in.string()}).exit_code, 0);
  const fs::path out = tmp("o.obj");
  struct Case {
    std::vector<std::string> options;
    std::string warning;  // empty: none expected
  };
  const std::vector<Case> cases = {
      {{"--split-rule", "shell"}, "--split-rule has no effect"},
      {{"--split-rule", "shell", "--preserve-geometry"}, ""},
      {{"--split-rule", "shell", "--feature-threshold", "0.5"}, ""},
      {{"--boundary-split", "bisector"}, ""},
      {{"--boundary-split", "bisector", "--boundary", "keep"}, "--boundary-split has no effect"},
      {{"--boundary-split", "bisector", "--preserve-geometry"}, "--boundary-split has no effect"},
      {{"--error-samples", "2000"}, "--error-samples has no effect"},
      {{"--error-samples", "2000", "--measure-error"}, ""},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"make", in.string(), "-o", out.string(), "--stats", "-", "-q"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const RunResult r = run_delmesh(args);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const nlohmann::json j = parse_json(r.out);
    std::string listed;
    for (const auto& w : j["warnings"]) listed += w.get<std::string>() + "\n";
    if (c.warning.empty()) {
      EXPECT_FALSE(contains_ci(r.err, "no effect")) << r.describe();
      EXPECT_FALSE(contains_ci(listed, "no effect")) << listed;
    } else {
      EXPECT_TRUE(contains_ci(r.err, c.warning)) << r.describe();
      EXPECT_TRUE(contains_ci(listed, c.warning)) << listed;
    }
  }
}

TEST_F(cli_make, BoundaryKeepLeavesObtuseBoundaryEdges) {
  const fs::path hemi = tmp("hemisphere.off");
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", hemi.string()}).exit_code, 0);

  const RunResult input_check = run_delmesh({"check", "--json", hemi.string()});
  ASSERT_GT(parse_json(input_check.out)["obtuse_boundary_edges"].get<int>(), 0)
      << "the generated hemisphere should have obtuse boundary edges, else this test is vacuous";

  const fs::path kept = tmp("kept.off");
  const RunResult k = run_delmesh(
      {"make", hemi.string(), "-o", kept.string(), "--boundary", "keep", "--stats", "-", "-q"});
  ASSERT_EQ(k.exit_code, 0) << k.describe();
  const nlohmann::json kj = parse_json(k.out);
  EXPECT_EQ(kj["refined"]["boundary"], 0);
  EXPECT_EQ(kj["options"]["boundary"], "keep");
  const RunResult check_keep =
      run_delmesh({"check", "--boundary", "keep", "--json", kept.string()});
  EXPECT_EQ(check_keep.exit_code, 0) << check_keep.describe();
  const nlohmann::json ck = parse_json(check_keep.out);
  EXPECT_EQ(ck["nld_interior_edges"], 0);
  // The default check also judges boundary edges: it fails exactly when some are obtuse.
  const RunResult check_default = run_delmesh({"check", kept.string()});
  EXPECT_EQ(check_default.exit_code, ck["obtuse_boundary_edges"].get<int>() > 0 ? 3 : 0)
      << check_default.describe();
  // The summary and the stats name the kept edges, as many as check counts.
  const int obtuse = ck["obtuse_boundary_edges"].get<int>();
  ASSERT_GT(obtuse, 0) << "nothing kept: the summary check below would be vacuous";
  EXPECT_EQ(kj["obtuse_boundary_edges_kept"], obtuse);
  EXPECT_EQ(kj["output_delaunay"], true);
  const RunResult loud =
      run_delmesh({"make", hemi.string(), "-o", kept.string(), "--boundary", "keep"});
  EXPECT_TRUE(contains_ci(
      loud.err, fmt::format("Delaunay mesh with {} obtuse boundary edges kept (--boundary keep; "
                            "'delmesh check --boundary keep' agrees",
                            obtuse)))
      << loud.describe();

  const fs::path split = tmp("split.off");
  const RunResult s = run_delmesh({"make", hemi.string(), "-o", split.string(), "-q"});
  ASSERT_EQ(s.exit_code, 0) << s.describe();
  EXPECT_EQ(run_delmesh({"check", split.string()}).exit_code, 0);
  const RunResult sj =
      run_delmesh({"make", hemi.string(), "-o", split.string(), "--stats", "-", "-q"});
  EXPECT_EQ(parse_json(sj.out)["obtuse_boundary_edges_kept"], 0);
}

// Without --stats or --table the measurement is still printed (stderr),
// with the numbers the stats carry; --quiet silences it.
TEST_F(cli_make, MeasureErrorPrintsItsLine) {
  const fs::path in = tmp("knot.obj"), out = tmp("knot_dm.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--measure-error",
                                   "--error-samples", "20000"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "geometric error against the input: Hausdorff ")) << r.describe();
  const RunResult s = run_delmesh({"make", in.string(), "-o", out.string(), "--measure-error",
                                   "--error-samples", "20000", "--stats", "-", "-q"});
  ASSERT_EQ(s.exit_code, 0) << s.describe();
  EXPECT_FALSE(contains_ci(s.err, "geometric error")) << s.describe();
  const double pct = parse_json(s.out)["error"]["hausdorff_pct"].get<double>();
  ASSERT_GT(pct, 0.0) << "Algorithm 1 moves the knot's surface";
  EXPECT_TRUE(contains_ci(r.err, fmt::format("Hausdorff {:.3g}%", pct))) << r.describe();
}

TEST_F(cli_make, MeasureErrorIsZeroForPlanarSwapsAndPositiveForFolds) {
  // Planar swaps with the boundary kept do not move the surface: no error.
  const fs::path plane = tmp("plane.off");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", plane.string(), "--seed", "3"}).exit_code, 0);
  const fs::path out = tmp("plane_out.off");
  const RunResult p = run_delmesh({"make", plane.string(), "-o", out.string(), "--boundary", "keep",
                                   "--measure-error", "--error-samples", "20000", "--stats", "-", "-q"});
  ASSERT_EQ(p.exit_code, 0) << p.describe();
  const nlohmann::json pj = parse_json(p.out);
  ASSERT_GT(pj["swaps"].get<int>(), 0) << "the planar mesh should need swaps";
  for (const char* key : {"error.hausdorff_pct", "error.mean_pct", "error.rms_pct"})
    ASSERT_NE(find_dotted(pj, key), nullptr) << key;
  EXPECT_LT(pj["error"]["hausdorff_pct"].get<double>(), 1e-9);

  // Swaps across folds of the coarse knot move the surface.
  const fs::path knot = tmp("knot.off");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", knot.string()}).exit_code, 0);
  const fs::path kout = tmp("knot_out.off");
  const RunResult k = run_delmesh(
      {"make", knot.string(), "-o", kout.string(), "--measure-error", "--error-samples", "20000",
       "--stats", "-", "-q"});
  ASSERT_EQ(k.exit_code, 0) << k.describe();
  const nlohmann::json kj = parse_json(k.out);
  EXPECT_GT(kj["error"]["hausdorff_pct"].get<double>(), 0.01);
  EXPECT_GE(kj["error"]["hausdorff_pct"].get<double>(), kj["error"]["rms_pct"].get<double>());
  EXPECT_GE(kj["error"]["rms_pct"].get<double>(), kj["error"]["mean_pct"].get<double>());
}

TEST_F(cli_make, DemoWritesMeshAndPrintsTableRow) {
  const RunResult r = run_delmesh({"make", "--quiet"}, tmp());
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const fs::path out = tmp("delmesh-demo.obj");
  ASSERT_TRUE(fs::exists(out));
  EXPECT_TRUE(contains_ci(r.out, "| Mesh | #E |")) << r.out;
  EXPECT_TRUE(contains_ci(r.out, "| torus-knot")) << r.out;
  EXPECT_TRUE(contains_ci(r.out, "n/a |")) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << "header, separator, row:\n"
                                                             << r.out;
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 0);

  // -o chooses another path.
  const RunResult o = run_delmesh({"make", "-o", "demo.ply", "-q"}, tmp());
  EXPECT_EQ(o.exit_code, 0) << o.describe();
  EXPECT_TRUE(fs::exists(tmp("demo.ply")));
}

TEST_F(cli_make, TableFlagPrintsRowForAFile) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r =
      run_delmesh({"make", in.string(), "-o", tmp("o.obj").string(), "--table", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.out, "| diamond.obj | 5 | 1 (20.0%) |")) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;
}

TEST_F(cli_make, HelpAndVersion) {
  const RunResult v = run_delmesh({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_TRUE(v.out.starts_with("delmesh ")) << v.out;
  const RunResult h = run_delmesh({"--help"});
  EXPECT_EQ(h.exit_code, 0);
  for (const char* word : {"make", "check", "convert", "generate", "Exit status"}) {
    EXPECT_TRUE(contains_ci(h.out, word)) << word << "\n" << h.out;
  }
  const RunResult m = run_delmesh({"make", "--help"});
  EXPECT_EQ(m.exit_code, 0);
  for (const char* word : {"--stats", "--feature-threshold", "--boundary", "--max-passes",
                           "--max-operations", "--quiet", "Exit status"}) {
    EXPECT_TRUE(contains_ci(m.out, word)) << word << "\n" << m.out;
  }
}

}  // namespace
}  // namespace delmesh::cli_test
