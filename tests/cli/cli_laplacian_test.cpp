// delmesh laplacian: the Matrix Market files parse and agree with the JSON
// summary; a make output has no negative weight; the intrinsic Laplacian of a
// closed mesh has none either; bad input exits 2 and writes nothing; caps,
// thin strips and extreme scales are computed from positions or refused.

#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <fmt/format.h>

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

// Entry (i, j), 1-based, of a Matrix Market file; NaN if it is not stored.
double market_entry(const fs::path& file, long i, long j) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);  // sizes
  long r = 0, c = 0;
  double v = 0.0;
  while (in >> r >> c >> v)
    if (r == i && c == j) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

// From positions (docs/design.md, "Cotangents from positions"): caps 1e-9
// high had no entry and mass 0, a Delaunay strip 1e-8 wide weights of -0 and
// half its area, sides past 1.8e308 no entry, and areas past the double
// range were written as inf or 0 with exit 0.
TEST_F(cli_laplacian, FlatFacesAndExtremeScales) {
  const fs::path l = tmp("L.mtx"), m = tmp("M.mtx");
  const fs::path caps = tmp("caps.obj");
  write_file(caps, "v 0 0 0\nv 1 0 0\nv 0.5 1e-9 0\nv 0.5 -1e-9 0\nf 1 2 3\nf 2 1 4\n");
  const RunResult cc = run_delmesh({"check", "--json", caps.string()});
  ASSERT_EQ(cc.exit_code, 3) << cc.describe();
  RunResult r =
      run_delmesh({"laplacian", caps.string(), "-o", l.string(), "--mass", m.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["nonzeros"].get<std::size_t>(), 14u);
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(),
            parse_json(cc.out)["nld_interior_edges"].get<std::size_t>());
  EXPECT_NEAR(j["mass_total"].get<double>(), 1e-9, 1e-24);
  EXPECT_NEAR(market_entry(l, 1, 2), 2.5e8, 1e-6);

  const fs::path strip = tmp("strip.obj");
  std::string obj;
  for (int y = 0; y < 2; ++y)
    for (int i = 0; i < 5; ++i) obj += fmt::format("v {} {} 0\n", i, y * 1e-8);
  for (int i = 1; i < 5; ++i)
    obj += fmt::format("f {} {} {}\nf {} {} {}\n", i, i + 1, i + 6, i, i + 6, i + 5);
  write_file(strip, obj);
  ASSERT_EQ(run_delmesh({"check", strip.string()}).exit_code, 0);
  r = run_delmesh({"laplacian", strip.string(), "-o", l.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  j = parse_json(r.out);
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(), 0u);
  EXPECT_NEAR(j["mass_total"].get<double>(), 4e-8, 1e-22);
  EXPECT_NEAR(market_entry(l, 1, 2), -5e-9, 1e-23);

  // Sides of 1.8e308: L is right (one NLD side, as check says); the area is
  // no double, so the mass is refused with --mass and null without.
  const fs::path big = tmp("big.obj");
  write_file(big, "v -9e307 0 0\nv 9e307 0 0\nv 0 2.7e307 0\nv 0 -2.7e307 0\nf 1 2 3\nf 2 1 4\n");
  fs::remove(l);
  r = run_delmesh({"laplacian", big.string(), "-o", l.string(), "--mass", m.string(), "--force"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("beyond the double range"), std::string::npos) << r.describe();
  EXPECT_FALSE(fs::exists(l));
  r = run_delmesh({"laplacian", big.string(), "-o", l.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  j = parse_json(r.out);
  EXPECT_EQ(j["nonzeros"].get<std::size_t>(), 14u);
  EXPECT_EQ(j["negative_weights"].get<std::size_t>(), 1u);
  EXPECT_TRUE(j["mass_total"].is_null());
  EXPECT_NE(r.err.find("no mass_total"), std::string::npos) << r.describe();

  // A tetrahedron at 1e155 (areas 1e310) and at 1e-165 (1e-330).
  for (const char* s : {"1e155", "1e-165"}) {
    const fs::path tet = tmp("tet.obj");
    write_file(tet, fmt::format("v 0 0 0\nv {0} 0 0\nv 0 {0} 0\nv 0 0 {0}\n"
                                "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
                                s));
    fs::remove(l);
    fs::remove(m);
    r = run_delmesh({"laplacian", tet.string(), "-o", l.string(), "--mass", m.string()});
    EXPECT_EQ(r.exit_code, 2) << s << r.describe();
    EXPECT_FALSE(fs::exists(l)) << s;
    EXPECT_FALSE(fs::exists(m)) << s;
  }
}

}  // namespace
}  // namespace delmesh::cli_test
