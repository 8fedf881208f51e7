// delmesh laplacian: the Matrix Market files parse and agree with the JSON
// summary; a make output has no negative weight; the intrinsic Laplacian of a
// closed mesh has none either; bad input exits 2 and writes nothing.

#include <cstddef>
#include <sstream>
#include <string>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

using cli_laplacian = CliTest;

struct Market {
  bool header_ok = false;
  long rows = -1, cols = -1, nonzeros = -1;
  long entries = 0;
  bool indices_ok = true;
  double sum = 0.0;
};

Market parse_market(const std::string& text) {
  Market m;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return m;
  m.header_ok = line == "%%MatrixMarket matrix coordinate real general";
  while (std::getline(in, line) && !line.empty() && line[0] == '%') {
  }
  std::istringstream size(line);
  size >> m.rows >> m.cols >> m.nonzeros;
  long i = 0, j = 0;
  double v = 0.0;
  while (in >> i >> j >> v) {
    ++m.entries;
    m.sum += v;
    if (i < 1 || i > m.rows || j < 1 || j > m.cols) m.indices_ok = false;
  }
  return m;
}

TEST_F(cli_laplacian, MarketFilesMatchJsonOnMakeOutput) {
  const fs::path in = tmp("sphere.obj"), out = tmp("sphere_dm.obj");
  ASSERT_EQ(run_delmesh({"generate", "noisy-sphere", "-o", in.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"make", in.string(), "-o", out.string(), "-q"}).exit_code, 0);
  const fs::path l = tmp("L.mtx"), mass = tmp("M.mtx");
  const RunResult r =
      run_delmesh({"laplacian", out.string(), "-o", l.string(), "--mass", mass.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  for (const char* key :
       {"negative_weights", "min_weight", "symmetric", "rows", "nonzeros", "mass_total"})
    ASSERT_NE(find_dotted(j, key), nullptr) << key;
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(), 0u);
  EXPECT_GE(j["min_weight"].get<double>(), 0.0);
  EXPECT_TRUE(j["symmetric"].get<bool>());

  const Market lm = parse_market(read_bytes(l));
  EXPECT_TRUE(lm.header_ok);
  EXPECT_EQ(lm.rows, j["rows"].get<long>());
  EXPECT_EQ(lm.cols, j["rows"].get<long>());
  EXPECT_EQ(lm.nonzeros, j["nonzeros"].get<long>());
  EXPECT_EQ(lm.entries, lm.nonzeros);
  EXPECT_TRUE(lm.indices_ok);
  EXPECT_NEAR(lm.sum, 0.0, 1e-9);  // rows sum to zero

  const Market mm = parse_market(read_bytes(mass));
  EXPECT_TRUE(mm.header_ok);
  EXPECT_EQ(mm.rows, lm.rows);
  EXPECT_EQ(mm.entries, lm.rows);
  EXPECT_NEAR(mm.sum, j["mass_total"].get<double>(), 1e-12 * mm.sum);
  for (const std::string& name : list_dir(tmp())) EXPECT_EQ(name.find(".tmp-"), std::string::npos);
}

TEST_F(cli_laplacian, IntrinsicRemovesNegativeWeights) {
  const fs::path knot = tmp("knot.obj"), l = tmp("L.mtx");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", knot.string()}).exit_code, 0);
  const RunResult ext = run_delmesh({"laplacian", knot.string(), "-o", l.string(), "--json"});
  ASSERT_EQ(ext.exit_code, 0) << ext.describe();
  EXPECT_GT(parse_json(ext.out)["negative_weights"].get<std::size_t>(), 0u);
  const RunResult in =
      run_delmesh({"laplacian", knot.string(), "-o", l.string(), "--intrinsic", "--json"});
  ASSERT_EQ(in.exit_code, 0) << in.describe();
  const nlohmann::json j = parse_json(in.out);
  EXPECT_TRUE(j["intrinsic"].get<bool>());
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(), 0u);
  EXPECT_GT(j["intrinsic_flips"].get<std::size_t>(), 0u);
  EXPECT_EQ(parse_market(read_bytes(l)).nonzeros, j["nonzeros"].get<long>());
}

// beetle.off --preserve-geometry left one weight at -6.9e-17 from rounding
// on an edge check calls Delaunay with no tie: now every weight of a Delaunay
// output is >= 0, and negative_weights agrees with check.
TEST_F(cli_laplacian, NoNegativeWeightWhereCheckSaysDelaunay) {
  DELMESH_REQUIRE_MESHES(meshes);
  const fs::path out = tmp("beetle_dm.off"), l = tmp("L.mtx");
  ASSERT_EQ(run_delmesh({"make", (meshes / "beetle.off").string(), "-o", out.string(),
                         "--preserve-geometry", "-q"})
                .exit_code,
            0);
  const RunResult c = run_delmesh({"check", "--json", out.string()});
  ASSERT_EQ(c.exit_code, 0) << c.describe();
  const RunResult r = run_delmesh({"laplacian", out.string(), "-o", l.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(), 0u);
  EXPECT_GE(j["min_weight"].get<double>(), 0.0);
  // The input is not Delaunay: its negative weights are its NLD edges.
  const fs::path in = meshes / "beetle.off";
  const nlohmann::json ci = parse_json(run_delmesh({"check", "--json", in.string()}).out);
  const nlohmann::json li =
      parse_json(run_delmesh({"laplacian", in.string(), "-o", l.string(), "--json"}).out);
  EXPECT_EQ(li["negative_weights"], ci["nld_interior_edges"].get<std::size_t>() +
                                        ci["obtuse_boundary_edges"].get<std::size_t>());
}

TEST_F(cli_laplacian, BadInputExitsTwoAndWritesNothing) {
  const fs::path l = tmp("L.mtx");
  const RunResult missing = run_delmesh({"laplacian", tmp("none.obj").string(), "-o", l.string()});
  EXPECT_EQ(missing.exit_code, 2) << missing.describe();
  const fs::path bad = tmp("bad.obj");
  write_file(bad, "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  const RunResult broken = run_delmesh({"laplacian", bad.string(), "-o", l.string()});
  EXPECT_EQ(broken.exit_code, 2) << broken.describe();
  const RunResult same = run_delmesh({"laplacian", bad.string(), "-o", bad.string()});
  EXPECT_EQ(same.exit_code, 2) << same.describe();
  EXPECT_FALSE(fs::exists(l));
}

}  // namespace
}  // namespace delmesh::cli_test
