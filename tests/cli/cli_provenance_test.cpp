// delmesh make --provenance: one JSON record per added vertex that puts it
// where the output file has it, from the input file's faces and edges; '-'
// for stdout; nothing written by a run that fails.

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

using cli_provenance = CliTest;  // suite names start with "cli" for ctest -R cli

// Every record of `records` (the parsed array) against the input and output
// files; returns the kinds seen.
std::set<std::string> expect_records(const nlohmann::json& records, const fs::path& input,
                                     const fs::path& output) {
  std::set<std::string> kinds;
  const IndexedMesh in = read_mesh(input).mesh;
  const IndexedMesh out = read_mesh(output).mesh;
  const std::size_t n_in = in.positions.size(), n_out = out.positions.size();
  EXPECT_TRUE(records.is_array());
  EXPECT_EQ(records.size(), n_out - n_in);
  Vec3 lo = in.positions.front(), hi = lo;
  for (const Vec3& p : in.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-12 * (hi - lo).norm();
  std::set<std::pair<std::uint32_t, std::uint32_t>> input_edges;
  for (const Triangle& t : in.triangles)
    for (int k = 0; k < 3; ++k) input_edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  std::vector<bool> made(n_out, false);
  std::fill(made.begin(), made.begin() + static_cast<std::ptrdiff_t>(n_in), true);
  for (const auto& r : records) {
    const std::size_t v = r.at("vertex").get<std::size_t>();
    kinds.insert(r.at("kind").get<std::string>());
    EXPECT_TRUE(v >= n_in && v < n_out && !made[v]) << r.dump();
    if (v < n_in || v >= n_out) continue;
    Vec3 x;
    if (r.contains("face")) {
      const Triangle& t = in.triangles.at(r.at("face").get<std::size_t>());
      const auto b = r.at("barycentric").get<std::vector<double>>();
      EXPECT_EQ(b.size(), 3u);
      if (b.size() != 3) continue;
      for (const double w : b) EXPECT_GE(w, -1e-12) << r.dump();
      EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-12);
      x = b[0] * in.positions[t[0]] + b[1] * in.positions[t[1]] + b[2] * in.positions[t[2]];
    } else {
      const bool on_input = r.contains("edge");
      const auto e = r.at(on_input ? "edge" : "output_edge").get<std::vector<std::uint32_t>>();
      const double t = r.at("t").get<double>();
      EXPECT_TRUE(t >= 0 && t <= 1) << r.dump();
      if (on_input) {
        EXPECT_EQ(input_edges.count(std::minmax(e.at(0), e.at(1))), 1u) << r.dump();
      } else {
        EXPECT_TRUE(made.at(e.at(0)) && made.at(e.at(1))) << "refers forward: " << r.dump();
      }
      const std::vector<Vec3>& from = on_input ? in.positions : out.positions;
      x = (1 - t) * from.at(e.at(0)) + t * from.at(e.at(1));
    }
    EXPECT_LE((x - out.positions[v]).norm(), tol) << r.dump();
    made[v] = true;
  }
  return kinds;
}

TEST_F(cli_provenance, FileRecordsEveryAddedVertexOnTheInput) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  std::set<std::string> kinds;
  for (const std::vector<std::string>& mode :
       {std::vector<std::string>{"--preserve-geometry"}, {}, {"--feature-threshold", "0.9"}}) {
    std::vector<std::string> args = {"make", in.string(), "-o", tmp("out.obj").string(), "-q",
                                     "--provenance", tmp("p.json").string()};
    args.insert(args.end(), mode.begin(), mode.end());
    const RunResult r = run_delmesh(args);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const nlohmann::json j = parse_json(read_bytes(tmp("p.json")));
    EXPECT_FALSE(j.empty());
    const std::set<std::string> k = expect_records(j, in, tmp("out.obj"));
    kinds.insert(k.begin(), k.end());
  }
  EXPECT_EQ(kinds.count("preserve"), 1u);
  EXPECT_EQ(kinds.count("tetrefine"), 1u);
}

TEST_F(cli_provenance, BoundarySplitsOnInputEdges) {
  const fs::path in = tmp("hemi.obj");
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", in.string()}).exit_code, 0);
  const RunResult r = run_delmesh({"make", in.string(), "-o", tmp("out.obj").string(), "-q",
                                   "--provenance", tmp("p.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(read_bytes(tmp("p.json")));
  EXPECT_EQ(expect_records(j, in, tmp("out.obj")).count("boundary"), 1u);
  for (const auto& rec : j)
    if (rec.at("kind") == "boundary") {
      EXPECT_TRUE(rec.contains("edge")) << rec.dump();
    }
}

TEST_F(cli_provenance, StdoutHasTheSameRecords) {
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult file = run_delmesh({"make", in.string(), "-o", tmp("a.obj").string(), "-q",
                                      "--preserve-geometry", "--provenance", tmp("p.json").string()});
  ASSERT_EQ(file.exit_code, 0) << file.describe();
  const RunResult out = run_delmesh({"make", in.string(), "-o", tmp("b.obj").string(), "-q",
                                     "--preserve-geometry", "--provenance", "-"});
  ASSERT_EQ(out.exit_code, 0) << out.describe();
  EXPECT_EQ(out.out, read_bytes(tmp("p.json")));
  EXPECT_EQ(read_bytes(tmp("a.obj")), read_bytes(tmp("b.obj")));
  // With the statistics on stdout too: refused before any work.
  const RunResult both = run_delmesh({"make", in.string(), "-o", tmp("c.obj").string(), "-q",
                                      "--stats", "-", "--provenance", "-"});
  EXPECT_EQ(both.exit_code, 2) << both.describe();
  EXPECT_FALSE(fs::exists(tmp("c.obj")));
}

TEST_F(cli_provenance, FailedRunWritesNoFile) {
  // Unreadable input: exit 2, nothing written.
  write_file(tmp("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  RunResult r = run_delmesh({"make", tmp("bad.obj").string(), "-o", tmp("out.obj").string(),
                             "--provenance", tmp("p.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  // Mesh output in a missing folder: refused before any work.
  write_file(tmp("in.obj"), nld_diamond_obj());
  r = run_delmesh({"make", tmp("in.obj").string(), "-o", tmp("none/out.obj").string(),
                   "--provenance", tmp("p.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  // The provenance in a missing folder: refused before the mesh is written.
  r = run_delmesh({"make", tmp("in.obj").string(), "-o", tmp("out.obj").string(),
                   "--provenance", tmp("none/p.json").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(tmp("out.obj")));
  // The provenance file is the input, by its name (a mesh's) or through a link.
  fs::create_symlink(tmp("in.obj"), tmp("link.json"));
  for (const char* name : {"in.obj", "link.json"}) {
    r = run_delmesh({"make", tmp("in.obj").string(), "-o", tmp("out.obj").string(), "--provenance",
                     tmp(name).string()});
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_EQ(read_bytes(tmp("in.obj")), nld_diamond_obj());
  }
  EXPECT_TRUE(contains_ci(r.err, "overwrite the input")) << r.describe();
  const std::vector<std::string> left = list_dir(tmp());
  EXPECT_EQ(left, (std::vector<std::string>{"bad.obj", "in.obj", "link.json"}));
}

}  // namespace
}  // namespace delmesh::cli_test
