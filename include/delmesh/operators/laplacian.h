#pragma once
/// \file
/// The cotan Laplacian and the lumped (mixed Voronoi) mass matrix of a
/// triangle mesh, computed from edge lengths alone, so that one code path
/// serves an extrinsic mesh (lengths from positions, see edge_lengths() in
/// intrinsic/intrinsic_delaunay.h) and an intrinsic triangulation, which may
/// be a Delta-complex (loops, several edges between two vertices).

#include <cstddef>
#include <functional>
#include <optional>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "delmesh/core/attributes.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {

/// The cotan Laplacian, num_vertices() x num_vertices(): for every edge e =
/// [i, j] with angles alpha and beta opposite it, L_ij -= (cot alpha + cot
/// beta) / 2 and L_ii = -sum_j L_ij. Boundary edges have one angle. It is
/// positive semi-definite and its rows sum to zero; an off-diagonal entry is
/// minus the edge weight w_ij = (cot alpha + cot beta) / 2, which is >= 0 for
/// every edge exactly when the mesh is (intrinsically) Delaunay (and boundary
/// angles are non-obtuse).
///
/// Contributions are accumulated per edge, never per vertex pair: several
/// edges between i and j add up, and a loop (i = j) contributes nothing. The
/// cotangent at the corner opposite side c of a triangle with sides a, b, c is
/// (a^2 + b^2 - c^2) / (4 area), the area by Kahan's stable Heron formula. A
/// face whose lengths give zero area (degenerate, or violating the triangle
/// inequality by rounding) contributes nothing. Isolated vertices get an empty
/// row.
///
/// Weights are rounded, so a tie (w = 0 exactly) or a near-tie can come out
/// about 1e-16 on the wrong side of 0. Given `exact_sign` (the exact sign of
/// w_e per edge, e.g. delaunay_edge_sign() on the positions, or nullopt where
/// none is known), a weight whose rounded sign disagrees is replaced: by 0 on
/// an edge whose exact sign is zero or positive (a locally Delaunay edge never
/// weighs below 0), by minus the smallest positive double on one whose exact
/// sign is negative. So the negative weights are exactly the edges the
/// predicate calls not Delaunay; the change is below the rounding error.
/// \pre `lengths.size() == mesh.num_edges()`, every length finite and >= 0.
Eigen::SparseMatrix<double> cotan_laplacian(
    const HalfedgeMesh& mesh, const EdgeData<double>& lengths,
    const std::function<std::optional<Sign>(Edge)>& exact_sign = {});

/// The lumped mass matrix, as its diagonal (one area per vertex): the mixed
/// Voronoi areas of Meyer, Desbrun, Schroeder and Barr, "Discrete
/// differential-geometry operators for triangulated 2-manifolds" (2003),
/// Section 3.3. A non-obtuse triangle gives each corner i its Voronoi region,
/// (|e_ij|^2 cot(opposite e_ij) + |e_ik|^2 cot(opposite e_ik)) / 8; an obtuse
/// triangle gives area/2 to the obtuse corner and area/4 to the other two. The
/// entries sum to the total (Heron) area; a corner repeated in a Delta-complex
/// face receives each of its shares.
/// \pre as for cotan_laplacian().
Eigen::VectorXd lumped_mass(const HalfedgeMesh& mesh, const EdgeData<double>& lengths);

/// Area of a triangle with side lengths a, b, c by Kahan's arrangement of
/// Heron's formula; 0 if the lengths violate the triangle inequality.
double triangle_area_from_lengths(double a, double b, double c);

/// Facts about a Laplacian, for reports.
struct LaplacianSummary {
  std::size_t rows = 0;      ///< number of rows
  std::size_t nonzeros = 0;  ///< stored entries
  /// Off-diagonal weights w_ij = -L_ij < 0, counted once per unordered pair
  /// i < j (read from the stored entries above the diagonal).
  std::size_t negative_weights = 0;
  /// Smallest w_ij over the stored entries above the diagonal; 0 if there is
  /// none.
  double min_weight = 0.0;
  /// Square and exactly equal to its transpose (bitwise values, NaN breaks it).
  bool symmetric = false;
};

/// Summarizes `laplacian` (any sparse matrix; typically from cotan_laplacian).
LaplacianSummary summarize(const Eigen::SparseMatrix<double>& laplacian);

}  // namespace delmesh
