#pragma once
// Internal: the error-bound constants of the filtered predicates
// (predicates.cpp), shared with passes that evaluate a filter's first stage
// themselves (the fused scan's corner classification in stats/face_stats.h).

namespace delmesh::detail {

inline constexpr double kEps = 0x1p-53;  // unit roundoff of double
// Magnitudes outside [kTiny, kHuge] go exact: the relative bounds assume no
// underflow and no overflow in any intermediate.
inline constexpr double kTiny = 1e-90;
inline constexpr double kHuge = 1e90;

inline bool in_range(double abs_value) { return abs_value >= kTiny && abs_value <= kHuge; }

/// True when the exact value of d = (p - u) . (q - u) is positive, given d and
/// dabs = sum |(p - u)_i (q - u)_i| evaluated in doubles from the input
/// coordinates (depth 4: |err| <= 6 eps dabs). cot_sign's filter, one-sided.
inline bool dot_certainly_positive(double d, double dabs) {
  return in_range(dabs) && d > 6 * kEps * dabs;
}

}  // namespace delmesh::detail
