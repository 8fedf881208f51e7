// delmesh voronoi: the OBJ polylines parse and match the JSON counts, the
// fixed keys are present, the areas file is a JSON array summing to the area;
// a non-Delaunay input warns but is still written, and far from Delaunay the
// walks' budget keeps the output linear; bad input exits 2.

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/io/mesh_io.h"
#include "support/fixtures.h"

namespace delmesh::cli_test {
namespace {

using cli_voronoi = CliTest;

struct Polylines {
  std::size_t v = 0;
  std::size_t l = 0;
  std::size_t l_refs = 0;
  bool refs_ok = true;
};

Polylines parse_polylines(const std::string& text) {
  Polylines p;
  std::istringstream in(text);
  std::string line;
  std::vector<long> refs;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x = 0, y = 0, z = 0;
      if (!(ls >> x >> y >> z)) p.refs_ok = false;
      ++p.v;
    } else if (tag == "l") {
      ++p.l;
      long i = 0;
      std::size_t n = 0;
      while (ls >> i) {
        refs.push_back(i);
        ++n;
      }
      if (n < 2) p.refs_ok = false;
      p.l_refs += n;
    }
  }
  for (const long i : refs) {
    if (i < 1 || static_cast<std::size_t>(i) > p.v) p.refs_ok = false;
  }
  return p;
}

TEST_F(cli_voronoi, ObjMatchesJsonOnMakeOutput) {
  for (const char* family : {"noisy-sphere", "planar-random"}) {
    const fs::path in = tmp(std::string(family) + ".obj"),
                   dm = tmp(std::string(family) + "_dm.obj");
    ASSERT_EQ(run_delmesh({"generate", family, "-o", in.string()}).exit_code, 0);
    ASSERT_EQ(run_delmesh({"make", in.string(), "-o", dm.string(), "-q"}).exit_code, 0);
    const fs::path out = tmp("vor.obj"), areas = tmp("areas.json");
    const RunResult r = run_delmesh(
        {"voronoi", dm.string(), "-o", out.string(), "--areas", areas.string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_FALSE(contains_ci(r.err, "not a Delaunay")) << r.err;
    const nlohmann::json j = parse_json(r.out);
    for (const char* key : {"cell_area_sum", "surface_area", "min_cell_area", "voronoi_vertices",
                            "voronoi_edges", "polyline_points", "truncated_walks", "walk_steps"})
      ASSERT_NE(find_dotted(j, key), nullptr) << key;
    EXPECT_EQ(j["truncated_walks"], 0) << family;
    EXPECT_FALSE(contains_ci(r.err, "cut short")) << r.err;
    const Polylines p = parse_polylines(read_bytes(out));
    EXPECT_TRUE(p.refs_ok) << family;
    EXPECT_EQ(p.l, j["voronoi_edges"].get<std::size_t>()) << family;
    EXPECT_EQ(p.v, j["polyline_points"].get<std::size_t>()) << family;
    EXPECT_EQ(p.l_refs, p.v) << family;  // every point in exactly one polyline
    EXPECT_GT(j["min_cell_area"].get<double>(), 0.0) << family;
    const double area = j["surface_area"].get<double>();
    EXPECT_NEAR(j["cell_area_sum"].get<double>(), area, 1e-12 * area) << family;

    const nlohmann::json a = parse_json(read_bytes(areas));
    ASSERT_TRUE(a.is_array());
    double sum = 0.0;
    for (const auto& x : a) sum += x.get<double>();
    EXPECT_NEAR(sum, area, 1e-12 * area) << family;
    for (const std::string& name : list_dir(tmp()))
      EXPECT_FALSE(contains_ci(name, ".tmp-")) << "leftover temporary file " << name;
    fs::remove(out);
    fs::remove(areas);
  }
}

TEST_F(cli_voronoi, NonDelaunayInputWarnsButWrites) {
  const fs::path in = tmp("diamond.obj"), out = tmp("vor.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r = run_delmesh({"voronoi", in.string(), "-o", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "not a Delaunay mesh")) << r.err;
  const nlohmann::json j = parse_json(r.out);
  EXPECT_FALSE(j["is_delaunay"].get<bool>());
  EXPECT_EQ(parse_polylines(read_bytes(out)).l, j["voronoi_edges"].get<std::size_t>());
}

// The README's one rule for outputs: /dev/stdout and /dev/null (no
// extension to contradict) are written to; a mesh extension other than
// .obj is still refused (its readers would misread polylines).
TEST_F(cli_voronoi, DevicesAreOutputsAsForEveryCommand) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult out = run_delmesh({"voronoi", in.string(), "-o", "/dev/stdout"});
  ASSERT_EQ(out.exit_code, 0) << out.describe();
  EXPECT_NE(out.out.find("\nl "), std::string::npos) << out.out.substr(0, 400);
  EXPECT_EQ(run_delmesh({"voronoi", in.string(), "-o", "/dev/null"}).exit_code, 0);
  const RunResult ply = run_delmesh({"voronoi", in.string(), "-o", tmp("v.ply").string()});
  EXPECT_EQ(ply.exit_code, 2) << ply.describe();
  EXPECT_FALSE(fs::exists(tmp("v.ply")));
}

// A mesh far from Delaunay whose walks to circumcentres wind round and round
// (test::double_fan): the walks' budget keeps the output linear in the mesh,
// and a warning counts the walks it cut short. Unbudgeted, this 500-face mesh
// gave 198 000 points (400 a face), and its 4 000-face sibling 20 M in 19 s.
TEST_F(cli_voronoi, FarFromDelaunayTheWalksBudgetKeepsTheOutputLinear) {
  const fs::path in = tmp("double_fan.obj"), out = tmp("vor.obj");
  const IndexedMesh fan = test::double_fan(250);
  write_mesh(in, fan.positions, fan.triangles);
  const RunResult r = run_delmesh({"voronoi", in.string(), "-o", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "not a Delaunay mesh")) << r.err;
  EXPECT_TRUE(contains_ci(r.err, "walks to circumcentres were cut short")) << r.err;
  const nlohmann::json j = parse_json(r.out);
  const std::size_t faces = fan.triangles.size(), edges = 3 * faces / 2;
  EXPECT_EQ(j["voronoi_edges"].get<std::size_t>(), edges);
  EXPECT_GT(j["truncated_walks"].get<std::size_t>(), 0u);
  const std::size_t steps = j["walk_steps"].get<std::size_t>();
  EXPECT_LE(steps, 1024 + 4 * faces + 8 * edges);
  const std::size_t points = j["polyline_points"].get<std::size_t>();
  EXPECT_LE(points, 3 * edges + steps);
  const Polylines p = parse_polylines(read_bytes(out));
  EXPECT_TRUE(p.refs_ok);
  EXPECT_EQ(p.v, points);
  EXPECT_EQ(p.l, edges);
}

TEST_F(cli_voronoi, TextOutputAndBadInput) {
  const fs::path in = tmp("sphere.obj"), out = tmp("vor.obj");
  ASSERT_EQ(run_delmesh({"generate", "noisy-sphere", "-o", in.string()}).exit_code, 0);
  const RunResult ok = run_delmesh({"voronoi", in.string(), "-o", out.string()});
  ASSERT_EQ(ok.exit_code, 0) << ok.describe();
  EXPECT_TRUE(contains_ci(ok.out, "Voronoi vertices")) << ok.out;

  const fs::path missing = tmp("missing.obj"), out2 = tmp("vor2.obj");
  const RunResult bad = run_delmesh({"voronoi", missing.string(), "-o", out2.string()});
  EXPECT_EQ(bad.exit_code, 2) << bad.describe();
  EXPECT_FALSE(fs::exists(out2));
  const RunResult usage = run_delmesh({"voronoi", in.string()});
  EXPECT_EQ(usage.exit_code, 2) << usage.describe();
}

}  // namespace
}  // namespace delmesh::cli_test
