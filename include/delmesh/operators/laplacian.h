#pragma once
/// \file
/// The cotan Laplacian and the lumped (mixed Voronoi) mass matrix of a
/// triangle mesh: from positions for an extrinsic mesh (cotangents as dot /
/// |cross| of the side vectors, well conditioned on needles and caps), and
/// from edge lengths alone for an intrinsic triangulation, which may be a
/// Delta-complex (loops, several edges between two vertices).

#include <cstddef>
#include <functional>
#include <optional>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "delmesh/core/attributes.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"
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
/// This overload is for intrinsic triangulations (lengths are all there is);
/// for a mesh with positions use the overload below, which is accurate where
/// lengths are not. Contributions are accumulated per edge, never per vertex
/// pair: several edges between i and j add up, and a loop (i = j) contributes
/// nothing. The cotangent at the corner opposite side c of a triangle with
/// sides a, b, c is (a^2 + b^2 - c^2) / (4 area), the area by Kahan's stable
/// Heron formula. Both cancel on a face much thinner than long (a cap 1e-8
/// high on a unit side: cotangents about 5 % off), and a face whose lengths
/// give zero area (degenerate, or a cap under about 3e-9 whose rounded
/// lengths violate the triangle inequality) contributes nothing. Isolated
/// vertices get an empty row.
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

/// The cotan Laplacian of an extrinsic mesh (as above), from its positions,
/// what `delmesh laplacian` writes. Per face, the corners and then the side
/// vectors are scaled by powers of two (exact) so that nothing overflows or
/// underflows at coordinates near 1e308 or 1e-308; the cotangent of a corner
/// is dot / |cross| of its two sides, |cross| taken once per face from its
/// two shortest sides, so caps and needles keep their digits (no
/// cancellation of squared lengths). Cotangents do not depend on the unit, so
/// nothing is scaled back. Every face contributes; the weights' signs are
/// corrected by delaunay_edge_sign() (see `exact_sign` above), so
/// summarize().negative_weights is exactly the number of edges check_delaunay
/// (BoundaryMode::keep) calls not locally Delaunay (NLD interior edges plus
/// obtuse boundary edges; on a mesh with one edge per vertex pair).
/// \throws InputError unless `positions.size() == mesh.num_vertices()`; naming
///      the face, for a face of zero area (corners on one line, decided exactly,
///      validate_face()'s message) or one whose cross product rounds to 0 (off
///      a line by less than the rounding of its side vectors); naming the entry,
///      for an entry beyond the double range (a face flat to within an ulp or so).
/// \pre coordinates finite (validate_input()).
Eigen::SparseMatrix<double> cotan_laplacian(const HalfedgeMesh& mesh, const Positions& positions);

/// The lumped mass matrix, as its diagonal (one area per vertex): the mixed
/// Voronoi areas of Meyer, Desbrun, Schroeder and Barr, "Discrete
/// differential-geometry operators for triangulated 2-manifolds" (2003),
/// Section 3.3. A non-obtuse triangle gives each corner i its Voronoi region,
/// (|e_ij|^2 cot(opposite e_ij) + |e_ik|^2 cot(opposite e_ik)) / 8; an obtuse
/// triangle gives area/2 to the obtuse corner and area/4 to the other two. The
/// entries sum to the total (Heron) area; a corner repeated in a Delta-complex
/// face receives each of its shares.
/// This overload is for intrinsic triangulations; its obtuse test compares
/// squared lengths, which lose a cap's or a thin strip's angles (a strip 1e-8
/// wide gets half its area). An area outside the double range is inf or 0.
/// \pre as for cotan_laplacian().
Eigen::VectorXd lumped_mass(const HalfedgeMesh& mesh, const EdgeData<double>& lengths);

/// The lumped mass of an extrinsic mesh from its positions, with the faces
/// scaled and the cotangents computed as by cotan_laplacian(mesh, positions):
/// a corner is obtuse when the dot product of its sides is negative, a face's
/// area is |cross| / 2. The shares are scaled back to the input's units; the
/// entries sum to surface_area() up to rounding.
/// \throws InputError as cotan_laplacian(mesh, positions) for a face, and,
///      naming the vertex, when a vertex with a face gets a mass that is not a
///      positive double (its area is above about 1.8e308, or below about
///      5e-324 and rounds to 0).
/// \pre coordinates finite (validate_input()).
Eigen::VectorXd lumped_mass(const HalfedgeMesh& mesh, const Positions& positions);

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
