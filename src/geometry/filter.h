#pragma once
// Internal: the error-bound constants of the filtered predicates
// (predicates.cpp), shared with passes that evaluate a filter's first stage
// themselves (the fused scan's corner classification in stats/face_stats.h).

#include <cmath>

namespace delmesh::detail {

inline constexpr double kEps = 0x1p-53;  // unit roundoff of double
// Magnitudes outside [kTiny, kHuge] go exact: the relative bounds assume no
// underflow and no overflow in any intermediate.
inline constexpr double kTiny = 1e-90;
inline constexpr double kHuge = 1e90;

inline bool in_range(double abs_value) { return abs_value >= kTiny && abs_value <= kHuge; }

/// True when the exact value of d = (p - u) . (q - u) is positive, given
/// dd = d |d| and l = l1 l2 with l1 = |p - u|^2 and l2 = |q - u|^2, all
/// evaluated in doubles from the input coordinates. cot_sign's filter bounds
/// the error of d by 6 eps dabs, dabs = sum |(p - u)_i (q - u)_i| (depth 4);
/// by Cauchy-Schwarz dabs <= sqrt(l1 l2), so d > 8 eps sqrt(l) (room for the
/// rounding of l and of the squares) is enough, and needs no dabs.
/// Precondition: l1 and l2 in [kTiny, kHuge], so that no product overflows
/// and a square that underflows is far below the rounding of its sum (l in
/// range alone is not enough: an underflowing l1 can be off by more than
/// its own size).
inline bool dot_certainly_positive(double dd, double l) { return dd > 64 * kEps * kEps * l; }

/// True when the exact |d| is below sqrt(l1 l2), i.e. the corner's angle is
/// certainly neither 0 nor 180 degrees, with dd, l as above and the same
/// precondition. The error of d is at most 6 eps sqrt(l1 l2), and l is within
/// 14 eps of the exact l1 l2 (depth-4 squares, one product), so
/// |d| < (1 - 13 eps) sqrt(l), or d^2 < (1 - 26 eps) l, suffices; the bound
/// below leaves room for the rounding of dd and of the comparison.
inline bool cosine_surely_below_one(double dd, double l) {
  return std::abs(dd) < (1 - 64 * kEps) * l;
}

}  // namespace delmesh::detail
