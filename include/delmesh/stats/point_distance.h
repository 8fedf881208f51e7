#pragma once
/// \file
/// Distances from given points to a triangle surface, e.g. from the faces of
/// make_delaunay's output to its input (the report's "distance to the input"
/// colouring, app/cmd_report.cpp).

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "delmesh/core/indexed_mesh.h"
#include "delmesh/geometry/vec.h"

namespace delmesh {

/// A query without a hint vertex (see distances_to_surface).
inline constexpr std::uint32_t kNoHint = 0xffffffffu;

/// Distances to one triangle surface, `tri` over `pos`, for several sets of
/// points: the box tree over the triangles is built once (in parallel on
/// the caller's TBB arena). The surface's arrays must outlive the object.
/// Triangles with collinear corners (exact predicate) are skipped.
/// \throws InputError if `tri` has no triangle with three non-collinear
///   corners, or an index is out of range.
class SurfaceDistance {
 public:
  /// When the box tree is built: in the constructor, or later (by
  /// build_tree(), or by the first call that searches through it).
  enum class Tree { now, later };

  explicit SurfaceDistance(std::span<const Vec3> pos, std::span<const Triangle> tri,
                           Tree tree = Tree::now);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  /// Builds the box tree, unless it is built. Gives up, with no tree, once
  /// `*stop` is true: a caller that builds it on another thread, ahead of
  /// the queries, sets it when scans() says they will not need the tree.
  void build_tree(const std::atomic<bool>* stop = nullptr);
  /// Whether the box tree is built.
  [[nodiscard]] bool has_tree() const;

  /// Whether operator() measures these points in one pass over the
  /// triangles instead of searching the tree: for few points (at most one
  /// per 16 triangles), every one with a hint (a vertex on a triangle with
  /// three non-collinear corners). Each point is then measured to every
  /// triangle whose box is closer than its start (see distances_to_surface);
  /// the pass costs less than building the tree. Where the starts reach so
  /// far (points far from their hints) that the pass would measure more than
  /// 16 pairs of a point and a triangle per triangle, plus 64 per point, it
  /// gives up and the tree is built and searched after all. Thread-safe.
  [[nodiscard]] bool scans(std::size_t points, std::span<const std::uint32_t> hints) const;

  /// As distances_to_surface(points, pos, tri, hints). Not to be called
  /// from two threads at once (it runs its queries in parallel itself), nor
  /// while build_tree() runs.
  std::vector<double> operator()(std::span<const Vec3> points,
                                 std::span<const std::uint32_t> hints = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// For each of `points`, the distance to the closest point of the triangles
/// `tri` over `pos` (exact closest points up to rounding: every triangle whose
/// box is closer than the best so far is measured, or for few hinted points,
/// than the start: SurfaceDistance::scans(); a point on a side or in
/// the plane of a triangle, by the exact predicates, is at 0 exactly). The
/// queries run in parallel with TBB; the result does not depend on the
/// thread count. Coordinates beyond 2^-64 and 2^64 (subnormal ones too) are
/// scaled by a power of two inside, so that the squares neither underflow nor
/// overflow; a point beyond 2^200 of that frame, so far that they would, gets
/// its distance to any point of the surface (within 2^65), the same to double
/// precision, and a point with a NaN (an infinite) coordinate gets NaN (+inf).
/// Triangles with collinear corners are skipped: a point's distance is then
/// measured to the other triangles.
/// \param hints empty, or one vertex index into `pos` per query, a vertex
///   near it: each search then starts from the closest of the vertex and
///   the triangles around it, so that the tree looks into few boxes. The
///   distances are the same up to rounding; only the time changes. kNoHint,
///   or a vertex on no triangle with three non-collinear corners, starts
///   from any corner.
/// \returns one distance per point, in the units of the coordinates.
/// \throws InputError if `tri` has no triangle with three non-collinear
///   corners while `points` is not empty, or an index (of a triangle or a
///   hint) is out of range, or `hints` is neither empty nor of the size of
///   `points`.
std::vector<double> distances_to_surface(std::span<const Vec3> points, std::span<const Vec3> pos,
                                         std::span<const Triangle> tri,
                                         std::span<const std::uint32_t> hints = {});

}  // namespace delmesh
