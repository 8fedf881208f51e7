// swap_displacement_bound (make --tolerance): never below the true Hausdorff
// distance between a quad's faces before and after the swap, checked against
// a brute-force oracle; tight on a roof whose distance is known in closed form.
// Its rounded filter, swap_displacement_lower_bound, never above it.

#include "delaunay/swap_displacement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace delmesh {
namespace {

using detail::swap_displacement_bound;
using L3 = std::array<long double, 3>;

L3 ld(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
L3 sub(const L3& a, const L3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
long double dot(const L3& a, const L3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
L3 cross(const L3& a, const L3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
L3 axpy(long double t, const L3& d, const L3& p) {
  return {p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2]};
}

long double segment_distance(const L3& x, const L3& p, const L3& q) {
  const L3 d = sub(q, p);
  const long double t = std::clamp(dot(sub(x, p), d) / dot(d, d), 0.0L, 1.0L);
  const L3 e = sub(x, axpy(t, d, p));
  return std::sqrt(dot(e, e));
}

// Distance from x to the triangle pqr: to its plane where the projection
// falls inside, else to the nearest side (independent of the code under test).
long double triangle_distance(const L3& x, const L3& p, const L3& q, const L3& r) {
  const L3 n = cross(sub(q, p), sub(r, p));
  const long double nn = dot(n, n);
  const long double h = dot(sub(x, p), n) / nn;
  const L3 y = axpy(-h, n, x);
  const bool inside = dot(cross(sub(q, p), sub(y, p)), n) >= 0 &&
                      dot(cross(sub(r, q), sub(y, q)), n) >= 0 &&
                      dot(cross(sub(p, r), sub(y, r)), n) >= 0;
  if (inside) return std::abs(h) * std::sqrt(nn);
  return std::min({segment_distance(x, p, q), segment_distance(x, q, r), segment_distance(x, r, p)});
}

// max over a fine barycentric grid on `from` of the distance to `to`: a lower
// estimate of that one-sided Hausdorff distance.
long double sampled_one_sided(const std::array<std::array<L3, 3>, 2>& from,
                              const std::array<std::array<L3, 3>, 2>& to) {
  constexpr int k = 24;
  long double worst = 0;
  for (const auto& t : from)
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        const long double u = static_cast<long double>(i) / k, v = static_cast<long double>(j) / k;
        L3 x{};
        for (int c = 0; c < 3; ++c) x[c] = (1 - u - v) * t[0][c] + u * t[1][c] + v * t[2][c];
        worst = std::max(worst, std::min(triangle_distance(x, to[0][0], to[0][1], to[0][2]),
                                         triangle_distance(x, to[1][0], to[1][1], to[1][2])));
      }
  return worst;
}

long double sampled_hausdorff(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const std::array<std::array<L3, 3>, 2> before = {{{ld(a), ld(b), ld(c)}, {ld(b), ld(a), ld(d)}}};
  const std::array<std::array<L3, 3>, 2> after = {{{ld(a), ld(c), ld(d)}, {ld(b), ld(c), ld(d)}}};
  return std::max(sampled_one_sided(before, after), sampled_one_sided(after, before));
}

// A roof: ab on the x axis, c and d raised by h on either side. The new
// diagonal's midpoint (0, 0, h) lies h / sqrt(1 + h^2) from the old faces,
// and the slab between ab and cd is h wide.
TEST(SwapDisplacement, RoofIsTight) {
  for (const double h : {1.0, 1e-3, 1e-9, 1e-15}) {
    SCOPED_TRACE(h);
    const Vec3 a(-1, 0, 0), b(1, 0, 0), c(0, 1, h), d(0, -1, h);
    const double bound = swap_displacement_bound(a, b, c, d);
    EXPECT_GE(bound, h / std::sqrt(1 + h * h));
    EXPECT_LE(bound, h * (1 + 1e-12));
    EXPECT_LE(detail::swap_displacement_lower_bound(a, b, c, d), bound);
    EXPECT_GE(detail::swap_displacement_lower_bound(a, b, c, d), h * (1 - 1e-12));
    EXPECT_EQ(bound, swap_displacement_bound(b, a, d, c));  // the same quad, named the other way
  }
}

TEST(SwapDisplacement, PlanarQuadIsZero) {
  EXPECT_EQ(swap_displacement_bound(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.2, 1, 0), Vec3(-0.3, -2, 0)), 0.0);
  EXPECT_EQ(detail::swap_displacement_bound_exact(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.2, 1, 0),
                                                  Vec3(-0.3, -2, 0)),
            0.0);
  // Coplanar but tilted (dyadic values, so that the sums below are exact).
  const Vec3 a(0.125, 0.25, 0.375), u(1, 0.5, 0.25), v(-0.5, 1, 0.125);
  EXPECT_EQ(swap_displacement_bound(a, a + 2 * u, a + u + v, a + u - v), 0.0);
}

// A quad whose diagonals do not cross seen from any side folds when swapped.
TEST(SwapDisplacement, FoldingSwapIsRefused) {
  EXPECT_EQ(swap_displacement_bound(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0.1), Vec3(1, 0.3, 0.05)),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(swap_displacement_bound(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(3, 1, 0.1), Vec3(4, -1, 0)),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(detail::swap_displacement_bound_exact(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0.1),
                                                  Vec3(1, 0.3, 0.05)),
            std::numeric_limits<double>::infinity());
  // Parallel diagonals: no slab.
  EXPECT_EQ(swap_displacement_bound(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)),
            std::numeric_limits<double>::infinity());
}

// Random convex quads lifted by heights from 1 down to 1e-12: the bound is
// never below the sampled distance (an underestimate of the true one).
TEST(SwapDisplacement, NeverBelowTheSampledDistance) {
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> unit(-1, 1);
  int finite = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const double h = std::pow(10.0, -12.0 * (trial % 13) / 12.0);
    const double x = 0.9 * unit(rng);
    const Vec3 a(-1, 0, h * unit(rng)), b(1, 0, h * unit(rng));
    const Vec3 c(x + 0.5 * unit(rng), 0.2 + std::abs(unit(rng)), h * unit(rng));
    const Vec3 d(x + 0.5 * unit(rng), -0.2 - std::abs(unit(rng)), h * unit(rng));
    const double bound = swap_displacement_bound(a, b, c, d);
    if (!std::isfinite(bound)) continue;
    ++finite;
    EXPECT_LE(detail::swap_displacement_lower_bound(a, b, c, d), bound) << "trial " << trial;
    // The interval filter and the exact fallback agree on crossing and
    // planarity, and the exact bound is the tighter one.
    const double exact = detail::swap_displacement_bound_exact(a, b, c, d);
    EXPECT_LE(exact, bound) << "trial " << trial;
    EXPECT_GE(exact, bound * (1 - 1e-9)) << "trial " << trial;
    const long double sampled = sampled_hausdorff(a, b, c, d);
    EXPECT_GE(static_cast<long double>(bound), sampled - 1e-18L) << "trial " << trial << " h " << h;
  }
  EXPECT_GE(finite, 200);  // the quads are convex seen from above; only a few tilt out
}

}  // namespace
}  // namespace delmesh
