// delmesh check, convert and generate.

#include <cmath>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

// Suite names start with "cli" for ctest -R cli.
using cli_check = CliTest;
using cli_convert = CliTest;
using cli_generate = CliTest;

const std::vector<std::string> kCheckKeys = {
    "delaunay", "interior_edges", "boundary_edges", "nld_interior_edges", "obtuse_boundary_edges",
    "ties",     "max_excess_rad", "max_excess_deg", "worst_edge",         "vertices",
    "edges",    "faces"};

TEST_F(cli_check, NonDelaunayThenDelaunayAfterMake) {
  const fs::path planar = tmp("planar.obj");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", planar.string()}).exit_code, 0);

  const RunResult before = run_delmesh({"check", "--json", planar.string()});
  EXPECT_EQ(before.exit_code, 3) << before.describe();
  const nlohmann::json b = parse_json(before.out);
  for (const auto& key : kCheckKeys) EXPECT_TRUE(b.contains(key)) << "missing key " << key;
  EXPECT_EQ(b["delaunay"], false);
  EXPECT_GT(b["nld_interior_edges"].get<int>() + b["obtuse_boundary_edges"].get<int>(), 0);
  EXPECT_GT(b["max_excess_rad"].get<double>(), 0.0);
  EXPECT_NEAR(b["max_excess_deg"].get<double>(),
              b["max_excess_rad"].get<double>() * 180 / 3.14159265358979, 1e-9);
  ASSERT_TRUE(b["worst_edge"].is_array());
  EXPECT_EQ(b["worst_edge"].size(), 2u);
  EXPECT_LT(b["worst_edge"][0].get<int>(), b["vertices"].get<int>());

  const RunResult text = run_delmesh({"check", planar.string()});
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_TRUE(contains_ci(text.out, "NOT a Delaunay mesh")) << text.out;
  EXPECT_TRUE(contains_ci(text.out, "worst edge")) << text.out;

  const fs::path made = tmp("made.obj");
  const RunResult m = run_delmesh({"make", planar.string(), "-o", made.string(), "-q"});
  ASSERT_EQ(m.exit_code, 0) << m.describe();
  const RunResult after = run_delmesh({"check", "--json", made.string()});
  EXPECT_EQ(after.exit_code, 0) << after.describe();
  const nlohmann::json a = parse_json(after.out);
  for (const auto& key : kCheckKeys) EXPECT_TRUE(a.contains(key)) << "missing key " << key;
  EXPECT_EQ(a["delaunay"], true);
  EXPECT_TRUE(a["worst_edge"].is_null());
  EXPECT_EQ(a["max_excess_rad"], 0.0);
  EXPECT_EQ(run_delmesh({"check", made.string()}).exit_code, 0);
}

TEST_F(cli_check, UnreadableInputExits2) {
  EXPECT_EQ(run_delmesh({"check", tmp("missing.obj").string()}).exit_code, 2);
  write_file(tmp("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  const RunResult r = run_delmesh({"check", "--json", tmp("bad.obj").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(run_delmesh({"check"}).exit_code, 2);
}

TEST_F(cli_convert, RoundTripPreservesPositionsBitExactly) {
  std::vector<fs::path> sources;
  const fs::path generated = tmp("bumpy.obj");
  ASSERT_EQ(run_delmesh({"generate", "bumpy-torus", "-o", generated.string()}).exit_code, 0);
  sources.push_back(generated);
  if (const auto meshes = meshes_dir()) {
    for (const char* name :
         {"spot.obj", "cube_no_bottom.obj", "bob_small.ply", "nefertiti-peyre.off"}) {
      if (fs::exists(*meshes / name)) sources.push_back(*meshes / name);
    }
  }
  for (const auto& source : sources) {
    SCOPED_TRACE(source.string());
    const ReadResult original = read_mesh(source);
    fs::path current = source;
    for (const char* ext : {".ply", ".off", ".obj"}) {
      const fs::path next = tmp(std::string("step") + ext);
      const RunResult r = run_delmesh({"convert", current.string(), next.string()});
      ASSERT_EQ(r.exit_code, 0) << r.describe();
      current = next;
    }
    const ReadResult back = read_mesh(current);
    ASSERT_EQ(back.mesh.positions.size(), original.mesh.positions.size());
    EXPECT_TRUE(same_positions_prefix(original.mesh.positions, back.mesh.positions,
                                      original.mesh.positions.size()));
    EXPECT_EQ(back.mesh.triangles, original.mesh.triangles);
  }
}

TEST_F(cli_convert, RefusesToOverwriteItsInput) {
  const fs::path in = tmp("diamond.obj");
  write_file(in, nld_diamond_obj());
  const RunResult r = run_delmesh({"convert", in.string(), in.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_EQ(read_bytes(in), nld_diamond_obj());
  EXPECT_EQ(run_delmesh({"convert", in.string(), tmp("x.unknown").string()}).exit_code, 2);
  EXPECT_EQ(run_delmesh({"convert", tmp("none.obj").string(), tmp("x.obj").string()}).exit_code, 2);
  EXPECT_EQ(run_delmesh({"convert", in.string()}).exit_code, 2);
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{"diamond.obj"});
}

std::vector<std::string> listed_families() {
  const RunResult r = run_delmesh({"generate", "--list"});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start < r.out.size()) {
    const std::size_t end = r.out.find('\n', start);
    names.push_back(r.out.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return names;
}

TEST_F(cli_generate, ListsEveryFamily) {
  const std::vector<std::string> expected = {"torus-knot", "noisy-sphere",  "thin-slab",
                                             "cylinder",   "planar-random", "tetrahedron",
                                             "hemisphere", "bumpy-torus", "uv-sphere",
                                             "uv-torus",   "cube"};
  EXPECT_EQ(listed_families(), expected);
  const RunResult j = run_delmesh({"generate", "--list", "--json"});
  EXPECT_EQ(parse_json(j.out), nlohmann::json(expected));
}

TEST_F(cli_generate, EveryFamilyWritesAMeshThatConvertAccepts) {
  for (const auto& family : listed_families()) {
    SCOPED_TRACE(family);
    const fs::path out = tmp(family + ".ply");
    const RunResult g = run_delmesh({"generate", family, "-o", out.string()});
    ASSERT_EQ(g.exit_code, 0) << g.describe();
    const RunResult c = run_delmesh({"convert", out.string(), tmp(family + ".obj").string()});
    EXPECT_EQ(c.exit_code, 0) << c.describe();
  }
}

TEST_F(cli_generate, SameSeedSameBytes) {
  for (const char* family : {"planar-random", "noisy-sphere", "bumpy-torus"}) {
    SCOPED_TRACE(family);
    const auto run = [&](const char* seed, const char* name) {
      const fs::path out = tmp(name);
      const RunResult r = run_delmesh({"generate", family, "--seed", seed, "-o", out.string()});
      EXPECT_EQ(r.exit_code, 0) << r.describe();
      return read_bytes(out);
    };
    const std::string a = run("7", "a.obj");
    const std::string b = run("7", "b.obj");
    const std::string c = run("8", "c.obj");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c) << "the seed should matter for " << family;
  }
}

TEST_F(cli_generate, OptionsAreUsed) {
  const fs::path small = tmp("small.obj");
  const fs::path big = tmp("big.obj");
  ASSERT_EQ(
      run_delmesh({"generate", "torus-knot", "--faces", "500", "-o", small.string()}).exit_code, 0);
  ASSERT_EQ(
      run_delmesh({"generate", "torus-knot", "--faces", "5000", "-o", big.string()}).exit_code, 0);
  EXPECT_LT(read_mesh(small).mesh.triangles.size(), read_mesh(big).mesh.triangles.size());
}

// A warning that an option has no effect must be true: the mesh is then the
// family's default one, byte for byte; and an option a family reads must not
// be passed over in silence (the values differ from every family default).
TEST_F(cli_generate, WarnsExactlyForTheOptionsAFamilyIgnores) {
  const std::vector<std::vector<std::string>> options = {
      {"--resolution", "20"}, {"--resolution2", "5"}, {"--noise", "0.0123"}, {"--faces", "3000"}};
  for (const auto& family : listed_families()) {
    const fs::path base = tmp(family + ".obj");
    const RunResult d = run_delmesh({"generate", family, "-o", base.string()});
    ASSERT_EQ(d.exit_code, 0) << d.describe();
    EXPECT_FALSE(contains_ci(d.err, "no effect")) << d.describe();
    for (const auto& option : options) {
      SCOPED_TRACE(family + " " + option[0]);
      const fs::path out = tmp(family + "-opt.obj");
      const RunResult r =
          run_delmesh({"generate", family, option[0], option[1], "-o", out.string()});
      const bool textured = family == "uv-sphere" || family == "uv-torus" || family == "cube";
      if (textured && option[0] == "--faces") {  // a usage error: they have no target size
        EXPECT_EQ(r.exit_code, 2) << r.describe();
        continue;
      }
      ASSERT_EQ(r.exit_code, 0) << r.describe();
      const bool warned = contains_ci(r.err, option[0] + " has no effect");
      EXPECT_EQ(warned, read_bytes(out) == read_bytes(base)) << r.describe();
    }
  }
  const RunResult j =
      run_delmesh({"generate", "tetrahedron", "--json", "-o", tmp("t.obj").string()});
  EXPECT_EQ(j.exit_code, 0) << j.describe();
  EXPECT_TRUE(contains_ci(j.err, "--json has no effect without --list")) << j.describe();
}

// A value a family ignores is not checked either: warned about, then the
// family's default mesh (it was warned about, then refused with exit 2).
// Seeds run to 2^64 - 1, the type's range.
TEST_F(cli_generate, IgnoredValuesAreNotCheckedAndSeedsSpanUint64) {
  const fs::path base = tmp("pr.obj"), loud = tmp("pr-noise.obj");
  ASSERT_EQ(run_delmesh({"generate", "planar-random", "-o", base.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"generate", "planar-random", "--noise", "100", "-o", loud.string()});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "--noise has no effect")) << r.describe();
  EXPECT_EQ(read_bytes(loud), read_bytes(base));
  const fs::path a = tmp("a.obj"), b = tmp("b.obj");
  ASSERT_EQ(run_delmesh({"generate", "noisy-sphere", "--seed", "18446744073709551615", "-o",
                         a.string()})
                .exit_code,
            0);
  ASSERT_EQ(run_delmesh({"generate", "noisy-sphere", "--seed", "18446744073709551614", "-o",
                         b.string()})
                .exit_code,
            0);
  EXPECT_NE(read_bytes(a), read_bytes(b));
  const RunResult over = run_delmesh(
      {"generate", "noisy-sphere", "--seed", "18446744073709551616", "-o", tmp("c.obj").string()});
  EXPECT_EQ(over.exit_code, 2) << over.describe();
  EXPECT_FALSE(fs::exists(tmp("c.obj")));
}

// --faces is a target: one far from what the family can make gets a warning
// that names the count written, one it meets within a tenth gets none.
TEST_F(cli_generate, WarnsWhenTheFaceTargetIsOutOfReach) {
  for (const auto& family : listed_families()) {
    if (family == "tetrahedron") continue;  // ignores --faces (test above)
    // The textured families refuse --faces (test above).
    if (family == "uv-sphere" || family == "uv-torus" || family == "cube") continue;
    SCOPED_TRACE(family);
    const fs::path out = tmp(family + ".obj");
    const RunResult tiny = run_delmesh({"generate", family, "--faces", "1", "-o", out.string()});
    ASSERT_EQ(tiny.exit_code, 0) << tiny.describe();
    const std::size_t faces = read_mesh(out).mesh.triangles.size();
    ASSERT_GT(faces, 1u);
    EXPECT_TRUE(contains_ci(tiny.err, "nearest mesh has " + std::to_string(faces) + " faces"))
        << tiny.describe();
    const RunResult fine = run_delmesh({"generate", family, "--faces", "2000", "-o", out.string()});
    ASSERT_EQ(fine.exit_code, 0) << fine.describe();
    const auto got = static_cast<double>(read_mesh(out).mesh.triangles.size());
    EXPECT_EQ(contains_ci(fine.err, "nearest mesh"), std::abs(got - 2000) > 200) << fine.describe();
  }
  // --list writes nothing, and says so when given an output.
  const RunResult l = run_delmesh({"generate", "--list", "-o", tmp("l.obj").string()});
  EXPECT_EQ(l.exit_code, 0) << l.describe();
  EXPECT_TRUE(contains_ci(l.err, "writes nothing")) << l.describe();
  EXPECT_FALSE(fs::exists(tmp("l.obj")));
}

TEST_F(cli_generate, UnknownFamilyExits2) {
  const fs::path out = tmp("x.obj");
  const RunResult r = run_delmesh({"generate", "klein-bottle", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "klein-bottle")) << r.describe();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_delmesh({"generate", "torus-knot"}).exit_code, 2);        // no -o
  EXPECT_EQ(run_delmesh({"generate", "-o", out.string()}).exit_code, 2);  // no family
  EXPECT_EQ(run_delmesh({"generate", "torus-knot", "-o", tmp("x.txt").string()}).exit_code, 2);
  EXPECT_EQ(run_delmesh({"generate", "torus-knot", "--seed", "-1", "-o", out.string()}).exit_code,
            2);
  EXPECT_EQ(run_delmesh({"generate", "torus-knot", "--faces", "-1", "-o", out.string()}).exit_code,
            2);
  EXPECT_EQ(list_dir(tmp()), std::vector<std::string>{});
}

}  // namespace
}  // namespace delmesh::cli_test
