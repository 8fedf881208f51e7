#pragma once
/// \file
/// Intrinsic Delaunay triangulations of piecewise flat surfaces (Section 3.1,
/// Definition 2): the surface of a mesh is kept as a metric (one length per
/// edge) and its triangulation is changed by intrinsic edge flips (Lawson's
/// algorithm) until every interior edge is intrinsically Delaunay. The result
/// is a Delta-complex: it may have loops, multi-edges and vertices of valence
/// 1 or 2; see check_proper() in intrinsic/proper.h (Section 3.3).

#include <cstddef>

#include "delmesh/core/attributes.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {

/// A triangulation of a piecewise flat surface: connectivity (possibly a
/// Delta-complex) plus the length of every edge. The lengths of each face
/// satisfy the triangle inequality.
///
/// When the surface is that of a mesh with positions (intrinsic_delaunay(mesh,
/// positions) fills this in), the triangulation also remembers the positions
/// and which of its edges are still edges of that mesh: straight segments
/// between two positions, whose exact squared length the positions give. The
/// stored length of such an edge is a rounded square root, so deciding a
/// cocircular tie from it would be a coin toss; intrinsic_delaunay_sign(tri, e)
/// decides an edge whose two triangles consist of input edges only from the
/// positions instead, exactly as the extrinsic predicate does (docs/design.md,
/// "The intrinsic side"). Both are empty for a triangulation known by its
/// lengths only: `IntrinsicTriangulation{mesh, lengths}`.
struct IntrinsicTriangulation {
  HalfedgeMesh mesh;
  EdgeData<double> lengths;  ///< length of every edge, in the units of the input positions
  /// Positions of the input mesh's vertices (same indices), or empty.
  Positions positions = {};
  /// Per edge, nonzero if it is an edge of the input mesh, never flipped (an
  /// edge that a flip creates is never an input edge, even if it joins two
  /// vertices that an input edge joined). Empty, or of size mesh.num_edges()
  /// with `positions.size() == mesh.num_vertices()`.
  EdgeData<char> is_input_edge = {};
};

/// Options of intrinsic_delaunay(); every field has a default.
struct IntrinsicOptions {
  /// Bound on the number of flips. 0 (default) means 1'000'000 + 100 * (edges).
  std::size_t max_flips = 0;
};

/// How intrinsic_delaunay() ended.
enum class IntrinsicStatus {
  converged,          ///< every interior edge is intrinsically Delaunay (exact)
  max_flips_reached,  ///< stopped after max_flips flips
  /// No flip is left to make, but the final exact check finds edges that are
  /// not Delaunay (nld_edges_remaining): unflippable ones, or edges a flip
  /// created whose rounded length puts them just past a tie with no Delaunay
  /// length within its rounding bound (see intrinsic_delaunay()). Only on
  /// near-degenerate input (e.g. two vertices an ulp apart).
  nld_edges_remain,
};

/// What intrinsic_delaunay() did.
struct IntrinsicReport {
  IntrinsicStatus status = IntrinsicStatus::converged;
  std::size_t flips = 0;  ///< intrinsic edge flips performed
  /// Interior edges not Delaunay at the end (exact final check); 0 when converged.
  std::size_t nld_edges_remaining = 0;
  /// Interior edges exactly at the limit (cot sum exactly zero) at the end:
  /// Delaunay, but the Delaunay triangulation is not unique there.
  std::size_t ties = 0;
  /// Times an NLD edge was left unflipped: a self-folded edge (both sides in
  /// one face), or a flip whose new length would not be finite and positive
  /// (degenerate input: coincident vertices), or whose two faces' rounded
  /// lengths admit no new side making triangles of both (needles). 0 for
  /// valid input in practice; such edges stay in nld_edges_remaining.
  std::size_t unflippable = 0;
  /// Wall time, in seconds, of the phases: set-up (copying the mesh and the
  /// positions, the edge lengths, the queue of all interior edges), the flip
  /// loop (which decides every edge it tests or creates, exactly), and the
  /// final check (the exact predicate on the edges still queued when
  /// max_flips stopped the loop, and the counts of NLD edges and ties); they
  /// partition the call, whose time seconds_total is their sum.
  double seconds_setup = 0.0;
  double seconds_flips = 0.0;
  double seconds_verify = 0.0;
  double seconds_total = 0.0;
  IntrinsicTriangulation triangulation;  ///< the result
  [[nodiscard]] bool converged() const { return status == IntrinsicStatus::converged; }
};

/// Edge lengths of a mesh with positions (rounded Euclidean distances).
/// \throws InputError unless `positions.size() == mesh.num_vertices()`
///      (validate_position_count()).
EdgeData<double> edge_lengths(const HalfedgeMesh& mesh, const Positions& positions);

/// Exact sign of cot(alpha) + cot(beta) for interior edge e, alpha and beta the
/// angles opposite e in its two triangles, computed from the stored lengths
/// alone: with x, y the squared lengths of the other two sides of a triangle
/// and z the squared length of e, cot = (x + y - z) / sqrt(4xy - (x + y - z)^2).
/// A floating-point filter with a forward error bound decides when it can,
/// exact rationals (GMP) otherwise, so the sign is that of the exact real
/// expression on the stored doubles. negative: e is not Delaunay; zero: a tie
/// (Delaunay). A degenerate triangle (4xy - (x + y - z)^2 <= 0) counts as an
/// angle 0 (+infinity) or pi (-infinity) by the sign of x + y - z; +inf - inf is
/// a tie. A non-finite length (degenerate input) gives zero. Boundary edges
/// always give positive (they are never flipped).
Sign intrinsic_delaunay_sign(const HalfedgeMesh& mesh, const EdgeData<double>& lengths, Edge e);

/// Exact sign of cot(alpha) + cot(beta) for edge e of `tri`, with respect to
/// the true metric: if the two triangles of e consist of input edges only
/// (tri.is_input_edge), the sign of the extrinsic predicate delaunay_sign() on
/// tri.positions, the same answer as is_locally_delaunay() on the input mesh,
/// ties included; otherwise intrinsic_delaunay_sign(tri.mesh, tri.lengths, e).
/// This is the predicate intrinsic_delaunay() flips by.
Sign intrinsic_delaunay_sign(const IntrinsicTriangulation& tri, Edge e);

/// The intrinsic Delaunay triangulation of the surface of (mesh, positions):
/// copies the connectivity and the positions, takes the edge lengths from the
/// positions, marks every edge as an input edge, then performs Lawson flips
/// (HalfedgeMesh::flip_unchecked) from a queue until every interior edge is
/// Delaunay by intrinsic_delaunay_sign(tri, e) (ties are Delaunay, not
/// flipped). Boundary edges stay fixed. The length of a new edge is computed by
/// unfolding its two triangles into the plane (rounded), then kept within the
/// lengths for which both new faces are triangles (on needles the unfolding
/// cancels and can land outside them); should it leave the new edge NLD (a
/// quad within rounding of cocircular), it is lowered to the largest length
/// within its rounding bound at which the new edge is Delaunay (as it is at
/// the exact length). The decisions are
/// exact: from the positions while both triangles of an edge are input
/// triangles, so a Delaunay mesh (is_locally_delaunay() on every interior
/// edge, exact ties included) needs no flip; on the stored lengths once a
/// flipped edge is involved. The metric, hence the total area, does not
/// change. Vertices keep their indices, edges and faces their count.
///
///     |     c               c     |
///     |    / \             /|\    |
///     |   a---b    ->     a | b   |      length(c, d) from the unfolded quad
///     |    \ /             \|/    |
///     |     d               d     |
///
/// \pre `mesh` is valid, with no degenerate face.
/// \throws InputError unless `positions.size() == mesh.num_vertices()`
///      (validate_position_count()).
/// Not converging within max_flips is reported in `status`, never thrown.
IntrinsicReport intrinsic_delaunay(const HalfedgeMesh& mesh, const Positions& positions,
                                   const IntrinsicOptions& options = {});

/// Same, starting from an existing intrinsic triangulation (copied, with its
/// positions and input-edge marks if it has them: a run stopped by max_flips
/// resumes with the same decisions).
/// \throws InputError if the sizes disagree: lengths not one per edge,
///      positions neither empty nor one per vertex, input-edge marks neither
///      empty nor one per edge, or marks without positions.
IntrinsicReport intrinsic_delaunay(const IntrinsicTriangulation& input,
                                   const IntrinsicOptions& options = {});

/// Area of face f by Heron's formula on its three stored lengths (0 if they
/// violate the triangle inequality by rounding).
double intrinsic_face_area(const IntrinsicTriangulation& tri, Face f);
/// Sum of intrinsic_face_area() over all faces.
double intrinsic_surface_area(const IntrinsicTriangulation& tri);

/// Name of a status, stable for JSON: "converged", "max_flips_reached",
/// "nld_edges_remain".
const char* to_string(IntrinsicStatus status);

}  // namespace delmesh
