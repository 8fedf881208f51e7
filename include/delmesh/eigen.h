#pragma once
/// \file
/// Eigen overloads of the entry points of delmesh/arrays.h: V (n x 3, any
/// real scalar, any storage order) and F (m x 3, any integer scalar), as
/// libigl passes them; results as Eigen::MatrixXd / Eigen::MatrixXi /
/// Eigen::SparseMatrix<double>. A row-major double V with rows 3 apart
/// (Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>, or a Map of
/// one) is read in place, as is a row-major int or unsigned F; anything else
/// is copied once into that layout (one Eigen assignment, no loop over
/// elements). Results equal those of the HalfedgeMesh functions bit for bit.

#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "delmesh/arrays.h"
#include "delmesh/core/errors.h"

namespace delmesh {

namespace eigen_detail {

using RowMajorV = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMajorF = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// True when a matrix's storage is already n x 3 row-major, rows 3 apart.
template <class D>
bool packed_rows(const Eigen::MatrixBase<D>& m) {
  if constexpr (bool(D::IsRowMajor) && (int(D::Flags) & Eigen::DirectAccessBit) != 0) {
    return m.cols() == 3 && m.innerStride() == 1 && (m.rows() <= 1 || m.outerStride() == 3);
  } else {
    return false;
  }
}

template <class D>
void check_columns(const Eigen::MatrixBase<D>& m, const char* name) {
  if (m.cols() != 3)
    throw InputError(std::string(name) + " has " + std::to_string(m.cols()) +
                     " columns; expected 3");
}

// V as flat xyz: in place when it can be, else a copy held in `copy`.
template <class D>
std::span<const double> xyz(const Eigen::MatrixBase<D>& v, RowMajorV& copy) {
  check_columns(v, "V");
  if constexpr (std::is_same_v<typename D::Scalar, double>) {
    if (packed_rows(v)) return {v.derived().data(), static_cast<std::size_t>(v.size())};
  }
  copy = v.template cast<double>();
  return {copy.data(), static_cast<std::size_t>(copy.size())};
}

// F as flat uint32 indices; negative entries are refused before the
// reinterpretation (from_triangles checks the upper bound).
template <class D>
std::span<const std::uint32_t> triangles(const Eigen::MatrixBase<D>& f, RowMajorF& copy) {
  using Scalar = typename D::Scalar;
  static_assert(std::is_integral_v<Scalar>, "F must have an integer scalar type");
  check_columns(f, "F");
  if constexpr (std::is_signed_v<Scalar>) {
    if (f.size() > 0 && f.minCoeff() < 0) throw InputError("F has a negative vertex index");
  }
  if constexpr (sizeof(Scalar) == sizeof(std::uint32_t)) {
    if (packed_rows(f))
      return {reinterpret_cast<const std::uint32_t*>(f.derived().data()),
              static_cast<std::size_t>(f.size())};
  } else {
    if (f.size() > 0 && static_cast<std::uint64_t>(f.maxCoeff()) > UINT32_MAX)
      throw InputError("F has a vertex index beyond 32 bits");
  }
  copy = f.template cast<std::uint32_t>();
  return {copy.data(), static_cast<std::size_t>(copy.size())};
}

inline Eigen::MatrixXd to_v(const std::vector<double>& xyz) {
  return Eigen::Map<const RowMajorV>(xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
}

inline Eigen::MatrixXi to_f(const std::vector<std::uint32_t>& t) {
  return Eigen::Map<const RowMajorF>(t.data(), static_cast<Eigen::Index>(t.size() / 3), 3)
      .cast<int>();
}

inline Eigen::SparseMatrix<double> to_sparse(const CsrMatrix& m) {
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, std::int64_t>> map(
      static_cast<Eigen::Index>(m.rows), static_cast<Eigen::Index>(m.cols),
      static_cast<Eigen::Index>(m.values.size()), m.row_starts.data(), m.columns.data(),
      m.values.data());
  return Eigen::SparseMatrix<double>(map);
}

}  // namespace eigen_detail

/// make_delaunay's output as Eigen matrices.
struct MakeDelaunayEigenResult {
  Eigen::MatrixXd V;  ///< input vertices first (same rows, exact), added ones after
  Eigen::MatrixXi F;
  MakeDelaunayReport report;
};

/// make_delaunay on Eigen matrices (see delmesh/arrays.h).
/// \throws InputError for a V or F without 3 columns or a negative index,
///   and as make_delaunay on arrays.
template <class DV, class DF>
MakeDelaunayEigenResult make_delaunay(const Eigen::MatrixBase<DV>& V,
                                      const Eigen::MatrixBase<DF>& F,
                                      const MakeDelaunayOptions& options = {}) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  MakeDelaunayArraysResult r = make_delaunay(eigen_detail::xyz(V, vc),
                                             eigen_detail::triangles(F, fc), options);
  return {eigen_detail::to_v(r.mesh.xyz), eigen_detail::to_f(r.mesh.triangles),
          std::move(r.report)};
}

/// check_delaunay on Eigen matrices.
template <class DV, class DF>
CheckReport check_delaunay(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F,
                           BoundaryMode boundary = BoundaryMode::split) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  return check_delaunay(eigen_detail::xyz(V, vc), eigen_detail::triangles(F, fc), boundary);
}

/// intrinsic_delaunay's output as Eigen matrices: faces (a Delta-complex) and
/// the length of the side opposite each corner (libigl's `l`).
struct IntrinsicEigenResult {
  Eigen::MatrixXi F;
  Eigen::MatrixXd lengths;
  IntrinsicReport report;
};

/// intrinsic_delaunay on Eigen matrices.
template <class DV, class DF>
IntrinsicEigenResult intrinsic_delaunay(const Eigen::MatrixBase<DV>& V,
                                        const Eigen::MatrixBase<DF>& F,
                                        const IntrinsicOptions& options = {}) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  IntrinsicArraysResult r =
      intrinsic_delaunay(eigen_detail::xyz(V, vc), eigen_detail::triangles(F, fc), options);
  return {eigen_detail::to_f(r.triangles), eigen_detail::to_v(r.lengths), std::move(r.report)};
}

/// The cotan Laplacian (cotan_laplacian on arrays) as a sparse matrix.
template <class DV, class DF>
Eigen::SparseMatrix<double> cotan_laplacian(const Eigen::MatrixBase<DV>& V,
                                            const Eigen::MatrixBase<DF>& F,
                                            const OperatorOptions& options = {}) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  return eigen_detail::to_sparse(
      cotan_laplacian(eigen_detail::xyz(V, vc), eigen_detail::triangles(F, fc), options));
}

/// The lumped mass matrix's diagonal (lumped_mass on arrays).
template <class DV, class DF>
Eigen::VectorXd lumped_mass(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F,
                            const OperatorOptions& options = {}) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  const std::vector<double> m =
      lumped_mass(eigen_detail::xyz(V, vc), eigen_detail::triangles(F, fc), options);
  return Eigen::Map<const Eigen::VectorXd>(m.data(), static_cast<Eigen::Index>(m.size()));
}

/// Voronoi cell areas (voronoi_areas on arrays).
template <class DV, class DF>
Eigen::VectorXd voronoi_areas(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F) {
  eigen_detail::RowMajorV vc;
  eigen_detail::RowMajorF fc;
  const std::vector<double> a =
      voronoi_areas(eigen_detail::xyz(V, vc), eigen_detail::triangles(F, fc));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

/// mesh_distance on Eigen matrices.
template <class DVA, class DFA, class DVB, class DFB>
DistanceReport mesh_distance(const Eigen::MatrixBase<DVA>& VA, const Eigen::MatrixBase<DFA>& FA,
                             const Eigen::MatrixBase<DVB>& VB, const Eigen::MatrixBase<DFB>& FB,
                             const DistanceOptions& options = {}) {
  eigen_detail::RowMajorV va, vb;
  eigen_detail::RowMajorF fa, fb;
  return mesh_distance(eigen_detail::xyz(VA, va), eigen_detail::triangles(FA, fa),
                       eigen_detail::xyz(VB, vb), eigen_detail::triangles(FB, fb), options);
}

}  // namespace delmesh
