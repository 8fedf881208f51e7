// The textured generators: valid meshes, deterministic, with the seams their
// UV layouts describe (counted from the layout, not from the code).

#include <gtest/gtest.h>

#include <cmath>

#include "delmesh/attributes/carry.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

void expect_valid(const TexturedMesh& t) {
  const test::MeshWithPositions m = test::build(t.mesh);
  EXPECT_EQ(test::validation_problems(m.mesh), "");
  EXPECT_NO_THROW(validate_input(m.mesh, m.positions));
  for (const VertexAttribute& a : t.attributes.vertex)
    EXPECT_EQ(a.values.size(), a.width() * t.mesh.positions.size()) << a.name;
  for (const CornerAttribute& a : t.attributes.corner) {
    EXPECT_EQ(a.corners.size(), t.mesh.triangles.size());
    for (const auto& c : a.corners)
      for (const std::uint32_t e : c) EXPECT_LT(e, a.entries());
    for (const double x : a.values) {  // the atlas is in the unit square
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  }
}

std::size_t seams(const TexturedMesh& t) {
  const test::MeshWithPositions m = test::build(t.mesh);
  return seam_edges(m.mesh, t.attributes).size();
}

TEST(Textured, SphereSeams) {
  const TexturedMesh t = generate_textured(TexturedFamily::uv_sphere, {.resolution = 7, .resolution2 = 10});
  expect_valid(t);
  EXPECT_EQ(test::topology(test::build(t.mesh).mesh).euler, 2);
  // The meridian between the 6 rings (5 edges) and every edge at a pole.
  EXPECT_EQ(seams(t), 5u + 2u * 10u);
}

TEST(Textured, TorusSeams) {
  const TexturedMesh t = generate_textured(TexturedFamily::uv_torus, {.resolution = 9, .resolution2 = 5});
  expect_valid(t);
  EXPECT_EQ(test::topology(test::build(t.mesh).mesh).euler, 0);
  EXPECT_EQ(seams(t), 9u + 5u);  // one circle each way
}

TEST(Textured, CubeSeamsAndPlanarSides) {
  const TexturedMesh t = generate_textured(TexturedFamily::cube, {.resolution = 3});
  expect_valid(t);
  EXPECT_EQ(seams(t), 12u * 3u);
  EXPECT_EQ(t.mesh.positions.size(), 6u * 9u + 2u);  // V = 6 n^2 + 2
  for (const Vec3& p : t.mesh.positions) EXPECT_EQ(p.cwiseAbs().maxCoeff(), 1.0);  // on a side
  EXPECT_EQ(t.attributes.face_material.size(), t.mesh.triangles.size());
}

TEST(Textured, Deterministic) {
  for (const TexturedFamily f : {TexturedFamily::uv_sphere, TexturedFamily::uv_torus, TexturedFamily::cube}) {
    const TexturedMesh a = generate_textured(f, {.seed = 3}), b = generate_textured(f, {.seed = 3});
    const TexturedMesh c = generate_textured(f, {.seed = 4});
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_EQ(a.attributes.corner[0].values, b.attributes.corner[0].values);
    EXPECT_NE(a.mesh.positions, c.mesh.positions);
  }
}

TEST(Textured, BadOptions) {
  EXPECT_THROW((void)generate_textured(TexturedFamily::uv_sphere, {.resolution = 2}), InputError);
  EXPECT_THROW((void)generate_textured(TexturedFamily::cube, {.noise = 0.7}), InputError);
  EXPECT_THROW((void)generate_textured(TexturedFamily::uv_torus, {.noise = std::nan("")}), InputError);
}

TEST(GenerateAttributes, BoxChartsNormalsColours) {
  const IndexedMesh m = generate(Family::noisy_sphere);
  const MeshAttributes a = generate_attributes(m);
  ASSERT_EQ(a.corner.size(), 1u);
  ASSERT_EQ(a.vertex.size(), 2u);
  // Six charts on a sphere: seams where they meet.
  EXPECT_GT(seam_edges(test::build(m).mesh, a).size(), 0u);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const double* n = a.vertex[0].values.data() + 3 * v;
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-12);
    // The sphere's normals point away from the centre.
    EXPECT_GT(n[0] * m.positions[v].x() + n[1] * m.positions[v].y() + n[2] * m.positions[v].z(), 0);
    for (int c = 0; c < 3; ++c) {
      const double x = a.vertex[1].values[3 * v + c];
      EXPECT_TRUE(x >= 0 && x <= 255 && x == std::round(x)) << x;
    }
  }
  const MeshAttributes none = generate_attributes(m, {.texcoords = false, .normals = false, .colors = false});
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace delmesh
