#pragma once
/// \file
/// Floating-point geometry on a HalfedgeMesh with positions: angles, areas,
/// normals, locally-Delaunay tests (through the exact predicates) and the
/// geometric split used by refinement.

#include "delmesh/core/attributes.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/geometry/vec.h"

namespace delmesh {

using Positions = VertexData<Vec3>;

/// Interior angle, in radians, at the corner where halfedge h enters tip(h)
/// ... precisely: the angle of face(h) at the vertex opposite h (h must not be
/// a boundary halfedge). Computed as atan2(|cross|, dot), never NaN.
double opposite_angle(const HalfedgeMesh& mesh, const Positions& pos, Halfedge h);

/// Sum of the angles opposite e minus pi for an interior edge; the angle
/// opposite e minus pi/2 for a boundary edge. Positive means NLD. Rounded:
/// use only as a priority, never to decide (Section 4.2.1).
double delaunay_excess(const HalfedgeMesh& mesh, const Positions& pos, Edge e);

/// Exact test: interior edge e is locally Delaunay (opposite angles sum to at
/// most pi, ties included), or boundary edge e subtends a non-obtuse angle
/// (Definition 4).
bool is_locally_delaunay(const HalfedgeMesh& mesh, const Positions& pos, Edge e);
/// Exact sign of the cotan weight of e: of cot(alpha) + cot(beta) for an
/// interior edge (delaunay_sign), of cot(alpha) for a boundary edge
/// (cot_sign). is_locally_delaunay(e) is `delaunay_edge_sign(e) != negative`.
Sign delaunay_edge_sign(const HalfedgeMesh& mesh, const Positions& pos, Edge e);

/// Area of the triangle (a, b, c), with no overflow or underflow in the
/// intermediates: +inf only when the area itself is beyond the double range
/// (sides over about 1e154), never NaN for finite points.
double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c);
/// Area of face f (triangle_area of its corners).
double face_area(const HalfedgeMesh& mesh, const Positions& pos, Face f);
/// Sum of all face areas (compensated; +inf if it exceeds the double range).
/// \throws InputError as validate_position_count.
double surface_area(const HalfedgeMesh& mesh, const Positions& pos);
/// Unit normal of face f (zero vector for a degenerate face), for any finite
/// coordinates.
Vec3 face_normal(const HalfedgeMesh& mesh, const Positions& pos, Face f);
/// Length of edge e.
double edge_length(const HalfedgeMesh& mesh, const Positions& pos, Edge e);

/// The input rule every command shares (make_delaunay in every mode, check,
/// idt, laplacian, voronoi, convert): one position per vertex, every
/// coordinate finite, and no face of zero area, i.e. no face with two corners
/// at one position or three corners on one line (decided exactly, by
/// `collinear`). A zero-area face has a straight or zero angle, whose
/// cotangent is infinite, so neither the Laplacian nor a Delaunay repair can
/// take it; a face a few ulps off a line is accepted. Messages number
/// vertices and faces from 0, in file order.
/// \throws InputError naming the first offending vertex or face.
void validate_input(const HalfedgeMesh& mesh, const Positions& pos);
/// The position part of validate_input (count and finiteness).
/// \throws InputError
void validate_positions(const HalfedgeMesh& mesh, const Positions& pos);
/// The count part of validate_positions: every public function that takes a
/// whole mesh and its positions checks this first (make_delaunay,
/// intrinsic_delaunay, edge_lengths, voronoi_diagram, surface_area, the stats).
/// \throws InputError "N positions for M vertices" unless
///      `pos.size() == mesh.num_vertices()`.
void validate_position_count(const HalfedgeMesh& mesh, const Positions& pos);
/// The face part of validate_input, for one face (positions validated).
/// \throws InputError
void validate_face(const HalfedgeMesh& mesh, const Positions& pos, Face f);

/// Splits e at `point` (HalfedgeMesh::split) and appends the point to `pos`.
/// \returns the halfedge pointing at the new vertex.
Halfedge split_edge(HalfedgeMesh& mesh, Positions& pos, Edge e, const Vec3& point);

/// Where the other diagonal [u, v] of the quad around interior edge e = [p, q]
/// crosses e once the two faces are unfolded into the plane (Figure 6), as the
/// parameter t in (0, 1) of p + t (q - p), p = tail(halfedge(e, 0)). For an NLD
/// edge the unfolded quad is convex, so t is strictly inside; if rounding
/// pushes it out, or a face is degenerate, 0.5 is returned.
double unfolded_crossing_parameter(const HalfedgeMesh& mesh, const Positions& pos, Edge e);

}  // namespace delmesh
