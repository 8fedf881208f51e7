#pragma once
/// \file
/// Attributes through a make_delaunay run: seams (edges where corner
/// attributes or materials differ on the two sides) kept as fixed edges, and
/// the output's attributes interpolated from the input's where each added
/// vertex lies (MakeDelaunayReport::provenance).

#include <cstddef>
#include <string>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/mesh_attributes.h"
#include "delmesh/delaunay/make_delaunay.h"

namespace delmesh {

/// The interior edges of `mesh` where a corner attribute's table entries on
/// the two sides differ in value (exact comparison, per endpoint), or where
/// the two faces have different materials. In edge order.
/// \pre `mesh` is the one the attributes belong to: face f is triangle f of
///   the file (HalfedgeMesh::from_triangles), so that corner i of face f is
///   face_vertices(f)[i].
/// \throws InputError if an attribute's size does not match the mesh.
std::vector<Edge> seam_edges(const HalfedgeMesh& mesh, const MeshAttributes& attributes);

/// What carry_attributes changed beyond interpolation.
struct CarryReport {
  std::size_t renormalised = 0;  ///< interpolated normals scaled back to unit length
  std::size_t clamped = 0;       ///< interpolated colour channels clamped to their range
  std::vector<std::string> warnings;
};

/// The attributes of `output`, the mesh a make_delaunay run made from
/// `input` with MakeDelaunayOptions::record_provenance (and the attributes'
/// seam_edges as fixed_edges). Input vertices keep their values and corner
/// table entries bit for bit; an added vertex gets, per corner and on the
/// right side of every seam, the interpolation of the input's values where it
/// lies; normals are renormalised, colours clamped. Materials follow the
/// faces.
/// \pre `input` is the mesh before the run (a copy), `attributes` its
///   attributes, `output` the mesh after it and `report` its report.
/// \throws InputError if sizes do not match, if the report has no
///   provenance while the output has added vertices, or if a seam was not
///   kept (a run without the seams as fixed edges).
MeshAttributes carry_attributes(const HalfedgeMesh& input, const MeshAttributes& attributes,
                                const HalfedgeMesh& output, const MakeDelaunayReport& report,
                                CarryReport* carry_report = nullptr);

/// make_delaunay with attributes: finds the seams, runs with them as fixed
/// edges and record_provenance on (both added to `options`; the caller's
/// fixed_edges are kept), and replaces `attributes` by the output's
/// (carry_attributes). With preserve_geometry it also fixes the texture
/// kinks: edges between coplanar faces across which a texture-coordinate
/// attribute is not affine (relative tolerance 1e-12), where a planar flip
/// would change the interpolated texture; so in that mode the output's
/// interpolated UVs equal the input's at every surface point (docs/design.md,
/// "Attributes through a run"). With empty attributes this is
/// make_delaunay(mesh, positions, options).
/// \throws InputError, before the mesh is modified, if the attributes' sizes
///   do not match the mesh, or as make_delaunay.
MakeDelaunayReport make_delaunay(HalfedgeMesh& mesh, Positions& positions,
                                 MeshAttributes& attributes,
                                 const MakeDelaunayOptions& options = {},
                                 CarryReport* carry_report = nullptr);

}  // namespace delmesh
