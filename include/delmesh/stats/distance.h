#pragma once
/// \file
/// Geometric error between two triangle meshes as Metro measures it (Cignoni,
/// Rocchini, Scopigno, "Metro: measuring error on simplified surfaces", 1998):
/// sample one surface, find for each sample the exact closest point on the
/// other surface, and report the largest, mean and root-mean-square distance,
/// in both directions. The symmetric maximum is the Hausdorff distance of the
/// sampled surfaces.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/vec.h"

namespace delmesh {

/// How each surface is sampled. Usable with designated initializers, e.g.
/// `mesh_distance(pa, ta, pb, tb, {.samples = 100000, .seed = 7})`.
struct DistanceOptions {
  /// Face samples per sampled mesh (per direction). 0 = automatic:
  /// max(10 * faces, 100000), capped at 10^7. Face samples are area-uniform:
  /// stratified along the cumulative face area (sample i falls in the i-th of
  /// `samples` equal slices of the total area), so each face receives its
  /// share of samples up to one, at a random point of the face.
  std::size_t samples = 0;
  /// Seed of the sampling (own counter-based generator, splitmix64): the same
  /// inputs, options and seed give bit-identical reports (except `seconds`),
  /// whatever the number of threads.
  std::uint64_t seed = 1;
  /// Also sample every vertex used by a face (once per vertex index).
  bool vertices = true;
  /// Also sample the inside of every edge (once per pair of vertex indices),
  /// evenly, with the spacing of the face samples as Metro does: the linear
  /// density is the square root of the areal density of the face samples, so
  /// an edge of length L receives about L * sqrt(samples / area) points (the
  /// fractions carry over from edge to edge: floor(total edge length *
  /// density) points in all). The total is capped at max(samples, 10 *
  /// edges), which only needle-like meshes (long edges, tiny area) reach.
  bool edges = true;
  /// Called on the calling thread after each round of queries (2^17 samples,
  /// fewer at the end of a direction) with the samples measured so far and
  /// the total of both directions: for progress, or to stop the call by
  /// throwing (the exception leaves mesh_distance; the Python module stops
  /// at Ctrl-C so). It does not change the result. Default none.
  std::function<void(std::size_t done, std::size_t total)> on_progress = {};
};

/// Distances from the samples of one mesh to the surface of the other, in the
/// units of the coordinates.
struct OneSidedDistance {
  double max = 0.0;         ///< largest sample distance
  double mean = 0.0;        ///< mean over the samples (vertex, edge and face alike)
  double rms = 0.0;         ///< root mean square over the samples
  std::size_t samples = 0;  ///< vertex_samples + edge_samples + face_samples
  std::size_t vertex_samples = 0;
  std::size_t edge_samples = 0;
  std::size_t face_samples = 0;
};

/// Metro's report for a pair of meshes A and B.
struct DistanceReport {
  OneSidedDistance forward;   ///< samples of A to the surface of B
  OneSidedDistance backward;  ///< samples of B to the surface of A
  /// max(forward.max, backward.max): the (sampled) Hausdorff distance.
  double hausdorff = 0.0;
  /// Length of the diagonal of the bounding box of A's vertices used by faces.
  double bbox_diagonal = 0.0;
  /// hausdorff in % of bbox_diagonal (0 when the diagonal is 0).
  double hausdorff_pct = 0.0;
  /// Mean (root mean square) over all samples of both directions, absolute.
  double mean = 0.0;
  double rms = 0.0;
  /// mean and rms in % of bbox_diagonal (0 when the diagonal is 0).
  double mean_pct = 0.0;
  double rms_pct = 0.0;
  /// Wall-clock time of the whole computation (search trees and queries).
  double seconds = 0.0;
};

/// Metro distance between triangle meshes A and B given as index arrays (any
/// triangle set: manifoldness and orientation are not needed; unreferenced
/// vertices get no samples, but their coordinates must be finite too). Each
/// mesh is sampled as DistanceOptions says; each sample's closest point on the
/// other mesh is computed exactly (up to rounding) with an AABB tree, the
/// queries run in parallel (TBB).
/// Degenerate (zero-area) faces are allowed: they receive no face samples
/// unless the whole mesh has zero area, in which case every face gets the
/// same share and edges get no samples.
/// \throws InputError if a mesh has no position or no triangle, a triangle
///   index is out of range, or a coordinate is not finite (naming the mesh,
///   "A" or "B", and the element); or if the bounding-box diagonal or the
///   Hausdorff distance exceeds the double range (meshes spanning more than
///   about 1e308), which no length in the report could hold. Meshes at any
///   other scale are measured scaled by a power of two, so 1e300 or 1e-300
///   give the same percentages as at unit size.
DistanceReport mesh_distance(std::span<const Vec3> pos_a, std::span<const Triangle> tri_a,
                             std::span<const Vec3> pos_b, std::span<const Triangle> tri_b,
                             const DistanceOptions& options = {});

/// The same for two halfedge meshes with their positions (faces in face order).
/// \throws InputError as above, or if a mesh's position count is not its
///   vertex count (as validate_position_count(), naming mesh A or B).
DistanceReport mesh_distance(const HalfedgeMesh& mesh_a, const Positions& pos_a,
                             const HalfedgeMesh& mesh_b, const Positions& pos_b,
                             const DistanceOptions& options = {});

}  // namespace delmesh
