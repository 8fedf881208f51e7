#pragma once
/// \file
/// make_delaunay: Algorithm 1 of Dyer, Zhang and Moeller, "On Voronoi-Delaunay
/// duality and Delaunay meshes" (SPM 2007), Section 4.2: prioritized Delaunay
/// swaps, TetRefine of unswappable swap tets, boundary splits (Definition 4)
/// and optional feature preservation (Section 5).

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "delmesh/delaunay/surface_point.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/stats/angle_stats.h"

namespace delmesh {

/// What happens to boundary edges that subtend an obtuse angle.
enum class BoundaryMode {
  split,  ///< split obtuse ones (Section 4.2.5; split point: see make_delaunay); default
  keep,   ///< leave boundary edges alone; only interior edges are made LD
};

/// Where the swap mode (Algorithm 1) splits an obtuse boundary edge.
enum class BoundarySplit {
  /// Default: the middle of the interval of points that keep both new
  /// boundary edges and any neighbouring boundary edge non-obtuse (the
  /// bisector when no neighbour is on the boundary); see make_delaunay.
  interval,
  /// The paper's choice (Section 4.2.5): the foot of the angle bisector.
  bisector,
};

/// Where the geometry-preserving refinement splits a constraint edge (a crease
/// or boundary edge that is not locally Delaunay). docs/design.md gives the
/// termination argument for both.
enum class SplitRule {
  /// Ours (default): a point inside the lens of Figure 6 (both halves locally
  /// Delaunay against the current apexes) that minimizes a cost over the
  /// other sides of the two faces, region-interior sides included: one split
  /// per side it leaves not locally Delaunay, plus a look-ahead of what that
  /// side's own split would break; isosceles points and power-of-two shell
  /// points preferred on ties; near an input vertex only shell points. A
  /// split whose every candidate leaves a side not locally Delaunay waits
  /// until no flip and no other split is left (docs/design.md, "Split rules"
  /// and "Forced splits last").
  lens,
  /// Concentric shells only (Dyer, Zhang and Moeller, SGP 2007, after
  /// Ruppert and Shewchuk): a subedge of length l at an input vertex is split
  /// at the power-of-two distance from it in [l/(2 sqrt 2), l/sqrt 2] (log2 of
  /// l/2 rounded), any other subedge at its midpoint.
  shell,
};

/// Progress of one outer pass (or, done false, of one under way), passed to
/// MakeDelaunayOptions::on_pass.
struct PassProgress {
  int pass = 0;                 ///< 1-based pass number
  std::size_t swaps = 0;        ///< swaps in this pass
  std::size_t refinements = 0;  ///< split operations in this pass
  std::size_t vertices = 0;     ///< vertices after this pass
  /// Entries left in the swap queue, stale and repeated ones included (an
  /// upper bound on the NLD edges queued for the next pass).
  std::size_t remaining = 0;
  /// Surface area after this pass: the input area plus the area change of
  /// every swap so far (splits do not change the surface).
  double area = 0.0;
  double seconds = 0.0;         ///< wall time since the run started
  /// false for a report from inside a pass that runs long (at most one per
  /// MakeDelaunayOptions::progress_interval; `swaps` and `refinements` so
  /// far, `remaining` and `area` as of the caller's thread's last step), true
  /// for the report at the end of the pass.
  bool done = true;
};

/// Options; every field has a default, so `{.feature_threshold = 0.9}` works
/// (tests/readme compiles that form with -Wextra -Werror: a new field needs a
/// default member initializer). One struct for the three modes, in groups
/// below; a field outside its mode's group does nothing (the CLI warns about
/// those, app/common.cpp). Fields are never reordered: designated
/// initializers must follow declaration order.
struct MakeDelaunayOptions {
  /// \name Mode: Algorithm 1 (default), feature preservation, or geometry
  /// preservation
  ///@{
  /// Feature preservation (Section 5): an NLD edge whose two unit face normals
  /// have a dot product below this value is split on itself (by `split_rule`,
  /// as in preserve_geometry) instead of being swapped. A quad whose four
  /// vertices are exactly coplanar (exact orientation predicate) may always be
  /// swapped, so a value above 1 means: never swap unless planar. Any finite
  /// value runs the geometry-preserving machinery with surface-moving swaps
  /// allowed up to max_surface_swaps, so it terminates for every value
  /// (docs/design.md). Default -infinity: Algorithm 1, every swappable NLD
  /// edge is swapped.
  double feature_threshold = -std::numeric_limits<double>::infinity();
  /// Geometry-preserving mode: the output surface is exactly the input
  /// surface. Only edges whose four vertices are exactly coplanar (and not
  /// folded) are swapped; every other NLD edge, and every obtuse boundary edge,
  /// is split by `split_rule`. Always terminates (docs/design.md). Default off.
  bool preserve_geometry = false;
  ///@}

  /// \name Geometry-preserving refinement: preserve_geometry, or a feature
  /// threshold (prune and tolerance: preserve_geometry only)
  ///@{
  /// Split point rule of the geometry-preserving refinement (also used for
  /// feature edges when feature_threshold is set). Default SplitRule::lens.
  SplitRule split_rule = SplitRule::lens;
  /// With preserve_geometry and SplitRule::lens: after the refinement, remove
  /// every added vertex on a crease that is no longer needed, where the edge
  /// it split is locally Delaunay again without it and removing it leaves
  /// every edge locally Delaunay (exact tests; docs/design.md, "Pruning").
  /// Default true.
  bool prune = true;
  /// With preserve_geometry: how far the surface may move, as a fraction of
  /// the bounding-box diagonal of the vertices in use (as `delmesh distance`
  /// reports it). An NLD edge between two regions is then swapped instead of
  /// split where a bound on the Hausdorff distance of the new surface to the
  /// input, accumulated over the swaps before it and rounded up (exact
  /// point-triangle distances, docs/design.md "Tolerance"), stays at or below
  /// this; every other one is split. So the output's Hausdorff distance to
  /// the input is at most `tolerance` times the diagonal. Up to
  /// max_surface_swaps such swaps, so it terminates for every value. 0
  /// (default): the surface does not move. Must be finite and >= 0.
  double tolerance = 0.0;
  /// With a feature threshold or a tolerance: the number of swaps that move the surface
  /// (non-planar swaps) after which no more are allowed and the run finishes
  /// as in preserve_geometry, so that it terminates for every threshold.
  /// 0 (default) means 10 * (input edges) + 1000.
  std::size_t max_surface_swaps = 0;
  ///@}

  /// \name Boundary: every mode (boundary_split: Algorithm 1 only)
  ///@{
  /// Boundary handling (Definition 4). Default: split.
  BoundaryMode boundary = BoundaryMode::split;
  /// Split point of obtuse boundary edges in the swap mode. Default interval.
  BoundarySplit boundary_split = BoundarySplit::interval;
  ///@}

  /// \name Budgets: every mode
  ///@{
  /// Outer passes of Algorithm 1 before giving up. Default 100.
  int max_passes = 100;
  /// Bound on swaps plus splits, since refinement can cascade inside one pass.
  /// 0 (default) means 1'000'000 + 50 * (input edges). A 3- or 4-exposed
  /// repair (three splits) may overshoot the bound by two.
  std::size_t max_operations = 0;
  /// Growth bound: no split is made once the mesh has this many vertices
  /// (isolated ones included), and the run ends with
  /// MakeDelaunayStatus::max_vertices_reached. 0 (default) means
  /// 16 * (input vertices) + 10'000: four times the most any corpus mesh or
  /// generated family needs (docs/design.md, "Growth bound"). A split that
  /// would pass it is not made, so the output never has more vertices than
  /// this (or than the input, if that has more).
  std::size_t max_vertices = 0;
  ///@}

  /// \name Algorithm 1 only
  ///@{
  /// Swap mode: the first pass's swaps in parts where the input has at
  /// least 100 000 edges and its first scan finds at least 16 384 NLD edges.
  /// The vertices are cut by index into parts (one per 65 536 vertices, at
  /// least 8); each part has a queue, largest excess first, of the NLD edges
  /// whose four quad vertices are in it and have no neighbour in another
  /// part; the parts run side by side on the `threads`, and the rest follow
  /// in one queue (docs/design.md, "Parallel first pass"). The output does
  /// not depend on timing, on the machine or on `threads`; where the order of
  /// swaps matters (ties, curved surfaces) it can differ from that of a run
  /// with false, which does every swap in one queue. Default true.
  bool parallel_swaps = true;
  ///@}

  /// \name Progress: every mode
  ///@{
  /// Called after every pass, and about once a second inside a long pass
  /// (PassProgress::done false), on the calling thread (for progress
  /// display); may be empty.
  std::function<void(const PassProgress&)> on_pass = nullptr;
  /// Seconds between two reports inside a long pass (PassProgress::done
  /// false); they are looked for every 65 536 swaps, after each part
  /// of the first pass, and every 16 splits (every 64 steps of the
  /// geometry-preserving runner). Default 1.
  double progress_interval = 1.0;
  ///@}

  /// \name Threads and outputs: every mode
  ///@{
  /// The threads the run may use for its scans and its parallel first pass:
  /// 0 = as many as the calling thread's TBB arena has (all the process's
  /// CPUs unless the caller limited them), 1 = the calling thread only (no
  /// thread is started; TBB is not used), n = a TBB task arena of n threads
  /// (at most TBB's max_allowed_parallelism, by default the CPU count; a
  /// caller's tbb::global_control may raise it).
  /// The output is the same for every value, byte for byte. Default 1: a
  /// library call starts no thread it was not asked for. Must be >= 0
  /// (InputError).
  int threads = 1;
  /// Record where each added vertex lies on the input surface (or, where the
  /// surface moved, on the mesh when it was made) in
  /// MakeDelaunayReport::provenance. Costs a copy of the input's
  /// connectivity in the geometry-preserving modes and a point location per
  /// split inside a region; off, nothing (docs/design.md, "Provenance").
  /// Default false.
  bool record_provenance = false;
  ///@}

  /// \name Fixed edges: every mode
  ///@{
  /// Edges of the input mesh that are never swapped: texture, normal or
  /// material seams (seam_edges, delmesh/attributes/carry.h), or any edge
  /// the caller wants kept. Like a feature edge, each is split where it is
  /// not locally Delaunay (or, on the boundary, obtuse), so the output's
  /// edges along it are its pieces and the output is still a Delaunay mesh.
  /// Non-empty: the geometry-preserving refinement runs, with the mode's
  /// rules for every other edge (without preserve_geometry or a feature
  /// threshold, every other NLD edge may be swapped, as in Algorithm 1);
  /// MakeDelaunayReport::conforming is then true. The span must stay valid
  /// during the call; an edge out of range throws InputError. Default empty.
  std::span<const Edge> fixed_edges = {};
  ///@}

  /// \name Progress: every mode
  ///@{
  /// With on_pass: keep PassProgress::area up to date. The swap mode then
  /// computes four face areas per swap; false saves that (PassProgress::area
  /// is NaN in the swap mode's reports), for a caller that only wants the
  /// calls, e.g. to check for an interrupt (the Python module). Default true.
  bool progress_area = true;
  ///@}

  /// \name Statistics: every mode
  ///@{
  /// Fill MakeDelaunayReport::angles_before, angles_after, area_before and
  /// area_after (a pass over the faces before and after the run). Off, they
  /// are zero (AngleStats::corners 0), the first exact scan decides the
  /// edges only, and the final check that every edge is locally Delaunay
  /// re-tests exactly the edges whose faces the run changed: every other edge
  /// has the four vertices, and so the exact verdict, it had in the first scan
  /// (docs/design.md, "Verification"). The output is the same either way.
  /// The CLI asks for them when it prints or writes them. Default false.
  bool statistics = false;
  ///@}
};

/// How a run ended.
enum class MakeDelaunayStatus {
  converged,           ///< every edge is locally Delaunay (full exact scan)
  max_passes_reached,  ///< stopped after max_passes passes
  max_operations_reached,  ///< stopped after max_operations swaps and splits
  /// Stopped because the mesh reached MakeDelaunayOptions::max_vertices
  /// vertices (MakeDelaunayReport::max_vertices): the refinement was adding
  /// vertices without end or far beyond any expected need.
  max_vertices_reached,
  /// Stopped at an NLD edge whose split point double precision cannot
  /// hold: the rounded point is not finite, falls on an endpoint or would
  /// make a zero-area face, or (with the geometry-preserving rules) lands
  /// more than 1/1024 of the edge's length from where the rule put it; or,
  /// on coordinates the run scaled by a power of two (subnormal ones), split
  /// points rounded when scaled back and left an edge NLD in the output's
  /// own coordinates (the final exact check there finds it). The edge need
  /// not be short: a point near one end, or a nearly flat face beside the
  /// edge, is enough. `unsplittable` names it and `unsplittable_reason` says
  /// which; the mesh is valid but not Delaunay there.
  split_not_representable,
};

/// Why a run stopped with split_not_representable
/// (MakeDelaunayReport::unsplittable_reason).
enum class UnsplittableReason {
  none,            ///< the run did not stop so
  not_finite,      ///< the split point is not finite (its arithmetic overflowed)
  on_endpoint,     ///< the split point rounds onto an endpoint of the edge
  zero_area_face,  ///< it rounds onto the line through an endpoint and the apex of
                   ///< a face beside the edge: that face is (nearly) flat
  rule_rounded,    ///< geometry-preserving rules: it rounds more than 1/1024 of the
                   ///< edge's length from the rule's point, whose bounds then fail
  rounded_output,  ///< split points rounded when scaled back to the mesh's own
                   ///< (subnormal) coordinates and left this edge NLD
};

/// Counts of refinement operations by kind (Section 4.2.4, 4.2.5, 5).
struct RefinementCounts {
  /// 2-exposed NLD edges split at the crossing point, with the edges whose
  /// swap would make a face of zero area
  std::size_t exposed2 = 0;
  std::size_t exposed3 = 0;  ///< 3-exposed swap tets: three edges split at a valence-3 vertex
  std::size_t exposed4 = 0;  ///< 4-exposed (the mesh is one tetrahedron), treated as 3-exposed
  std::size_t boundary = 0;  ///< obtuse boundary edges split (Definition 4)
  std::size_t feature = 0;   ///< feature edges split instead of swapped
  [[nodiscard]] std::size_t total() const {
    return exposed2 + exposed3 + exposed4 + boundary + feature;
  }
};

/// How the geometry-preserving refinement chose its split points.
struct SplitPointCounts {
  std::size_t lens_shell = 0;  ///< lens rule: a power-of-two shell point of an input endpoint
  std::size_t lens_free = 0;   ///< lens rule: an isosceles point or a cell middle
  std::size_t shell = 0;       ///< shell rule: power-of-two distance from an input vertex
  std::size_t midpoint = 0;    ///< shell rule: midpoint of a subedge away from input vertices
  std::size_t crossing = 0;    ///< a planar edge that cannot be flipped, split where the diagonals cross
  [[nodiscard]] std::size_t total() const {
    return lens_shell + lens_free + shell + midpoint + crossing;
  }
};

/// Element counts of a mesh.
struct MeshCounts {
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t faces = 0;
  std::size_t isolated_vertices = 0;  ///< vertices no face uses (kept, untouched)
};

/// What make_delaunay did.
struct MakeDelaunayReport {
  MakeDelaunayStatus status = MakeDelaunayStatus::converged;
  MeshCounts input;
  MeshCounts output;
  std::size_t swaps = 0;  ///< Delaunay swaps performed (Section 4.2.2)
  /// Of `swaps`, those made in the parts of the first pass
  /// (MakeDelaunayOptions::parallel_swaps); 0 when that pass was not cut
  /// into parts. It does not depend on MakeDelaunayOptions::threads.
  std::size_t parallel_swaps = 0;
  int passes = 0;         ///< outer iterations of Algorithm 1 (#P in Table 1)
  /// The bound on swaps plus splits that applied: options.max_operations, or
  /// its default for this mesh.
  std::size_t max_operations = 0;
  /// The growth bound that applied: options.max_vertices, or its default for
  /// this mesh.
  std::size_t max_vertices = 0;
  RefinementCounts refined;
  /// True when the run used the geometry-preserving refinement: with
  /// preserve_geometry, or with a feature threshold (then `surface_swaps`
  /// swaps moved the surface first).
  bool conforming = false;
  SplitPointCounts split_points;  ///< of the geometry-preserving refinement
  std::size_t surface_swaps = 0;  ///< swaps whose four vertices were not coplanar
  /// With a feature threshold or a tolerance: max_surface_swaps was reached
  /// and the rest of the run preserved the geometry.
  bool surface_swaps_exhausted = false;
  /// With a tolerance: the bound on the output's Hausdorff distance to the
  /// input that the run accumulated, as a fraction of the bounding-box
  /// diagonal (at most options.tolerance; 0 when nothing moved).
  double surface_error_bound = 0.0;
  /// Output minus input vertices: those the splits made, less
  /// `vertices_removed`.
  std::size_t vertices_added = 0;
  /// Added vertices removed again by MakeDelaunayOptions::prune.
  std::size_t vertices_removed = 0;
  std::size_t nld_edges_before = 0;     ///< edges not LD in the input (exact)
  std::size_t nld_edges_remaining = 0;  ///< edges not LD in the output (exact final scan)
  /// With status split_not_representable: the endpoints of the edge that could
  /// not be split (invalid otherwise).
  std::array<Vertex, 2> unsplittable{};
  /// With status split_not_representable: why (none otherwise).
  UnsplittableReason unsplittable_reason = UnsplittableReason::none;
  AngleStats angles_before;
  AngleStats angles_after;
  double area_before = 0.0;
  double area_after = 0.0;
  double seconds_swap = 0.0;    ///< in swap phases
  double seconds_refine = 0.0;  ///< in refinement phases
  double seconds_verify = 0.0;  ///< final exact scan and statistics
  double seconds_total = 0.0;
  /// With MakeDelaunayOptions::record_provenance: one record per added
  /// vertex in the output (and per removed one that a later record refers
  /// to), in the order the vertices were made, so that every vertex a record
  /// refers to is an input vertex or comes earlier (SurfacePoint). In the
  /// geometry-preserving mode without surface-moving swaps every record names
  /// an input face or edge; Algorithm 1's TetRefine splits, and splits on
  /// edges a surface-moving swap made, name the edge of the mesh they split
  /// (SurfacePointOn::current_edge). Empty otherwise.
  std::vector<SurfacePoint> provenance;
  /// Scratch slots that `provenance` uses above output.vertices: removed
  /// vertices that later records refer to (only with pruning after
  /// surface-moving swaps, with a tolerance). Usually 0.
  std::size_t provenance_scratch = 0;
  [[nodiscard]] bool converged() const { return status == MakeDelaunayStatus::converged; }
};

/// Turns the mesh into a Delaunay mesh in place: on return (when converged)
/// every interior edge is locally Delaunay and, with BoundaryMode::split, every
/// boundary edge subtends a non-obtuse angle, all decided by exact predicates
/// (ties count as Delaunay). Input vertices keep their indices and exact
/// coordinates; new vertices are appended to `positions`. Topology (Euler
/// characteristic, components, boundary loops) is unchanged.
///
/// Algorithm 1: each pass (a) swaps NLD edges in a priority queue keyed by
/// angle sum minus pi, largest first, while the opposing edge does not exist
/// and the swap makes no face of zero area (decided exactly; it can on a
/// folded flat mesh, and such an edge is repaired as a 2-exposed one), so a
/// run never makes a zero-area face; (b) repairs the unswappable ones by
/// TetRefine (2-exposed: split at the
/// crossing point, Figure 6; 3- and 4-exposed: split the three edges of the
/// valence-three vertex at half its shortest edge, Figure 7), splits obtuse
/// boundary edges (Definition 4; where: see BoundarySplit, by default the
/// middle of the interval of points that keep both new boundary edges and any
/// neighbouring boundary edge non-obtuse). Passes repeat until no NLD edge
/// remains, then a full exact scan confirms the result. With preserve_geometry
/// or a finite feature_threshold the geometry-preserving refinement runs
/// instead (docs/design.md, "Preserving the geometry").
///
/// \pre `mesh` is valid (validate()).
/// \throws InputError, before the mesh is modified, if the input breaks
///      validate_input's rule (the same in every mode): a position count that
///      does not match, a non-finite coordinate, or a face of zero area (two
///      corners at one position or three on one line); or if
///      `options.tolerance` is negative, not finite, or positive without
///      preserve_geometry; or if the geometry-preserving refinement would
///      run (preserve_geometry, a finite feature_threshold, fixed_edges) on
///      coordinates that the scaling below cannot apply to.
/// Coordinates outside [2^-65, 2^64) in magnitude are scaled by a power of
/// two for the run and back after it (exact; docs/design.md, "Scale"), so
/// meshes near 1e200 or 1e-200 give the same result as at unit size. Only
/// a scaling exact for every coordinate is applied: beside coordinates that
/// it would push below the smallest double (e.g. 1e200 beside 1e-300), the
/// run stays unscaled, which Algorithm 1 handles and the refinement, whose
/// constructions would overflow, refuses.
/// Not converging is reported in `status`, never thrown.
MakeDelaunayReport make_delaunay(HalfedgeMesh& mesh, Positions& positions,
                                 const MakeDelaunayOptions& options = {});

/// Counts of a mesh (isolated vertices included in `vertices`).
MeshCounts mesh_counts(const HalfedgeMesh& mesh);

/// Name of a status, stable for JSON: "converged", "max_passes_reached",
/// "max_operations_reached", "max_vertices_reached", "split_not_representable".
const char* to_string(MakeDelaunayStatus status);
/// "none", "not_finite", "on_endpoint", "zero_area_face", "rule_rounded",
/// "rounded_output".
const char* to_string(UnsplittableReason reason);

}  // namespace delmesh
