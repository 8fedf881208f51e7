#pragma once
/// \file
/// Exact geometric predicates on double-precision input. Each one evaluates a
/// floating-point filter with a rigorous forward error bound and falls back to
/// exact rational arithmetic (GMP) only when the filter cannot decide, so the
/// answer is the sign of the exact real expression on the given doubles.
/// See docs/design.md, "Exact predicates".

#include <array>
#include <cstdint>
#include <span>

#include "delmesh/geometry/vec.h"

namespace delmesh {

/// -1, 0 or +1.
enum class Sign : int { negative = -1, zero = 0, positive = 1 };

/// Sign of cot(angle at u in triangle (p, q, u)) + cot(angle at v in triangle
/// (p, q, v)). The edge [p, q] of a mesh, with opposite vertices u and v, is
/// locally Delaunay (Lemma 2: opposite angles sum to at most pi) exactly when
/// this is not negative. zero is a tie (angle sum exactly pi).
/// A degenerate triangle contributes +infinity (angle 0 at its apex) or
/// -infinity (straight angle); +inf - inf counts as a tie.
Sign delaunay_sign(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v);

/// Sign of cot(angle at u in triangle (p, q, u)), i.e. of dot(p - u, q - u):
/// negative when the angle at u is obtuse. A boundary edge [p, q] with
/// opposite vertex u is Delaunay (Definition 4) exactly when this is not
/// negative.
Sign cot_sign(const Vec3& p, const Vec3& q, const Vec3& u);

/// Orientation of d relative to the plane through a, b, c: the sign of
/// det[b - a, c - a, d - a]. zero means the four points are coplanar.
Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// True if the exact cross product (b - a) x (c - a) is zero: a, b, c are
/// collinear (or coincide).
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);

/// Orientation of the plane points a, b, c: the sign of
/// (bx - ax)(cy - ay) - (by - ay)(cx - ax); positive when they turn
/// counter-clockwise, zero when collinear. For polygons projected on a
/// coordinate plane (repair's ear clipping).
Sign orient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// Sign of the signed volume of the triangles (each a, b, c indexing
/// `positions`): of the sum over them of det[a, b, c], six times the volume a
/// closed, consistently oriented surface encloses (positive: its normals
/// point outward). Exact; the fallback sums in rationals.
/// \pre every index is in range.
Sign volume_sign(std::span<const Vec3> positions,
                 std::span<const std::array<std::uint32_t, 3>> triangles);

/// Sign of cot(alpha) + cot(beta) from side lengths alone: alpha is the angle
/// opposite the side of length e in the triangle with sides (e, a, b), beta the
/// one opposite e in (e, c, d), as for an edge of an intrinsic triangulation
/// whose two triangles are laid out on either side of it. With x, y the
/// squared lengths of the other two sides and z = e^2, cot = (x + y - z) /
/// sqrt(4xy - (x + y - z)^2); the sign is that of the exact real expression on
/// the given doubles (negative: not Delaunay; zero: a tie). A degenerate
/// triangle (4xy - (x + y - z)^2 <= 0) counts as an angle 0 (+infinity) or pi
/// (-infinity) by the sign of x + y - z; +inf - inf is a tie. A non-finite
/// length gives zero.
Sign delaunay_sign_from_lengths(double e, double a, double b, double c, double d);

/// Sign of n0 . n1, the dot product of the (unnormalized) normals of the faces
/// (p, q, u) and (q, p, v) that share the edge [p, q]: negative when the two
/// faces meet at a dihedral angle below 90 degrees (a fold), zero at exactly
/// 90 degrees or when a face is degenerate (zero normal).
Sign normals_dot_sign(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v);

/// The squared distance from d to the plane through a, b, c (not collinear):
/// det[b - a, c - a, d - a]^2 / |(b - a) x (c - a)|^2, with the normal taken at
/// the corner of the largest angle. In floating point while that angle is
/// below about 170 degrees (an error of some 50 ulps of |d - a| on the
/// distance); for a cap, whose largest angle is near 180 degrees and whose
/// normal no corner gives in floating point, the exact rational rounded.
/// Not a predicate but the one value here computed with the same fallback.
double squared_distance_to_plane(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Counters of how often the filters had to fall back to exact arithmetic
/// (process-wide, thread-local). For benchmarks and tests.
struct PredicateCounters {
  unsigned long long filtered = 0;
  unsigned long long exact = 0;
};
PredicateCounters& predicate_counters();

}  // namespace delmesh
