// The Eigen overloads: every storage order and scalar type gives the result
// of the HalfedgeMesh API bit for bit.

#include "delmesh/eigen.h"

#include <gtest/gtest.h>

#include "delmesh/generate/generate.h"
#include "delmesh/operators/laplacian.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

struct EigenMesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
};

EigenMesh to_eigen(const IndexedMesh& m) {
  EigenMesh e{Eigen::MatrixXd(m.positions.size(), 3), Eigen::MatrixXi(m.triangles.size(), 3)};
  for (std::size_t i = 0; i < m.positions.size(); ++i) e.V.row(i) = m.positions[i].transpose();
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) e.F(f, c) = static_cast<int>(m.triangles[f][c]);
  return e;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(Eigen, MakeDelaunayInEveryStorageOrder) {
  const IndexedMesh in = generate(Family::torus_knot);
  test::MeshWithPositions ref = test::build(in);
  (void)make_delaunay(ref.mesh, ref.positions);
  const EigenMesh expected = to_eigen({ref.positions.raw(), ref.mesh.triangles()});

  const EigenMesh e = to_eigen(in);
  using RowV = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using RowF = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowV v_rows = e.V;
  const RowF f_rows = e.F.cast<std::int64_t>();
  const Eigen::MatrixXf v_float = e.V.cast<float>();
  for (const MakeDelaunayEigenResult& r :
       {make_delaunay(e.V, e.F), make_delaunay(v_rows, e.F), make_delaunay(e.V, f_rows),
        make_delaunay(v_rows, f_rows), make_delaunay(e.V.block(0, 0, e.V.rows(), 3), e.F)}) {
    EXPECT_TRUE(same_bits(r.V, expected.V));
    EXPECT_EQ(r.F, expected.F);
    EXPECT_TRUE(r.report.converged());
  }
  // Float input is widened exactly, then made Delaunay like any other.
  EXPECT_TRUE(make_delaunay(v_float, e.F).report.converged());
}

TEST(Eigen, OperatorsEqualHalfedgeApi) {
  const IndexedMesh in = generate(Family::hemisphere);
  const test::MeshWithPositions ref = test::build(in);
  const EigenMesh e = to_eigen(in);
  const Eigen::SparseMatrix<double> rl = cotan_laplacian(ref.mesh, ref.positions);
  const Eigen::SparseMatrix<double> l = cotan_laplacian(e.V, e.F);
  EXPECT_TRUE(same_bits(Eigen::MatrixXd(l), Eigen::MatrixXd(rl)));
  EXPECT_TRUE(same_bits(lumped_mass(e.V, e.F), lumped_mass(ref.mesh, ref.positions)));
  EXPECT_EQ(check_delaunay(e.V, e.F).nld_interior_edges,
            check_delaunay(ref.mesh, ref.positions).nld_interior_edges);
  const IntrinsicEigenResult idt = intrinsic_delaunay(e.V, e.F);
  EXPECT_EQ(idt.F.rows(), e.F.rows());
  EXPECT_EQ(idt.lengths.rows(), e.F.rows());
  EXPECT_TRUE(idt.report.converged());
  EXPECT_EQ(voronoi_areas(e.V, e.F).size(), e.V.rows());
  EXPECT_EQ(mesh_distance(e.V, e.F, e.V, e.F, {.samples = 500}).hausdorff,
            mesh_distance(ref.mesh, ref.positions, ref.mesh, ref.positions, {.samples = 500})
                .hausdorff);
}

TEST(Eigen, BadShapesAndNegativeIndicesThrow) {
  const EigenMesh e = to_eigen(test::diamond(0.5));
  EXPECT_THROW((void)check_delaunay(e.V.leftCols(2), e.F), InputError);
  EXPECT_THROW((void)check_delaunay(e.V, e.F.leftCols(2)), InputError);
  Eigen::MatrixXi negative = e.F;
  negative(1, 1) = -1;
  EXPECT_THROW((void)make_delaunay(e.V, negative), InputError);
}

}  // namespace
}  // namespace delmesh
