// delmesh table: one row per mesh, the keys of make --stats in JSON, and a
// bad mesh skipped with exit 2 while the others are still reported.

#include <algorithm>
#include <string>
#include <vector>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

using cli_table = CliTest;

TEST_F(cli_table, JsonHasOneObjectPerMeshWithMakeKeys) {
  const fs::path a = tmp("knot.off"), b = tmp("hemi.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  const RunResult r = run_delmesh(
      {"table", a.string(), b.string(), "--format", "json", "--error-samples", "5000"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["mesh"], a.string());
  EXPECT_EQ(j[1]["mesh"], b.string());
  for (const auto& row : j) {
    for (const char* key : {"input.edges", "swaps", "passes", "refined.exposed2", "refined.exposed3",
                            "angles.before.min", "angles.after.max", "converged", "error.hausdorff_pct"})
      EXPECT_NE(find_dotted(row, key), nullptr) << key;
    EXPECT_TRUE(row["converged"].get<bool>());
  }
  // The same run as make gives the same counts.
  const RunResult m = run_delmesh({"make", a.string(), "-o", tmp("k.obj").string(), "--stats", "-", "-q"});
  ASSERT_EQ(m.exit_code, 0) << m.describe();
  const nlohmann::json mj = parse_json(m.out);
  EXPECT_EQ(mj["swaps"], j[0]["swaps"]);
  EXPECT_EQ(mj["output"]["vertices"], j[0]["output"]["vertices"]);
  // One progress line per mesh on stderr.
  EXPECT_NE(r.err.find("[1/2]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2]"), std::string::npos) << r.err;
}

TEST_F(cli_table, MarkdownRowsAndBadMeshSkipped) {
  const fs::path a = tmp("slab.off"), bad = tmp("bad.obj");
  ASSERT_EQ(run_delmesh({"generate", "thin-slab", "-o", a.string()}).exit_code, 0);
  write_file(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 3\n");
  const RunResult r = run_delmesh({"table", a.string(), bad.string(), "--no-error"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  // Header, separator and one row.
  std::size_t rows = 0;
  for (std::size_t p = r.out.find('\n'); p != std::string::npos; p = r.out.find('\n', p + 1)) ++rows;
  EXPECT_EQ(rows, 3u) << r.out;
  EXPECT_NE(r.out.find("| slab.off |"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("bad.obj"), std::string::npos) << r.err;
}

// --quiet drops the progress lines; the Seconds column has digits even for a
// run of a fraction of a millisecond (two fixed decimals printed 0.00).
TEST_F(cli_table, QuietAndSecondsWithSignificantDigits) {
  const fs::path a = tmp("slab.off");
  ASSERT_EQ(run_delmesh({"generate", "thin-slab", "-o", a.string()}).exit_code, 0);
  const RunResult r = run_delmesh({"table", a.string(), "--no-error", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.err, "");
  const std::size_t row = r.out.find("| slab.off |");
  ASSERT_NE(row, std::string::npos) << r.out;
  std::vector<std::string> cells;
  std::string line = r.out.substr(row, r.out.find('\n', row) - row);
  for (std::size_t p = 1, q; (q = line.find('|', p)) != std::string::npos; p = q + 1)
    cells.push_back(line.substr(p, q - p));
  ASSERT_EQ(cells.size(), 12u) << line;  // the columns of the header
  const double seconds = std::stod(cells[10]);
  EXPECT_GT(seconds, 0.0) << line;
  // The same in CSV (the 20th column), which once printed 4 fixed decimals.
  const RunResult csv =
      run_delmesh({"table", a.string(), "--no-error", "--quiet", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.describe();
  const std::size_t crow = csv.out.find("slab.off,");
  ASSERT_NE(crow, std::string::npos) << csv.out;
  std::string cline = csv.out.substr(crow, csv.out.find('\n', crow) - crow);
  std::vector<std::string> fields;
  for (std::size_t p = 0, q;; p = q + 1) {
    q = cline.find(',', p);
    fields.push_back(cline.substr(p, q == std::string::npos ? q : q - p));
    if (q == std::string::npos) break;
  }
  ASSERT_EQ(fields.size(), 22u) << cline;
  EXPECT_GT(std::stod(fields[19]), 0.0) << cline;
  // Significant digits: those from the first nonzero one, before any exponent.
  const std::string mantissa = fields[19].substr(0, fields[19].find_first_of("eE"));
  const std::size_t lead = mantissa.find_first_of("123456789");
  ASSERT_NE(lead, std::string::npos) << cline;
  EXPECT_LE(std::count_if(mantissa.begin() + static_cast<long>(lead), mantissa.end(),
                          [](char c) { return c >= '0' && c <= '9'; }),
            3)
      << cline;
  const RunResult loud = run_delmesh({"table", a.string(), "--no-error"});
  EXPECT_TRUE(contains_ci(loud.err, "[1/1] slab.off")) << loud.describe();
  const RunResult both = run_delmesh({"table", a.string(), "--no-error", "--measure-error"});
  EXPECT_EQ(both.exit_code, 2) << both.describe();
  const RunResult w = run_delmesh({"table", a.string(), "--no-error", "--error-samples", "10"});
  EXPECT_TRUE(contains_ci(w.err, "--error-samples has no effect with --no-error")) << w.describe();
}

}  // namespace
}  // namespace delmesh::cli_test
