// make's growth bound (--max-vertices): automatic on a nearly flat mesh whose
// preserving run would need some 65 000 vertices, and as given on a
// tetrahedron with x multiplied by 1e150 and y by 1e-150 (which needs 11).

#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_test_util.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

class cli_termination : public CliTest {};

std::string wild_scale_tetrahedron_obj() {
  return "v 0 0 0\n"
         "v 1e150 0 0\n"
         "v 5e149 8.66e-151 0\n"
         "v 5e149 2.89e-151 0.816\n"
         "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
}

// planar-random with every z moved by a normal deviate of 1e-15: preserving
// the geometry, every face is its own region and every edge a crease, and
// the conforming triangulation needs some 65 000 vertices for 400 points
// (docs/design.md, "Nearly flat input"): the growth bound, 16 x 400 + 10 000,
// stops it.
TEST_F(cli_termination, NearlyFlatPreservingRunStopsAtTheGrowthBoundWithAMessage) {
  IndexedMesh m = generate(Family::planar_random, {.seed = 1, .resolution = 400});
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1e-15);
  for (Vec3& p : m.positions) p.z() += normal(rng);
  const fs::path in = tmp("flat.obj"), out = tmp("out.obj");
  (void)write_mesh(in, m.positions, m.triangles);
  const RunResult r =
      run_delmesh({"make", in.string(), "-o", out.string(), "--preserve-geometry", "--stats", "-"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  const std::size_t bound = 16 * m.positions.size() + 10'000;
  EXPECT_TRUE(contains_ci(
      r.err, fmt::format("stopped: the mesh grew to {} vertices, the --max-vertices bound", bound)))
      << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["status"], "max_vertices_reached");
  EXPECT_EQ(j["options"]["max_vertices"], 0);  // as given: automatic
  EXPECT_EQ(j["options"]["max_vertices_used"], bound);
  EXPECT_LE(j["output"]["vertices"].get<std::size_t>(), bound);
  // Far from the operation guard.
  EXPECT_LT(j["swaps"].get<std::size_t>() + j["refined"]["total"].get<std::size_t>(),
            j["options"]["max_operations_used"].get<std::size_t>() / 10);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(run_delmesh({"check", out.string()}).exit_code, 3);  // not Delaunay
}

TEST_F(cli_termination, MaxVerticesIsObeyedByMakeAndTable) {
  const fs::path in = tmp("wild.obj");
  write_file(in, wild_scale_tetrahedron_obj());
  const RunResult r = run_delmesh({"make", in.string(), "-o", tmp("o.obj").string(),
                                   "--max-vertices", "8", "--stats", "-", "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["options"]["max_vertices_used"], 8);
  EXPECT_LE(j["output"]["vertices"].get<std::size_t>(), 8u);
  EXPECT_GT(j["output"]["vertices"].get<std::size_t>(), 4u);
  const RunResult t =
      run_delmesh({"table", in.string(), "--max-vertices", "8", "--format", "json", "--quiet",
                   "--no-error"});  // the error of this mesh trips a CGAL precondition in Debug
  const nlohmann::json tj = parse_json(t.out);
  ASSERT_TRUE(tj.is_array() && tj.size() == 1) << t.describe();
  EXPECT_EQ(tj[0]["status"], "max_vertices_reached");
  EXPECT_LE(tj[0]["output"]["vertices"].get<std::size_t>(), 8u);
  const RunResult help = run_delmesh({"make", "--help"});
  EXPECT_TRUE(contains_ci(help.out, "--max-vertices")) << help.out;
}

}  // namespace
}  // namespace delmesh::cli_test
