#pragma once
// Internal: how far a swap moves the surface, for make --tolerance.

#include "delmesh/geometry/vec.h"

namespace delmesh::detail {

/// An upper bound, in the points' units, on the Hausdorff distance between
/// the two faces of a quad before and after its diagonal is swapped: the
/// faces (a, b, c) and (b, a, d) against (a, c, d) and (b, c, d), the four
/// faces of the tetrahedron abcd.
///
/// Why it bounds: let n = (b - a) x (d - c). The tetrahedron lies in the slab
/// between the two planes with normal n through ab and through cd, whose
/// width is w = |(c - a) . n| / |n|. Seen along n, when the segments ab and cd
/// cross (or touch), the faces at ab are one side of the tetrahedron's
/// outline and the faces at cd the other, so the line along n through a point
/// of either pair meets the other pair within the slab: both one-sided
/// distances are at most w. When they do not cross, the swap would fold the
/// surface over itself and the bound is +infinity.
///
/// Decided exactly: the crossing test's signs and w^2 = ((c - a) . n)^2 /
/// |n|^2 are evaluated in interval arithmetic (CGAL::Interval_nt, directed
/// rounding) and, where an interval cannot decide a sign, in exact rationals
/// (GMP); w is the square root of w^2's upper bound, rounded up. So it is
/// never below the true distance; 0 exactly for a planar quad whose diagonals
/// cross.
double swap_displacement_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The same, in exact rationals only: the fallback where an interval cannot
/// decide (also for the tests). Never above swap_displacement_bound.
double swap_displacement_bound_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The same width in doubles, less a bound on its rounding: at most
/// swap_displacement_bound (where that is finite), and cheap. A filter: a
/// swap whose lower bound already passes the tolerance needs no exact test.
double swap_displacement_lower_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace delmesh::detail
