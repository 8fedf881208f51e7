// delmesh make carries a file's attributes: corner UVs (with their seams),
// vertex normals and colours survive every mode with input vertices' values
// bit-exact, the statistics name them, --drop-attributes drops them with a
// warning, and the output is still Delaunay.

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::cli_test {
namespace {

using cli_attributes = CliTest;

const VertexAttribute* vertex_attribute(const MeshAttributes& a, const std::string& name) {
  for (const VertexAttribute& v : a.vertex)
    if (v.name == name) return &v;
  return nullptr;
}
const CornerAttribute* corner_attribute(const MeshAttributes& a, const std::string& name) {
  for (const CornerAttribute& c : a.corner)
    if (c.name == name) return &c;
  return nullptr;
}

// Per input vertex: the set of values its corners carry in `a`.
std::vector<std::set<std::vector<double>>> corner_values(const IndexedMesh& m,
                                                         const CornerAttribute& c,
                                                         std::size_t vertices) {
  std::vector<std::set<std::vector<double>>> out(vertices);
  const std::size_t w = c.width();
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = m.triangles[f][k];
      if (v >= vertices) continue;
      const std::size_t j = c.corners[f][k];
      out[v].insert(
          std::vector<double>(c.values.begin() + static_cast<std::ptrdiff_t>(j * w),
                              c.values.begin() + static_cast<std::ptrdiff_t>((j + 1) * w)));
    }
  return out;
}

// The output against the input file as read (OBJ stores colours as floats).
void expect_carried(const fs::path& in_path, const fs::path& out_path, MeshFormat format) {
  const ReadResult in = read_mesh(in_path);
  const ReadResult out = read_mesh(out_path);
  const std::size_t n = in.mesh.positions.size();
  ASSERT_GE(out.mesh.positions.size(), n);
  ASSERT_NE(corner_attribute(in.attributes, "texcoord"), nullptr);
  // Every corner of an input vertex carries one of the input's values there
  // (bit for bit), and it keeps every value it had: no seam was dropped.
  for (const CornerAttribute& c : in.attributes.corner) {
    const CornerAttribute* d = corner_attribute(out.attributes, c.name);
    ASSERT_NE(d, nullptr) << "the output lost corner " << c.name;
    ASSERT_EQ(d->corners.size(), out.mesh.triangles.size());
    const auto before = corner_values(in.mesh, c, n);
    const auto after = corner_values(out.mesh, *d, n);
    for (std::size_t v = 0; v < n; ++v) EXPECT_EQ(after[v], before[v]) << c.name << " " << v;
  }
  EXPECT_FALSE(in.attributes.vertex.empty());
  for (const VertexAttribute& a : in.attributes.vertex) {
    const VertexAttribute* b = vertex_attribute(out.attributes, a.name);
    ASSERT_NE(b, nullptr) << a.name;
    ASSERT_EQ(b->values.size(), out.mesh.positions.size() * a.width());
    EXPECT_TRUE(std::equal(a.values.begin(), a.values.end(), b->values.begin())) << a.name;
    EXPECT_EQ(b->type, a.type) << a.name;
  }
  (void)format;
}

TEST_F(cli_attributes, MakeCarriesUVsNormalsAndColoursInEveryMode) {
  for (const TexturedFamily family : {TexturedFamily::uv_torus, TexturedFamily::cube}) {
    const TexturedMesh in = generate_textured(family, {.seed = 4});
    for (const MeshFormat format : {MeshFormat::obj, MeshFormat::ply}) {
      const std::string ext = format == MeshFormat::obj ? ".obj" : ".ply";
      const fs::path input = tmp(std::string("in") + ext);
      WriteOptions w;
      w.attributes = &in.attributes;
      (void)write_mesh(input, in.mesh.positions, in.mesh.triangles, w);
      for (const std::vector<std::string>& mode :
           {std::vector<std::string>{}, {"--preserve-geometry"}, {"--feature-threshold", "0.9"}}) {
        SCOPED_TRACE(std::string(to_string(family)) + ext + " " + (mode.empty() ? "" : mode[0]));
        const fs::path output = tmp(std::string("out") + ext);
        std::vector<std::string> args{"make", input.string(), "-o", output.string(),
                                      "-q",   "--stats",      "-"};
        args.insert(args.end(), mode.begin(), mode.end());
        const RunResult r = run_delmesh(args);
        ASSERT_EQ(r.exit_code, 0) << r.describe();
        const nlohmann::json j = parse_json(r.out);
        EXPECT_TRUE(j.at("attributes").at("carried").get<bool>());
        EXPECT_GT(j.at("attributes").at("seam_edges").get<std::size_t>(), 0u);
        const auto names = j.at("attributes").at("input").get<std::vector<std::string>>();
        EXPECT_NE(std::find(names.begin(), names.end(), "corner texcoord"), names.end());
        expect_carried(input, output, format);
        EXPECT_EQ(run_delmesh({"check", output.string()}).exit_code, 0) << "not Delaunay";
      }
    }
  }
}

TEST_F(cli_attributes, DropAttributesWritesNoneAndSaysSo) {
  const TexturedMesh in = generate_textured(TexturedFamily::uv_sphere, {.seed = 2});
  const fs::path input = tmp("in.obj");
  WriteOptions w;
  w.attributes = &in.attributes;
  (void)write_mesh(input, in.mesh.positions, in.mesh.triangles, w);
  const fs::path output = tmp("out.obj");
  const RunResult r = run_delmesh(
      {"make", input.string(), "-o", output.string(), "-q", "--drop-attributes", "--stats", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "drop-attributes")) << r.err;
  EXPECT_FALSE(parse_json(r.out).at("attributes").at("carried").get<bool>());
  const ReadResult out = read_mesh(output);
  EXPECT_TRUE(out.attributes.vertex.empty());
  EXPECT_TRUE(out.attributes.corner.empty());
  // Without seams to keep, the default swap mode is Algorithm 1 again: the
  // same mesh as a file that never had attributes.
  const fs::path bare = tmp("bare.obj");
  (void)write_mesh(bare, in.mesh.positions, in.mesh.triangles);
  const fs::path bare_out = tmp("bare_out.obj");
  ASSERT_EQ(run_delmesh({"make", bare.string(), "-o", bare_out.string(), "-q"}).exit_code, 0);
  EXPECT_EQ(read_bytes(output), read_bytes(bare_out));
}

// From a review: table ran without the attributes, so its row for a
// textured file (1002 swaps, 0 vertices added) was not make's (550, 613).
// It now runs as make does, and with --drop-attributes as make does then.
TEST_F(cli_attributes, TableRowsAreMakesWithAndWithoutAttributes) {
  const TexturedMesh in = generate_textured(TexturedFamily::uv_torus, {.seed = 4});
  const fs::path input = tmp("in.obj");
  WriteOptions w;
  w.attributes = &in.attributes;
  (void)write_mesh(input, in.mesh.positions, in.mesh.triangles, w);
  for (const bool drop : {false, true}) {
    SCOPED_TRACE(drop ? "--drop-attributes" : "attributes kept");
    std::vector<std::string> make{"make", input.string(), "-o", tmp("out.obj").string(),
                                  "-q",   "--stats",      "-",  "--force"};
    std::vector<std::string> table{"table", input.string(), "--format", "json", "--no-error", "-q"};
    if (drop) {
      make.emplace_back("--drop-attributes");
      table.emplace_back("--drop-attributes");
    }
    const RunResult m = run_delmesh(make), t = run_delmesh(table);
    ASSERT_EQ(m.exit_code, 0) << m.describe();
    ASSERT_EQ(t.exit_code, 0) << t.describe();
    const nlohmann::json mj = parse_json(m.out), tj = parse_json(t.out);
    ASSERT_EQ(tj.size(), 1u);
    EXPECT_EQ(tj[0]["swaps"], mj["swaps"]);
    EXPECT_EQ(tj[0]["vertices_added"], mj["vertices_added"]);
    EXPECT_EQ(tj[0]["output"], mj["output"]);
    EXPECT_EQ(tj[0]["refined"], mj["refined"]);
  }
}

TEST_F(cli_attributes, RealTexturedObjKeepsItsSeams) {
  const auto dir = meshes_dir();
  if (!dir || !fs::exists(*dir / "spot.obj")) GTEST_SKIP() << "../shared/meshes/spot.obj absent";
  const fs::path output = tmp("spot.obj");
  const RunResult r = run_delmesh(
      {"make", (*dir / "spot.obj").string(), "-o", output.string(), "-q", "--stats", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const ReadResult in = read_mesh(*dir / "spot.obj");
  const ReadResult out = read_mesh(output);
  const CornerAttribute* a = corner_attribute(in.attributes, "texcoord");
  const CornerAttribute* b = corner_attribute(out.attributes, "texcoord");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const std::size_t n = in.mesh.positions.size();
  EXPECT_EQ(corner_values(out.mesh, *b, n), corner_values(in.mesh, *a, n));
  // The input's table entries come first and unchanged.
  ASSERT_GE(b->values.size(), a->values.size());
  EXPECT_TRUE(std::equal(a->values.begin(), a->values.end(), b->values.begin()));
  EXPECT_EQ(run_delmesh({"check", output.string()}).exit_code, 0);
}

TEST_F(cli_attributes, GenerateWritesTexturedFamiliesAndAttributes) {
  const RunResult list = run_delmesh({"generate", "--list", "--json"});
  ASSERT_EQ(list.exit_code, 0);
  const auto names = parse_json(list.out).get<std::vector<std::string>>();
  for (const char* n : {"uv-sphere", "uv-torus", "cube", "torus-knot"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  for (const char* family : {"uv-sphere", "uv-torus", "cube"}) {
    const fs::path out = tmp(std::string(family) + ".obj");
    ASSERT_EQ(run_delmesh({"generate", family, "-o", out.string()}).exit_code, 0) << family;
    const ReadResult r = read_mesh(out);
    EXPECT_NE(corner_attribute(r.attributes, "texcoord"), nullptr) << family;
    EXPECT_NE(vertex_attribute(r.attributes, "color"), nullptr) << family;
  }
  const fs::path ply = tmp("knot.ply");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "--attributes", "-o", ply.string()}).exit_code,
            0);
  const ReadResult r = read_mesh(ply);
  EXPECT_NE(vertex_attribute(r.attributes, "normal"), nullptr);
  EXPECT_NE(vertex_attribute(r.attributes, "color"), nullptr);
  EXPECT_NE(corner_attribute(r.attributes, "texcoord"), nullptr);
  // Without --attributes: the same file as before attributes existed (none).
  const fs::path bare = tmp("bare.ply");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", bare.string()}).exit_code, 0);
  EXPECT_TRUE(read_mesh(bare).attributes.empty());
  // A textured family has its own attributes: --attributes changes nothing
  // and says so.
  const fs::path c1 = tmp("c1.obj"), c2 = tmp("c2.obj");
  ASSERT_EQ(run_delmesh({"generate", "cube", "-o", c1.string()}).exit_code, 0);
  const RunResult flagged = run_delmesh({"generate", "cube", "--attributes", "-o", c2.string()});
  ASSERT_EQ(flagged.exit_code, 0);
  EXPECT_TRUE(contains_ci(flagged.err, "--attributes has no effect")) << flagged.err;
  EXPECT_EQ(read_bytes(c1), read_bytes(c2));
  const RunResult bad =
      run_delmesh({"generate", "cube", "--faces", "100", "-o", tmp("c.obj").string()});
  EXPECT_EQ(bad.exit_code, 2) << bad.describe();
  EXPECT_FALSE(fs::exists(tmp("c.obj")));
}

}  // namespace
}  // namespace delmesh::cli_test
