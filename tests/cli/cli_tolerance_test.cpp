// make --tolerance from the command line: the output stays within D of the
// input as `delmesh distance` measures it, the stats say what moved, and
// values that cannot apply are refused before anything is written.

#include <cmath>
#include <random>
#include <sstream>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

class CliTolerance : public CliTest {};

// A generated plane with every z moved by a normal deviate of 1e-9: every
// face its own plane, where the exact mode conforms to every input edge.
fs::path jittered_plane(const fs::path& dir) {
  const fs::path flat = dir / "flat.obj";
  const RunResult g =
      run_delmesh({"generate", "planar-random", "-o", flat.string(), "--resolution", "300"});
  EXPECT_EQ(g.exit_code, 0) << g.describe();
  std::istringstream in(read_bytes(flat));
  std::ostringstream out;
  out.precision(17);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1e-9);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x = 0, y = 0, z = 0;
      v >> x >> y >> z;
      out << "v " << x << ' ' << y << ' ' << z + normal(rng) << '\n';
    } else {
      out << line << '\n';
    }
  }
  const fs::path jittered = dir / "jittered.obj";
  write_file(jittered, out.str());
  return jittered;
}

TEST_F(CliTolerance, OutputWithinTheToleranceAsDistanceMeasuresIt) {
  const fs::path in = jittered_plane(tmp());
  for (const char* tolerance : {"1e-6", "1e-3"}) {
    SCOPED_TRACE(tolerance);
    const fs::path out = tmp("out.obj");
    const RunResult r = run_delmesh({"make", in.string(), "-o", out.string(), "--preserve-geometry",
                                     "--tolerance", tolerance, "--stats", "-"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const nlohmann::json stats = parse_json(r.out);
    EXPECT_EQ(stats["status"], "converged");
    EXPECT_EQ(stats["options"]["tolerance"].get<double>(), std::stod(tolerance));
    EXPECT_GT(stats["surface_swaps"].get<std::size_t>(), 0u);
    EXPECT_LE(stats["surface_error_bound"].get<double>(), std::stod(tolerance));
    EXPECT_NE(r.err.find("moved the surface"), std::string::npos) << r.err;
    const RunResult d = run_delmesh({"distance", in.string(), out.string(), "--json"});
    ASSERT_EQ(d.exit_code, 0) << d.describe();
    EXPECT_LE(parse_json(d.out)["hausdorff_pct"].get<double>(), 100 * std::stod(tolerance));
    const RunResult c = run_delmesh({"check", out.string()});
    EXPECT_EQ(c.exit_code, 0) << c.describe();
  }
}

TEST_F(CliTolerance, RefusedWhereItCannotApply) {
  const fs::path in = tmp("d.obj");
  write_file(in, nld_diamond_obj());
  const fs::path out = tmp("o.obj");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--tolerance", "1e-3"},
        std::vector<std::string>{"--preserve-geometry", "--tolerance", "-1"},
        std::vector<std::string>{"--preserve-geometry", "--tolerance", "nan"},
        std::vector<std::string>{"--preserve-geometry", "--tolerance", "inf"},
        std::vector<std::string>{"--preserve-geometry", "--tolerance", ""}}) {
    std::vector<std::string> args = {"make", in.string(), "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_NE(r.err.find("--tolerance"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace delmesh::cli_test
