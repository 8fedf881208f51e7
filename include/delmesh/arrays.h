#pragma once
/// \file
/// The library on plain arrays: positions as `xyz` (row-major, 3 doubles per
/// vertex) and faces as `triangles` (row-major, 3 vertex indices per face,
/// counting from 0), in and out. Each entry point builds the HalfedgeMesh and
/// Positions with one bulk copy, calls the function of the same name, and
/// returns arrays plus that function's report. What they compute, and every
/// option, is documented at the function they wrap. The Python module
/// (docs/python.md) and delmesh/eigen.h are built on these.
///
/// Input rule: as the CLI's commands (validate_input: finite coordinates, no
/// zero-area face; HalfedgeMesh::from_triangles: indices in range, a
/// manifold, consistently oriented mesh), except mesh_distance, which takes
/// any triangle set. Messages are the CLI's without its file name.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/stats/distance.h"

namespace delmesh {

/// A mesh as two flat row-major arrays.
struct MeshArrays {
  std::vector<double> xyz;               ///< 3 per vertex: x, y, z
  std::vector<std::uint32_t> triangles;  ///< 3 per face, counter-clockwise from outside
  [[nodiscard]] std::size_t num_vertices() const { return xyz.size() / 3; }
  [[nodiscard]] std::size_t num_faces() const { return triangles.size() / 3; }
};

/// A sparse matrix in compressed sparse row form (scipy.sparse.csr_matrix's
/// layout): row r's entries are columns[row_starts[r] .. row_starts[r + 1])
/// with `values`, columns ascending.
struct CsrMatrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<std::int64_t> row_starts;  ///< rows + 1 entries, the first 0
  std::vector<std::int64_t> columns;  ///< same index type as row_starts (Eigen maps)
  std::vector<double> values;
};

/// Positions from `xyz` (one bulk copy).
/// \throws InputError if xyz.size() is not a multiple of 3.
Positions positions_from_xyz(std::span<const double> xyz);

/// HalfedgeMesh::from_triangles on flat indices, read in place.
/// \throws InputError if triangles.size() is not a multiple of 3;
///   TopologyError as HalfedgeMesh::from_triangles.
HalfedgeMesh mesh_from_triangles(std::size_t num_vertices, std::span<const std::uint32_t> triangles);

/// The arrays of a mesh: positions in vertex order (one bulk copy), faces in
/// face order (face_vertices).
/// \throws InputError unless positions.size() == mesh.num_vertices().
MeshArrays to_arrays(const HalfedgeMesh& mesh, const Positions& positions);

/// make_delaunay's result on arrays: the output mesh (input vertices first,
/// with their indices and exact coordinates; added ones after) and the report.
struct MakeDelaunayArraysResult {
  MeshArrays mesh;
  MakeDelaunayReport report;
};

/// make_delaunay(HalfedgeMesh&, Positions&, options) on arrays.
/// \throws InputError, TopologyError as described in the file comment and
///   at make_delaunay.
MakeDelaunayArraysResult make_delaunay(std::span<const double> xyz,
                                       std::span<const std::uint32_t> triangles,
                                       const MakeDelaunayOptions& options = {});

/// check_delaunay on arrays.
CheckReport check_delaunay(std::span<const double> xyz, std::span<const std::uint32_t> triangles,
                           BoundaryMode boundary = BoundaryMode::split);

/// intrinsic_delaunay's result on arrays: the intrinsic triangulation's faces
/// (a Delta-complex: a face may repeat a vertex, two faces may share their
/// vertices) and, per face, the length of the side opposite each corner
/// (libigl's `l` convention: lengths[3f + i] is the side from corner i + 1 to
/// corner i + 2).
struct IntrinsicArraysResult {
  std::vector<std::uint32_t> triangles;
  std::vector<double> lengths;
  IntrinsicReport report;  ///< with the triangulation itself
};

/// intrinsic_delaunay on arrays.
IntrinsicArraysResult intrinsic_delaunay(std::span<const double> xyz,
                                         std::span<const std::uint32_t> triangles,
                                         const IntrinsicOptions& options = {});

/// Options of the operators on arrays.
struct OperatorOptions {
  /// Build the operator on the intrinsic Delaunay triangulation of the
  /// surface (`delmesh laplacian --intrinsic`) instead of on the mesh.
  /// Default false.
  bool intrinsic = false;
};

/// The cotan Laplacian (cotan_laplacian), as `delmesh laplacian` computes
/// it: weights whose rounded sign disagrees with the exact predicate are
/// corrected (see cotan_laplacian's `exact_sign`), so its negative
/// off-diagonal weights are exactly the edges that are not locally Delaunay.
/// Sign convention: L_ij = -w_ij off the diagonal, rows sum to zero
/// (positive semi-definite; docs/laplacian.md). Without `intrinsic`, from the
/// positions (cotan_laplacian(mesh, positions)).
/// \throws InputError as validate_input, and as cotan_laplacian(mesh,
///      positions) for an entry beyond the double range.
CsrMatrix cotan_laplacian(std::span<const double> xyz, std::span<const std::uint32_t> triangles,
                          const OperatorOptions& options = {});

/// The lumped mass matrix's diagonal (lumped_mass: mixed Voronoi areas), one
/// per vertex; without `intrinsic`, from the positions.
/// \throws InputError as validate_input, and (without `intrinsic`) for a mass
///      beyond the double range, as lumped_mass(mesh, positions).
std::vector<double> lumped_mass(std::span<const double> xyz,
                                std::span<const std::uint32_t> triangles,
                                const OperatorOptions& options = {});

/// Voronoi cell area of every vertex (voronoi_diagram's `cell_areas`, with
/// VoronoiOptions::areas_only: no walks), what `delmesh voronoi` reports.
/// \throws InputError when a cell area is beyond the double range
///      (VoronoiDiagram::areas_out_of_range), as `delmesh voronoi --areas`.
std::vector<double> voronoi_areas(std::span<const double> xyz,
                                  std::span<const std::uint32_t> triangles);

/// mesh_distance on arrays (any triangle sets; indices and coordinates
/// checked as mesh_distance does).
DistanceReport mesh_distance(std::span<const double> xyz_a, std::span<const std::uint32_t> triangles_a,
                             std::span<const double> xyz_b, std::span<const std::uint32_t> triangles_b,
                             const DistanceOptions& options = {});

}  // namespace delmesh
