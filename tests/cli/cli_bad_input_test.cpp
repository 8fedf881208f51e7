// Every file in ../shared/meshes/bad does what MANIFEST.md says: malformed
// inputs make `delmesh make` exit 2 with a message naming the problem and
// nothing written; the controls load and give a Delaunay mesh.

#include <algorithm>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

enum class Expect {
  reject,           // exit 2, stderr names the problem, no output
  accept,           // exit 0, output is a Delaunay mesh
  reject_or_warn,   // trailing bytes: exit 2, or exit 0 with a warning; both name the problem
};

struct Expectation {
  Expect expect;
  std::vector<std::string> keywords;  // stderr must contain at least one (case-insensitive)
};

const std::map<std::string, Expectation>& expectations() {
  static const std::map<std::string, Expectation> table = {
      {"binary_ply_face_count_too_large.ply", {Expect::reject, {"truncated"}}},
      {"binary_ply_face_count_too_small_trailing_bytes.ply",
       {Expect::reject_or_warn, {"trailing"}}},
      {"binary_ply_truncated_body.ply", {Expect::reject, {"truncated"}}},
      {"binary_ply_vertex_count_too_large.ply",
       {Expect::reject, {"header's counts", "not a triangle", "truncated", "trailing"}}},
      {"duplicated_face.off", {Expect::reject, {"duplicate face"}}},
      {"empty.obj", {Expect::reject, {"empty"}}},
      {"empty.off", {Expect::reject, {"empty"}}},
      {"face_index_out_of_range.obj", {Expect::reject, {"out of range"}}},
      {"face_index_out_of_range.off", {Expect::reject, {"out of range"}}},
      {"face_index_zero.obj", {Expect::reject, {"out of range", "indices start at 1"}}},
      {"garbage.obj", {Expect::reject, {"unexpected", "binary", "unknown"}}},
      {"garbage_after_off_header.off", {Expect::reject, {"expected"}}},
      {"header_only.off", {Expect::reject, {"empty", "no faces"}}},
      {"no_faces_points_only.off", {Expect::reject, {"empty", "no faces"}}},
      {"inconsistent_orientation.obj", {Expect::reject, {"orient"}}},
      {"inf_coordinate.obj", {Expect::reject, {"non-finite", "inf"}}},
      {"nan_coordinate.obj", {Expect::reject, {"non-finite", "nan"}}},
      {"nan_coordinate.off", {Expect::reject, {"non-finite", "nan"}}},
      {"mixed_tri_quad_pentagon.obj", {Expect::reject, {"not a triangle"}}},
      {"quad_mesh_cube.obj", {Expect::reject, {"not a triangle"}}},
      {"quad_mesh_cube.off", {Expect::reject, {"not a triangle"}}},
      {"moebius_strip_nonorientable.obj", {Expect::reject, {"non-orientable"}}},
      {"nonmanifold_edge_three_faces.obj", {Expect::reject, {"non-manifold edge"}}},
      {"nonmanifold_vertex_bowtie.obj", {Expect::reject, {"non-manifold vertex"}}},
      {"nonmanifold_vertex_two_cones.obj", {Expect::reject, {"non-manifold vertex"}}},
      {"not_a_mesh.ply", {Expect::reject, {"header"}}},
      {"repeated_vertex_index_in_face.obj", {Expect::reject, {"repeated"}}},
      {"truncated.off", {Expect::reject, {"truncated"}}},
      {"truncated_mid_vertex.obj", {Expect::reject, {"line ends", "truncated", "expected"}}},
      {"zero_area_face_coincident_vertices.obj", {Expect::reject, {"degenerate"}}},
      {"zero_area_face_collinear.off", {Expect::reject, {"degenerate"}}},
      {"isolated_vertices.obj", {Expect::accept, {}}},
      {"unwelded_seam_duplicate_vertices.obj", {Expect::accept, {}}},
      {"valid_tetrahedron.obj", {Expect::accept, {}}},
      {"valid_tetrahedron_binary.ply", {Expect::accept, {}}},
  };
  return table;
}

std::vector<std::string> bad_files() {
  std::vector<std::string> names;
  if (const auto dir = meshes_dir()) {
    for (const auto& p : mesh_files(*dir / "bad")) names.push_back(p.filename().string());
  }
  if (names.empty()) names.emplace_back("none");  // the test then skips
  return names;
}

::testing::AssertionResult names_problem(const std::string& err,
                                         const std::vector<std::string>& keywords) {
  for (const auto& k : keywords) {
    if (contains_ci(err, k)) return ::testing::AssertionSuccess();
  }
  auto failure = ::testing::AssertionFailure() << "stderr names none of:";
  for (const auto& k : keywords) failure << " '" << k << "'";
  return failure << "\nstderr: " << err;
}

class BadInputTest : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(BadInputTest, MakeDoesWhatTheManifestSays) {
  DELMESH_REQUIRE_MESHES(meshes);
  const std::string name = GetParam();
  const fs::path input = meshes / "bad" / name;
  const auto it = expectations().find(name);
  ASSERT_NE(it, expectations().end())
      << "no expectation for new file bad/" << name << "; add it to the table (see MANIFEST.md)";
  const Expectation& e = it->second;
  const fs::path out = tmp("out.obj");
  const fs::path stats = tmp("stats.json");
  const RunResult r = run_delmesh(
      {"make", input.string(), "-o", out.string(), "--stats", stats.string(), "--quiet"});
  ASSERT_LT(r.exit_code, 128) << "crashed: " << r.describe();
  EXPECT_FALSE(contains_ci(r.err, "internal error")) << r.describe();

  auto expect_rejected = [&] {
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(names_problem(r.err, e.keywords));
    EXPECT_TRUE(contains_ci(r.err, "delmesh: error:")) << r.describe();
    // A message naming a vertex or face by number says how it counts.
    static const std::regex numbered(R"(\b(vertex|vertices|face|faces|facet|index) -?\d)");
    if (std::regex_search(r.err, numbered)) {
      EXPECT_TRUE(contains_ci(r.err, "counting from") || contains_ci(r.err, "counts from") ||
                  contains_ci(r.err, "indices start at"))
          << r.describe();
    }
    if (name.starts_with("zero_area")) {
      EXPECT_TRUE(contains_ci(r.err, "face")) << "does not name the face: " << r.describe();
    }
    EXPECT_FALSE(fs::exists(out)) << "output written on failure";
    EXPECT_FALSE(fs::exists(stats)) << "stats written on failure";
    EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{}) << "leftover files";
  };
  auto expect_clean_delaunay = [&] {
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    ASSERT_TRUE(fs::exists(out));
    EXPECT_FALSE(contains_ci(read_bytes(out), "nan")) << "NaN in the output";
    const RunResult c = run_delmesh({"check", out.string()});
    EXPECT_EQ(c.exit_code, 0) << c.describe();
  };

  switch (e.expect) {
    case Expect::reject:
      expect_rejected();
      break;
    case Expect::accept: {
      expect_clean_delaunay();
      const nlohmann::json j = parse_json(read_bytes(stats));
      EXPECT_EQ(j["converged"], true);
      const std::size_t isolated = name == "isolated_vertices.obj" ? 3 : 0;
      EXPECT_EQ(j["input"]["isolated_vertices"], isolated);
      EXPECT_EQ(j["output"]["isolated_vertices"], isolated) << "isolated vertices are kept";
      // ... and said so (MANIFEST.md: "warning, or drop them").
      EXPECT_EQ(contains_ci(r.err, "3 vertices that no face uses"), isolated > 0) << r.describe();
      if (name == "unwelded_seam_duplicate_vertices.obj") {
        const RunResult c = run_delmesh({"check", "--json", out.string()});
        EXPECT_GT(parse_json(c.out)["boundary_edges"].get<int>(), 0) << "the crack is open";
      }
      break;
    }
    case Expect::reject_or_warn:
      if (r.exit_code == 2) {
        expect_rejected();
      } else {
        EXPECT_EQ(r.exit_code, 0) << r.describe();
        EXPECT_TRUE(names_problem(r.err, e.keywords)) << "no warning";
        EXPECT_TRUE(contains_ci(r.err, "warning")) << r.describe();
      }
      break;
  }
}

// The rejected inputs that are meshes with defects (not broken files): what
// `make --repair` and `delmesh repair` fix (issue 28).
bool repairable(const std::string& name) {
  static const std::vector<std::string> names = {
      "duplicated_face.off", "inconsistent_orientation.obj", "mixed_tri_quad_pentagon.obj",
      "quad_mesh_cube.obj", "quad_mesh_cube.off", "moebius_strip_nonorientable.obj",
      "nonmanifold_edge_three_faces.obj", "nonmanifold_vertex_bowtie.obj",
      "nonmanifold_vertex_two_cones.obj", "repeated_vertex_index_in_face.obj",
      "zero_area_face_coincident_vertices.obj", "zero_area_face_collinear.off"};
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST_P(BadInputTest, MakeRepairFixesTheMeshesAndStillRejectsTheRest) {
  DELMESH_REQUIRE_MESHES(meshes);
  const std::string name = GetParam();
  const auto it = expectations().find(name);
  ASSERT_NE(it, expectations().end());
  const fs::path input = meshes / "bad" / name;
  const fs::path out = tmp("out.obj");
  const fs::path stats = tmp("stats.json");
  const RunResult plain = run_delmesh({"make", input.string(), "-o", out.string(), "--quiet"});
  const RunResult r = run_delmesh(
      {"make", "--repair", input.string(), "-o", out.string(), "--stats", stats.string(), "--quiet"});
  ASSERT_LT(r.exit_code, 128) << "crashed: " << r.describe();
  EXPECT_FALSE(contains_ci(r.err, "internal error")) << r.describe();
  if (it->second.expect != Expect::accept && !repairable(name)) {
    // Broken files: the verdict without --repair.
    EXPECT_EQ(r.exit_code, plain.exit_code) << r.describe();
    if (r.exit_code == 2) {
      EXPECT_FALSE(fs::exists(out)) << "output written on failure";
    }
    EXPECT_FALSE(contains_ci(plain.err, "--repair")) << "a hint that would not help: " << plain.describe();
    return;
  }
  if (repairable(name)) {
    EXPECT_EQ(plain.exit_code, 2) << plain.describe();
    EXPECT_TRUE(contains_ci(plain.err, "make --repair")) << "no hint: " << plain.describe();
  }
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 0);
  const nlohmann::json j = parse_json(read_bytes(stats));
  ASSERT_TRUE(j.contains("repair"));
  EXPECT_EQ(j["repair"]["changed"].get<bool>(), repairable(name) || name.starts_with("unwelded"))
      << j["repair"].dump();
}

INSTANTIATE_TEST_SUITE_P(cli, BadInputTest, ::testing::ValuesIn(bad_files()),
                         [](const auto& param_info) { return param_name(param_info.param); });

// `check` and `convert` refuse the same inputs with exit 2.
using cli_bad_input = CliTest;  // suite names start with "cli" for ctest -R cli

TEST_F(cli_bad_input, CheckAndConvertRejectMalformedInput) {
  DELMESH_REQUIRE_MESHES(meshes);
  for (const char* name : {"nonmanifold_edge_three_faces.obj", "nan_coordinate.off", "empty.obj",
                           "moebius_strip_nonorientable.obj"}) {
    const fs::path input = meshes / "bad" / name;
    const RunResult c = run_delmesh({"check", input.string()});
    EXPECT_EQ(c.exit_code, 2) << name << ": " << c.describe();
    const RunResult j = run_delmesh({"check", "--json", input.string()});
    EXPECT_EQ(j.exit_code, 2) << name << ": " << j.describe();
    const fs::path out = tmp("out.ply");
    const RunResult v = run_delmesh({"convert", input.string(), out.string()});
    EXPECT_EQ(v.exit_code, 2) << name << ": " << v.describe();
    EXPECT_FALSE(fs::exists(out));
  }
}

// One input rule (validate_input) for every command and every make mode: the
// same exit code and the same message for the same file, nothing written.
// `distance` alone is lenient (it samples any surface). A strip a hair off the
// line is accepted by all.
TEST_F(cli_bad_input, EveryCommandGivesTheSameVerdictOnZeroAreaFaces) {
  auto strip_obj = [](double lift) {
    std::string text;
    for (int i = 0; i <= 4; ++i) text += fmt::format("v {} 0 0\n", i);
    for (int i = 0; i < 4; ++i) text += fmt::format("v {}.5 {} 0\n", i, lift);
    for (int i = 0; i < 4; ++i) {
      text += fmt::format("f {} {} {}\n", i + 1, i + 2, i + 6);
      if (i < 3) text += fmt::format("f {} {} {}\n", i + 6, i + 2, i + 7);
    }
    return text;
  };
  std::vector<fs::path> inputs;
  write_file(tmp("strip.obj"), strip_obj(0));
  inputs.push_back(tmp("strip.obj"));
  if (const auto meshes = meshes_dir()) {
    inputs.push_back(*meshes / "bad" / "zero_area_face_collinear.off");
    inputs.push_back(*meshes / "bad" / "zero_area_face_coincident_vertices.obj");
  }
  const fs::path out = tmp("out.obj");
  const std::vector<std::vector<std::string>> commands = {
      {"check"},
      {"check", "--json"},
      {"convert", "IN", out.string()},
      {"idt"},
      {"laplacian", "IN", "-o", tmp("L.mtx").string()},
      {"voronoi", "IN", "-o", out.string()},
      {"make", "IN", "-o", out.string()},
      {"make", "IN", "-o", out.string(), "--boundary", "keep"},
      {"make", "IN", "-o", out.string(), "--preserve-geometry"},
      {"make", "IN", "-o", out.string(), "--feature-threshold", "0.5"}};
  auto args_for = [](std::vector<std::string> c, const fs::path& in) {
    if (c.size() == 1 || c[1] != "IN") c.emplace_back("IN");
    for (auto& a : c)
      if (a == "IN") a = in.string();
    return c;
  };
  for (const fs::path& in : inputs) {
    std::string first;
    for (const auto& c : commands) {
      const RunResult r = run_delmesh(args_for(c, in));
      EXPECT_EQ(r.exit_code, 2) << r.describe();
      EXPECT_TRUE(contains_ci(r.err, "is degenerate (zero area)")) << r.describe();
      EXPECT_TRUE(contains_ci(r.err, "counting from 0")) << r.describe();
      // The same verdict, then the way out: the command's own repair hint.
      const std::string hint = c[0] == "make" ? "; `delmesh make --repair` fixes this"
                                              : "; `delmesh repair` fixes this";
      const std::size_t at = r.err.find(hint);
      EXPECT_NE(at, std::string::npos) << r.describe();
      const std::string verdict = r.err.substr(0, at);
      if (first.empty()) first = verdict;
      EXPECT_EQ(verdict, first) << "not the same message as `check`: " << r.describe();
      EXPECT_FALSE(fs::exists(out)) << r.describe();
    }
    const RunResult d = run_delmesh({"distance", in.string(), in.string()});
    EXPECT_EQ(d.exit_code, 0) << d.describe();
  }
  write_file(tmp("needles.obj"), strip_obj(1e-9));
  for (const auto& c : commands) {
    if (c[0] == "make" || c[0] == "voronoi") continue;  // long runs; the library test covers them
    const RunResult r = run_delmesh(args_for(c, tmp("needles.obj")));
    EXPECT_NE(r.exit_code, 2) << r.describe();
  }
}

// A coordinate beyond the float range cannot go to STL: make says so before
// the work (exit 2, nothing written), where it used to crash in the exact
// check of the rounded output (GMP's SIGFPE on an infinity).
TEST_F(cli_bad_input, CoordinatesBeyondTheFloatRangeCannotBeWrittenAsStl) {
  const fs::path in = tmp("huge.obj");
  write_file(in, "v 0 0 0\nv 1e39 0 0\nv 0 1e39 0\nv 0 0 1e39\n"
                 "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const RunResult r = run_delmesh({"make", in.string(), "-o", tmp("out.stl").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "outside the float range")) << r.describe();
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"huge.obj"});
  const RunResult s = run_delmesh({"make", in.string(), "-o", "-", "--mesh-format", "stl"});
  EXPECT_EQ(s.exit_code, 2) << s.describe();
  EXPECT_TRUE(s.out.empty());
  // The same mesh goes to a format of doubles.
  EXPECT_EQ(run_delmesh({"make", in.string(), "-o", tmp("out.ply").string()}).exit_code, 0);
}

}  // namespace
}  // namespace delmesh::cli_test
