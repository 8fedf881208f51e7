#pragma once
// Internal: a common power-of-two scale for formulas that are homogeneous in
// lengths (cotangents from squared sides, Heron's product of four sums, the
// law of cosines), so that their squares and products stay in the double
// range for lengths near 1e200 or 1e-200: dividing by 2^e is exact.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstdint>
#include <span>

#include "delmesh/geometry/vec.h"

namespace delmesh::detail {

/// The exponent e with the largest |x| in [2^(e-1), 2^e), or 0 when every x
/// is 0 or one is not finite. std::ldexp(x, -e) then brings the largest to
/// [1/2, 1), exactly unless the result is subnormal.
inline int scale_exponent(std::initializer_list<double> xs) {
  double largest = 0.0;
  for (const double x : xs) largest = std::max(largest, std::abs(x));
  if (!(largest > 0.0) || !std::isfinite(largest)) return 0;
  int e = 0;
  (void)std::frexp(largest, &e);
  return e;
}

/// v times 2^k, coordinate by coordinate (exact unless a result is subnormal).
inline Vec3 scaled(const Vec3& v, int k) {
  return {std::ldexp(v.x(), k), std::ldexp(v.y(), k), std::ldexp(v.z(), k)};
}

/// |v| whatever its size: sqrt of the squared norm where that is a normal
/// double, else the norm of v / 2^e times 2^e (e from scale_exponent), so
/// that neither the squares nor the result lose digits to under- or overflow.
inline double robust_norm(const Vec3& v) {
  const double sq = v.squaredNorm();
  if (sq > 1e-290 && sq < 1e290) return std::sqrt(sq);  // the common case
  const int k = scale_exponent({v.x(), v.y(), v.z()});
  return std::ldexp(scaled(v, -k).norm(), k);
}

/// v / 2^e with e = scale_exponent of its coordinates (exact unless a
/// coordinate becomes subnormal): its largest coordinate in [1/2, 1), or v
/// itself when it is zero or not finite.
inline Vec3 unit_scaled(const Vec3& v) { return scaled(v, -scale_exponent({v.x(), v.y(), v.z()})); }

/// scale_exponent of the largest |coordinate| of `points`: std::ldexp(x, -e),
/// or scaled(p, -e), brings that coordinate to [1/2, 1). 0 when there are no
/// points, all are 0 or one is not finite. (Loops, not std::views: Clang
/// before 16 cannot build libstdc++ 12's views.)
inline int points_exponent(std::span<const Vec3> points) {
  double largest = 0.0;
  for (const Vec3& p : points) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  return scale_exponent({largest});
}

/// points_exponent of the points points[i], i in `which`.
inline int points_exponent(std::span<const Vec3> points, std::span<const std::uint32_t> which) {
  double largest = 0.0;
  for (const std::uint32_t i : which) largest = std::max(largest, points[i].cwiseAbs().maxCoeff());
  return scale_exponent({largest});
}

/// For computations on whole meshes: the k for which multiplying every
/// coordinate by 2^k brings the largest to [1/2, 1), when it lies outside
/// [2^-64, 2^64] and (if `exact`) every coordinate of every span comes back
/// bit for bit from 2^k and then 2^-k; 0 otherwise (nothing to do, or not
/// exact). `exact = false` is for measurements, where a coordinate that the
/// scaling rounds into the subnormals moves by less than 2^-1074 of the
/// largest.
inline int positions_scale(std::initializer_list<std::span<const Vec3>> meshes,
                           bool exact = true) {
  double largest = 0.0;
  for (const auto& pos : meshes)
    for (const Vec3& p : pos) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  const int e = scale_exponent({largest});
  if (e >= -64 && e <= 64) return 0;
  const int k = -e;
  if (!exact) return k;
  for (const auto& pos : meshes)
    for (const Vec3& p : pos)
      for (int i = 0; i < 3; ++i)
        if (std::ldexp(std::ldexp(p[i], k), -k) != p[i]) return 0;
  return k;
}

/// Every coordinate times 2^k.
inline void scale_positions(std::span<Vec3> pos, int k) {
  if (k == 0) return;
  for (Vec3& p : pos) p = scaled(p, k);
}

}  // namespace delmesh::detail
