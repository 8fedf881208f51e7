// The array entry points against the HalfedgeMesh API: the same results bit
// for bit on generated meshes of every family, and the CLI's errors.

#include "delmesh/arrays.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "delmesh/operators/laplacian.h"
#include "delmesh/operators/voronoi.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

std::vector<double> flat_xyz(const IndexedMesh& m) {
  std::vector<double> xyz;
  for (const Vec3& p : m.positions) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  return xyz;
}

std::vector<std::uint32_t> flat_triangles(const std::vector<Triangle>& t) {
  std::vector<std::uint32_t> out;
  for (const Triangle& f : t) out.insert(out.end(), f.begin(), f.end());
  return out;
}

// Bitwise equality of doubles (so -0.0 vs 0.0 and NaN payloads count).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::vector<IndexedMesh> cases() {
  std::vector<IndexedMesh> out;
  for (const Family f : all_families()) out.push_back(generate(f, {.seed = 3}));
  return out;
}

TEST(Arrays, MakeDelaunayEqualsHalfedgeApiInEveryMode) {
  const std::vector<MakeDelaunayOptions> modes = {
      {}, {.feature_threshold = 0.5}, {.preserve_geometry = true, .record_provenance = true}};
  for (const IndexedMesh& in : cases()) {
    for (const MakeDelaunayOptions& opt : modes) {
      test::MeshWithPositions ref = test::build(in);
      const MakeDelaunayReport rr = make_delaunay(ref.mesh, ref.positions, opt);
      const MakeDelaunayArraysResult got =
          make_delaunay(flat_xyz(in), flat_triangles(in.triangles), opt);
      const IndexedMesh out{ref.positions.raw(), ref.mesh.triangles()};
      EXPECT_TRUE(same_bits(got.mesh.xyz, flat_xyz(out)));
      EXPECT_EQ(got.mesh.triangles, flat_triangles(out.triangles));
      EXPECT_EQ(got.report.status, rr.status);
      EXPECT_EQ(got.report.swaps, rr.swaps);
      EXPECT_EQ(got.report.vertices_added, rr.vertices_added);
      EXPECT_EQ(got.report.provenance.size(), rr.provenance.size());
      EXPECT_EQ(got.mesh.num_vertices(), rr.output.vertices);
      // The input vertices come first, unchanged.
      const std::vector<double> xyz_in = flat_xyz(in);
      EXPECT_EQ(std::memcmp(got.mesh.xyz.data(), xyz_in.data(), xyz_in.size() * sizeof(double)), 0);
    }
  }
}

TEST(Arrays, CheckIntrinsicAndOperatorsEqualHalfedgeApi) {
  for (const IndexedMesh& in : cases()) {
    const std::vector<double> xyz = flat_xyz(in);
    const std::vector<std::uint32_t> tri = flat_triangles(in.triangles);
    const test::MeshWithPositions ref = test::build(in);

    const CheckReport c = check_delaunay(xyz, tri);
    const CheckReport rc = check_delaunay(ref.mesh, ref.positions);
    EXPECT_EQ(c.nld_interior_edges, rc.nld_interior_edges);
    EXPECT_EQ(c.obtuse_boundary_edges, rc.obtuse_boundary_edges);
    EXPECT_EQ(c.is_delaunay, rc.is_delaunay);

    const IntrinsicArraysResult idt = intrinsic_delaunay(xyz, tri);
    const IntrinsicReport ri = intrinsic_delaunay(ref.mesh, ref.positions);
    EXPECT_EQ(idt.report.flips, ri.flips);
    const IntrinsicTriangulation& t = ri.triangulation;
    ASSERT_EQ(idt.triangles.size(), 3 * t.mesh.num_faces());
    for (std::uint32_t f = 0; f < t.mesh.num_faces(); ++f) {
      const auto v = t.mesh.face_vertices(Face(f));
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(idt.triangles[3 * f + i], v[i].idx());
        // The side opposite corner i joins corners i + 1 and i + 2.
        const Halfedge h = t.mesh.find_halfedge(v[(i + 1) % 3], v[(i + 2) % 3]);
        if (t.mesh.face(h) == Face(f)) {  // unambiguous only without multi-edges
          EXPECT_EQ(idt.lengths[3 * f + i], t.lengths[HalfedgeMesh::edge(h)]);
        }
      }
    }

    const Eigen::SparseMatrix<double, Eigen::RowMajor> rl =
        cotan_laplacian(ref.mesh, ref.positions);
    const CsrMatrix l = cotan_laplacian(xyz, tri);
    ASSERT_EQ(l.rows, static_cast<std::size_t>(rl.rows()));
    ASSERT_EQ(l.values.size(), static_cast<std::size_t>(rl.nonZeros()));
    for (std::size_t r = 0; r <= l.rows; ++r) EXPECT_EQ(l.row_starts[r], rl.outerIndexPtr()[r]);
    for (std::size_t k = 0; k < l.values.size(); ++k) {
      EXPECT_EQ(l.columns[k], rl.innerIndexPtr()[k]);
      EXPECT_EQ(std::memcmp(&l.values[k], &rl.valuePtr()[k], sizeof(double)), 0);
    }
    // Rows sum to zero (to rounding): a property, not a copy of the code.
    for (std::size_t r = 0; r < l.rows; ++r) {
      double sum = 0, scale = 0;
      for (auto k = l.row_starts[r]; k < l.row_starts[r + 1]; ++k) {
        sum += l.values[k];
        scale += std::abs(l.values[k]);
      }
      EXPECT_LE(std::abs(sum), 1e-12 * scale + 1e-300);
    }

    const Eigen::VectorXd rm = lumped_mass(ref.mesh, ref.positions);
    const std::vector<double> m = lumped_mass(xyz, tri);
    EXPECT_TRUE(same_bits(m, std::vector<double>(rm.data(), rm.data() + rm.size())));
    EXPECT_TRUE(same_bits(voronoi_areas(xyz, tri), voronoi_diagram(ref.mesh, ref.positions).cell_areas.raw()));
  }
}

TEST(Arrays, IntrinsicLaplacianHasNoNegativeWeight) {
  const IndexedMesh in = generate(Family::bumpy_torus);
  const CsrMatrix l = cotan_laplacian(flat_xyz(in), flat_triangles(in.triangles), {.intrinsic = true});
  const CsrMatrix e = cotan_laplacian(flat_xyz(in), flat_triangles(in.triangles));
  std::size_t negative_intrinsic = 0, negative_extrinsic = 0;
  for (std::size_t r = 0; r < l.rows; ++r) {
    for (auto k = l.row_starts[r]; k < l.row_starts[r + 1]; ++k)
      negative_intrinsic += l.columns[k] != static_cast<std::int64_t>(r) && l.values[k] > 0;
    for (auto k = e.row_starts[r]; k < e.row_starts[r + 1]; ++k)
      negative_extrinsic += e.columns[k] != static_cast<std::int64_t>(r) && e.values[k] > 0;
  }
  EXPECT_EQ(negative_intrinsic, 0u);
  EXPECT_GT(negative_extrinsic, 0u);  // the family is not Delaunay as generated
}

TEST(Arrays, DistanceOfAMeshToItselfIsZero) {
  const IndexedMesh in = generate(Family::noisy_sphere);
  const std::vector<double> xyz = flat_xyz(in);
  const std::vector<std::uint32_t> tri = flat_triangles(in.triangles);
  const DistanceReport d = mesh_distance(xyz, tri, xyz, tri, {.samples = 1000});
  EXPECT_LE(d.hausdorff, 1e-12 * d.bbox_diagonal);  // closest points to rounding
  EXPECT_GT(d.bbox_diagonal, 0.0);
  const DistanceReport r =
      mesh_distance(in.positions, in.triangles, in.positions, in.triangles, {.samples = 1000});
  EXPECT_EQ(d.hausdorff, r.hausdorff);
  EXPECT_EQ(d.mean, r.mean);
}

TEST(Arrays, BadInputThrowsTheCliMessages) {
  const IndexedMesh in = test::diamond(0.5);
  std::vector<double> xyz = flat_xyz(in);
  const std::vector<std::uint32_t> tri = flat_triangles(in.triangles);
  EXPECT_THROW(make_delaunay(std::span(xyz).first(5), tri), InputError);
  EXPECT_THROW(make_delaunay(xyz, std::span(tri).first(4)), InputError);
  std::vector<std::uint32_t> out_of_range = tri;
  out_of_range[2] = 9;
  try {
    (void)check_delaunay(xyz, out_of_range);
    ADD_FAILURE();
  } catch (const TopologyError& e) {
    EXPECT_STREQ(e.what(), "face 0 (0, 1, 9): vertex index 9 out of range (the mesh has 4 vertices)");
  }
  xyz[4] = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)make_delaunay(xyz, tri);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "vertex 1 (counting from 0) has a non-finite coordinate");
  }
  EXPECT_THROW((void)cotan_laplacian(xyz, tri), InputError);
  EXPECT_THROW((void)make_delaunay(std::span<const double>(), std::span<const std::uint32_t>()),
               TopologyError);
}

}  // namespace
}  // namespace delmesh
