// delmesh table: one row per mesh, the keys of make --stats in JSON, and a
// bad mesh skipped with exit 2 while the others are still reported.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_test_util.h"
#include "support/sanitized.h"

namespace delmesh::cli_test {
namespace {

using cli_table = CliTest;

// --format jsonl's objects, one a line.
std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(parse_json(line));
  return lines;
}

TEST_F(cli_table, JsonHasOneObjectPerMeshWithMakeKeys) {
  const fs::path a = tmp("knot.off"), b = tmp("hemi.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"table", a.string(), b.string(), "--format", "json", "--error-samples", "5000"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["mesh"], a.string());
  EXPECT_EQ(j[1]["mesh"], b.string());
  for (const auto& row : j) {
    for (const char* key :
         {"input.edges", "swaps", "passes", "refined.exposed2", "refined.exposed3",
          "angles.before.min", "angles.after.max", "converged", "error.hausdorff_pct"})
      EXPECT_NE(find_dotted(row, key), nullptr) << key;
    EXPECT_TRUE(row["converged"].get<bool>());
  }
  // The same run as make gives the same counts.
  const RunResult m =
      run_delmesh({"make", a.string(), "-o", tmp("k.obj").string(), "--stats", "-", "-q"});
  ASSERT_EQ(m.exit_code, 0) << m.describe();
  const nlohmann::json mj = parse_json(m.out);
  EXPECT_EQ(mj["swaps"], j[0]["swaps"]);
  EXPECT_EQ(mj["output"]["vertices"], j[0]["output"]["vertices"]);
  // One progress line per mesh on stderr.
  EXPECT_NE(r.err.find("[1/2]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2]"), std::string::npos) << r.err;
}

// A file name that is not UTF-8 (Linux allows any bytes) is written with
// U+FFFD in the JSON, as every other --json does; it failed the whole table
// with an internal error.
TEST_F(cli_table, JsonOfAFileNameThatIsNotUtf8) {
  const fs::path odd = tmp("a\xff" "b.obj"), b = tmp("tri.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", odd.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"table", odd.string(), b.string(), "--format", "json", "-q", "--no-error"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_NE(j[0]["mesh"].get<std::string>().find("a\xef\xbf\xbd" "b.obj"), std::string::npos);
  EXPECT_EQ(j[1]["mesh"], b.string());
}

TEST_F(cli_table, MarkdownRowsAndBadMeshSkipped) {
  const fs::path a = tmp("slab.off"), bad = tmp("bad.obj");
  ASSERT_EQ(run_delmesh({"generate", "thin-slab", "-o", a.string()}).exit_code, 0);
  write_file(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 3\n");
  const RunResult r = run_delmesh({"table", a.string(), bad.string(), "--no-error"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  // Header, separator and one row.
  std::size_t rows = 0;
  for (std::size_t p = r.out.find('\n'); p != std::string::npos; p = r.out.find('\n', p + 1))
    ++rows;
  EXPECT_EQ(rows, 3u) << r.out;
  EXPECT_NE(r.out.find("| slab.off |"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("bad.obj"), std::string::npos) << r.err;
}

// From a review: a mesh name with a comma and quotes broke the CSV row into
// more fields than the header has, and a | broke the Markdown row.
TEST_F(cli_table, NamesWithSeparatorsStayOneField) {
  const fs::path odd = tmp("c,d \"e\".obj"), bar = tmp("a|b.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", odd.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", bar.string()}).exit_code, 0);
  const RunResult csv = run_delmesh({"table", odd.string(), "--format", "csv", "--no-error", "-q"});
  ASSERT_EQ(csv.exit_code, 0) << csv.describe();
  // RFC 4180 fields: split outside quotes, a doubled quote inside one is a quote.
  auto fields = [](const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        out.emplace_back();
      } else {
        out.back() += c;
      }
    }
    return out;
  };
  const std::size_t eol = csv.out.find('\n');
  ASSERT_NE(eol, std::string::npos) << csv.out;
  const std::string header = csv.out.substr(0, eol);
  const std::string row = csv.out.substr(eol + 1, csv.out.find('\n', eol + 1) - eol - 1);
  const std::vector<std::string> h = fields(header), f = fields(row);
  EXPECT_EQ(f.size(), h.size()) << row;
  EXPECT_EQ(f.at(0), odd.filename().string());
  const RunResult md = run_delmesh({"table", bar.string(), "--no-error", "-q"});
  ASSERT_EQ(md.exit_code, 0) << md.describe();
  auto cells = [](const std::string& line) {  // unescaped | only
    std::size_t n = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '\\') {
        ++i;
      } else if (line[i] == '|') {
        ++n;
      }
    }
    return n;
  };
  const std::size_t first = md.out.find('\n'), second = md.out.find('\n', first + 1);
  const std::string md_header = md.out.substr(0, first);
  const std::string md_row = md.out.substr(second + 1, md.out.find('\n', second + 1) - second - 1);
  EXPECT_EQ(cells(md_row), cells(md_header)) << md_row;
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

// From a review of batch use: a data set with one mesh.obj per folder gave
// as many "mesh.obj" rows, which no script could tell apart. Rows of
// different files have different Mesh cells, in Markdown and CSV; a name
// no other input shares stays the file name.
TEST_F(cli_table, RowsOfFilesWithOneNameInTwoFoldersDiffer) {
  fs::create_directories(tmp("a"));
  fs::create_directories(tmp("b"));
  const fs::path a = tmp("a") / "mesh.obj", b = tmp("b") / "mesh.obj", c = tmp("a") / "other.obj";
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", c.string()}).exit_code, 0);
  for (const char* format : {"csv", "md"}) {
    const RunResult r = run_delmesh(
        {"table", a.string(), b.string(), c.string(), "--format", format, "--no-error", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    std::vector<std::string> names;  // the first cell of every row after the header(s)
    std::size_t line = 0;
    for (std::size_t p = 0, q; (q = r.out.find('\n', p)) != std::string::npos; p = q + 1, ++line) {
      if (line < (std::string(format) == "md" ? 2u : 1u)) continue;
      const std::string row = r.out.substr(p, q - p);
      names.push_back(std::string(format) == "md" ? row.substr(2, row.find(" |", 2) - 2)
                                                  : row.substr(0, row.find(',')));
    }
    ASSERT_EQ(names.size(), 3u) << r.out;
    EXPECT_NE(names[0], names[1]) << r.out;
    EXPECT_NE(names[0].find("mesh.obj"), std::string::npos) << r.out;
    EXPECT_NE(names[1].find("mesh.obj"), std::string::npos) << r.out;
    EXPECT_EQ(names[2], "other.obj") << r.out;
  }
  // The same file twice is one file: its rows keep the file name.
  const RunResult twice =
      run_delmesh({"table", a.string(), a.string(), "--format", "csv", "--no-error", "-q"});
  ASSERT_EQ(twice.exit_code, 0) << twice.describe();
  EXPECT_NE(twice.out.find("\nmesh.obj,"), std::string::npos) << twice.out;
}

// From a review of batch use: a mesh whose run failed otherwise than on bad
// input (here out of memory: a .obj that is a link to /dev/zero, read under
// an address-space limit) ended the whole table with an internal error and
// printed none of the rows already made. It is skipped with its message;
// the other meshes are still reported, and the exit status is 1.
TEST_F(cli_table, AMeshThatRunsOutOfMemoryIsSkippedAndTheOthersReported) {
  // AddressSanitizer reserves terabytes of address space at start: no
  // address-space limit leaves it room to run.
  if (test::kSanitized)
    GTEST_SKIP() << "an address-space limit and AddressSanitizer exclude each other";
  const fs::path a = tmp("a.obj"), b = tmp("b.obj"), endless = tmp("endless.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  std::error_code ec;
  fs::create_symlink("/dev/zero", endless, ec);
  if (ec) GTEST_SKIP() << "cannot link to /dev/zero: " << ec.message();
  for (const char* format : {"csv", "json", "jsonl"}) {
    const RunResult r =
        run_delmesh_limited({"table", a.string(), endless.string(), b.string(), "--format", format,
                             "--no-error", "-q", "--threads", "1"},
                            std::size_t{256} << 20);
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_NE(r.err.find("endless.obj: skipped"), std::string::npos) << r.describe();
    if (std::string(format) == "jsonl") {
      const std::vector<nlohmann::json> lines = json_lines(r.out);
      ASSERT_EQ(lines.size(), 3u) << r.out;
      EXPECT_EQ(lines[1]["mesh"], endless.string());
      EXPECT_EQ(lines[1]["skipped"], "internal_error");
      EXPECT_EQ(lines[2]["mesh"], b.string());
    } else if (std::string(format) == "json") {
      const nlohmann::json j = parse_json(r.out);
      ASSERT_TRUE(j.is_array()) << r.out;
      ASSERT_EQ(j.size(), 2u) << r.out;
      EXPECT_EQ(j[0]["mesh"], a.string());
      EXPECT_EQ(j[1]["mesh"], b.string());
    } else {
      EXPECT_NE(r.out.find("\na.obj,"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("\nb.obj,"), std::string::npos) << r.out;
    }
  }
}

// From a review of batch use: a data set too large for one command line
// (ARG_MAX) had no way in but xargs, which splits it into several tables
// (several headers, several JSON lists). --files-from takes the names from
// a file, one a line (CRLF and empty lines allowed) or NUL-separated
// (find -print0, for names with a line break), after the MESH arguments:
// the rows are those of the same meshes given as arguments.
TEST_F(cli_table, FilesFromGivesTheRowsOfTheMeshesItNames) {
  const fs::path a = tmp("a.obj"), b = tmp("b.off"), odd = tmp("line\nbreak.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "thin-slab", "-o", odd.string()}).exit_code, 0);
  const auto rows = [](const RunResult& r) {
    std::vector<std::pair<std::string, long>> out;  // (mesh, swaps)
    for (const auto& row : parse_json(r.out)) out.emplace_back(row["mesh"], row["swaps"]);
    return out;
  };
  const std::vector<std::string> common = {"--format", "json", "--no-error", "-q"};
  auto with = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "table");
    args.insert(args.end(), common.begin(), common.end());
    return run_delmesh(args);
  };
  const RunResult direct = with({a.string(), b.string(), odd.string()});
  ASSERT_EQ(direct.exit_code, 0) << direct.describe();
  ASSERT_EQ(rows(direct).size(), 3u);

  const fs::path lines = tmp("list.txt");
  // A byte order mark, CRLF, empty lines.
  write_file(lines, "\xEF\xBB\xBF" + b.string() + "\r\n\n");
  const RunResult by_line = with({a.string(), "--files-from", lines.string()});
  ASSERT_EQ(by_line.exit_code, 0) << by_line.describe();
  EXPECT_EQ(rows(by_line), (std::vector{rows(direct)[0], rows(direct)[1]}));

  const fs::path nul = tmp("list0");
  write_file(nul, a.string() + std::string(1, '\0') + b.string() + std::string(1, '\0') +
                      odd.string() + std::string(1, '\0'));
  const RunResult by_nul = with({"--files-from", nul.string()});
  ASSERT_EQ(by_nul.exit_code, 0) << by_nul.describe();
  EXPECT_EQ(rows(by_nul), rows(direct));

  // A list that cannot be read, or names nothing, is bad usage: nothing is
  // printed on stdout; so is a table of no mesh at all.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--files-from", tmp("missing.txt").string()},
        std::vector<std::string>{"--files-from", tmp("").string()},
        std::vector<std::string>{"--files-from", "/dev/null"}, std::vector<std::string>{}}) {
    const RunResult r = with(args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_EQ(r.out, "") << r.describe();
    EXPECT_NE(r.err, "") << r.describe();
  }
}

// From a review of batch use: among thousands of progress lines the message
// of a skipped mesh scrolls away, and the Markdown table has no column that
// says which mesh did not converge (exit 3). A closing line on stderr counts
// each and names them, with --quiet too.
TEST_F(cli_table, ClosingLinesCountTheSkippedAndTheUnconvergedMeshes) {
  const fs::path good = tmp("good.obj"), bad = tmp("bad.obj"), slow = tmp("slow.obj");
  // A Delaunay mesh (make's output) converges within any number of passes.
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", tmp("t.obj").string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"make", tmp("t.obj").string(), "-o", good.string(), "-q"}).exit_code, 0);
  write_file(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 3\n");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", slow.string()}).exit_code, 0);
  // One pass is not enough for the planar random mesh: it stops unconverged.
  const RunResult alone =
      run_delmesh({"table", slow.string(), "--max-passes", "1", "--no-error", "-q"});
  ASSERT_EQ(alone.exit_code, 3) << alone.describe();
  const RunResult r = run_delmesh({"table", good.string(), bad.string(), slow.string(),
                                   "--max-passes", "1", "--no-error", "-q"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  const std::size_t skipped = r.err.find("1 of 3 meshes skipped");
  ASSERT_NE(skipped, std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bad.string(), skipped), std::string::npos) << r.err;
  const std::size_t unconverged = r.err.find("1 of 3 meshes did not converge");
  ASSERT_NE(unconverged, std::string::npos) << r.err;
  EXPECT_NE(r.err.find(slow.string(), unconverged), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(good.string()), std::string::npos) << r.err;
  // Nothing to say, nothing said.
  const RunResult clean = run_delmesh({"table", good.string(), "--no-error", "-q"});
  ASSERT_EQ(clean.exit_code, 0) << clean.describe();
  EXPECT_EQ(clean.err, "");
}


// For data sets of thousands of meshes: JSON Lines, one object a line in
// the order given, the json format's object for a mesh that was made and a
// line for a skipped one too, so that the output accounts for every input.

TEST_F(cli_table, JsonLinesHaveALinePerMeshInOrderTheSkippedIncluded) {
  const fs::path a = tmp("knot.off"), bad = tmp("bad.obj"), b = tmp("hemi.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  write_file(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 3\n");
  const RunResult r = run_delmesh({"table", a.string(), bad.string(), b.string(), "--format",
                                   "jsonl", "--error-samples", "5000", "-q"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  const std::vector<nlohmann::json> lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines[0]["mesh"], a.string());
  EXPECT_EQ(lines[1]["mesh"], bad.string());
  EXPECT_EQ(lines[2]["mesh"], b.string());
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i]["index"], i);
  EXPECT_EQ(lines[1]["skipped"], "bad_input");
  EXPECT_NE(lines[1]["message"].get<std::string>().find("bad.obj"), std::string::npos) << r.out;
  EXPECT_FALSE(lines[1].contains("swaps"));
  // "error" is the geometric error's, as in the json format, never a message.
  EXPECT_FALSE(lines[1].contains("error"));
  EXPECT_TRUE(lines[0]["error"].is_object());
  // On stderr the path is said once (the reader's message starts with it,
  // and its line number).
  const std::size_t said = r.err.find(bad.string() + ": skipped: line 4: not a triangle mesh");
  ASSERT_NE(said, std::string::npos) << r.err;
  const std::string said_line = r.err.substr(said, r.err.find('\n', said) - said);
  EXPECT_EQ(said_line.find(bad.string(), 1), std::string::npos) << r.err;
  // The made meshes' lines are the json format's objects (but the seconds).
  const RunResult listed = run_delmesh(
      {"table", a.string(), b.string(), "--format", "json", "--error-samples", "5000", "-q"});
  ASSERT_EQ(listed.exit_code, 0) << listed.describe();
  const nlohmann::json list = parse_json(listed.out);
  ASSERT_EQ(list.size(), 2u);
  for (const auto& [line, object] : {std::pair{lines[0], list[0]}, std::pair{lines[2], list[1]}}) {
    EXPECT_FALSE(line.contains("skipped"));
    nlohmann::json x = line, y = object;
    x.erase("index");
    x.erase("seconds");
    y.erase("seconds");
    EXPECT_EQ(x, y);
  }
}

// Each line goes out when its mesh is done: the second mesh here is a named
// pipe that gets its data only once the first line is on stdout, so a table
// written at the end would wait for it forever (the writer gives up after a
// minute and the test fails).
TEST_F(cli_table, JsonLinesAreWrittenAsEachMeshIsDone) {
  const fs::path a = tmp("tet.obj"), later = tmp("later.obj"), out = tmp("out.jsonl");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", tmp("hemi.obj").string()}).exit_code,
            0);
  ASSERT_EQ(::mkfifo(later.c_str(), 0600), 0);
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0600);
  ASSERT_GE(fd, 0);
  std::atomic<bool> first_line_seen{false};
  std::thread writer([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    while (std::chrono::steady_clock::now() < until) {
      if (read_bytes(out).find('\n') != std::string::npos) {
        first_line_seen = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    write_file(later, read_bytes(tmp("hemi.obj")));  // opens the pipe: the reader goes on
  });
  const RunResult r = run_delmesh_with_stdout(
      {"table", a.string(), later.string(), "--format", "jsonl", "--no-error", "-q"}, fd);
  writer.join();
  ::close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(first_line_seen) << "the first line was not written before the second mesh";
  const std::vector<nlohmann::json> lines = json_lines(read_bytes(out));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1]["mesh"], later.string());
  EXPECT_TRUE(lines[1]["converged"].get<bool>());
}

// A line that cannot be written ends the run at once (exit 1): the meshes
// after it would be made for nothing.
TEST_F(cli_table, JsonLinesStopAtAFailedWrite) {
  const fs::path a = tmp("tet.obj"), b = tmp("hemi.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "hemisphere", "-o", b.string()}).exit_code, 0);
  const int full = ::open("/dev/full", O_WRONLY);
  if (full < 0) GTEST_SKIP() << "no /dev/full";
  const RunResult r = run_delmesh_with_stdout(
      {"table", a.string(), b.string(), "--format", "jsonl", "--no-error"}, full);
  ::close(full);
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("cannot write to standard output"), std::string::npos) << r.describe();
  EXPECT_NE(r.err.find("[1/2]"), std::string::npos) << r.describe();
  EXPECT_EQ(r.err.find("[2/2]"), std::string::npos) << r.describe();
}


// A mesh that takes long among quick ones gets make's pass lines, once it
// has run for a second, each with its place and name; a quick one stays one
// line. The slow one here is a named pipe that gets its data after 1.2 s.
TEST_F(cli_table, ALongMeshGetsMakesPassLines) {
  const fs::path quick = tmp("tet.obj"), data = tmp("data.obj"), slow = tmp("slow.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", quick.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "--faces", "2000", "-o", data.string()})
                .exit_code,
            0);
  ASSERT_EQ(::mkfifo(slow.c_str(), 0600), 0);
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    write_file(slow, read_bytes(data));
  });
  const RunResult r = run_delmesh({"table", quick.string(), slow.string(), "--no-error"});
  writer.join();
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.err.find("[1/2] tet.obj: pass"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2] slow.obj: pass 1: "), std::string::npos) << r.err;
  // Then the mesh's own line, last.
  const std::size_t own = r.err.rfind("[2/2] slow.obj: ");
  ASSERT_NE(own, std::string::npos) << r.err;
  EXPECT_GT(own, r.err.rfind(": pass ")) << r.err;
  EXPECT_NE(r.err.find(" edges, ", own), std::string::npos) << r.err;
  const RunResult quiet = run_delmesh({"table", data.string(), "--no-error", "-q"});
  EXPECT_EQ(quiet.err, "") << quiet.describe();
}

}  // namespace
}  // namespace delmesh::cli_test
