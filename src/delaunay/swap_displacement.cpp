#include "delaunay/swap_displacement.h"

#include <gmpxx.h>

#include <cmath>
#include <limits>
#include <optional>

#include <CGAL/Interval_nt.h>

namespace delmesh::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The quantities of the bound in a number type NT: interval arithmetic
// first (directed rounding, so each value's interval holds the exact one),
// exact rationals where an interval cannot decide.
template <class NT>
struct V3 {
  NT x, y, z;
};
template <class NT>
V3<NT> diff(const Vec3& p, const Vec3& q) {
  return {NT(p.x()) - NT(q.x()), NT(p.y()) - NT(q.y()), NT(p.z()) - NT(q.z())};
}
template <class NT>
V3<NT> cross(const V3<NT>& u, const V3<NT>& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
template <class NT>
NT dot(const V3<NT>& u, const V3<NT>& v) {
  return u.x * v.x + u.y * v.y + u.z * v.z;
}

template <class NT>
struct Terms {
  NT height;                   // (c - a) . n, n = (b - a) x (d - c)
  NT n_squared;                // |n|^2
  std::array<NT, 4> sides;     // c, d against the plane through ab along n; a, b against cd's
};

template <class NT>
Terms<NT> terms(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const V3<NT> ab = diff<NT>(b, a), cd = diff<NT>(d, c);
  const V3<NT> n = cross(ab, cd);
  const V3<NT> across_ab = cross(ab, n), across_cd = cross(cd, n);
  return {dot(diff<NT>(c, a), n), dot(n, n),
          {dot(across_ab, diff<NT>(c, a)), dot(across_ab, diff<NT>(d, a)),
           dot(across_cd, diff<NT>(a, c)), dot(across_cd, diff<NT>(b, c))}};
}

// -1, 0, +1, or nothing when the interval holds 0 but is not [0, 0].
std::optional<int> sign(const CGAL::Interval_nt<false>& x) {
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return std::nullopt;
}
int sign(const mpq_class& x) { return sgn(x); }

// The bound from the signs (crossing, planar) and an upper bound on w^2, or
// nothing when the intervals cannot decide.
template <class S>
double bound_from(const std::array<S, 4>& sides, S height_sign, bool n_zero, double w_squared_up) {
  if (n_zero) return kInf;  // ab and cd parallel: no slab
  if (sides[0] * sides[1] > 0 || sides[2] * sides[3] > 0) return kInf;  // no crossing: a fold
  if (height_sign == 0) return 0.0;                                     // planar
  return std::nextafter(std::sqrt(w_squared_up), kInf);
}

// The smallest double not below q.
double up(const mpq_class& q) {
  double x = q.get_d();
  if (mpq_class(x) < q) x = std::nextafter(x, kInf);
  return x;
}

}  // namespace

double swap_displacement_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  {
    using I = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> rounding;
    const Terms<I> t = terms<I>(a, b, c, d);
    std::array<int, 4> sides{};
    bool decided = true;
    for (std::size_t i = 0; i < 4; ++i) {
      const std::optional<int> s = sign(t.sides[i]);
      decided = decided && s.has_value();
      if (s) sides[i] = *s;
    }
    const std::optional<int> h = sign(t.height);
    const bool n_positive = t.n_squared.inf() > 0;
    if (decided && h && n_positive) {
      const I w_squared = CGAL::square(t.height) / t.n_squared;  // rounded outward
      if (std::isfinite(w_squared.sup())) return bound_from(sides, *h, false, w_squared.sup());
    }
  }
  return swap_displacement_bound_exact(a, b, c, d);
}

double swap_displacement_bound_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Terms<mpq_class> t = terms<mpq_class>(a, b, c, d);
  const std::array<int, 4> sides = {sign(t.sides[0]), sign(t.sides[1]), sign(t.sides[2]),
                                    sign(t.sides[3])};
  const bool n_zero = sgn(t.n_squared) == 0;
  if (n_zero) return kInf;
  const mpq_class w_squared = t.height * t.height / t.n_squared;
  return bound_from(sides, sign(t.height), false, up(w_squared));
}

double swap_displacement_lower_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const Vec3 ab = b - a, cd = d - c, ac = c - a;
  const Vec3 n = ab.cross(cd);
  // The terms' magnitudes bound the rounding of the differences, the cross
  // product and the dot product; 32 eps is generous for their few steps.
  const Vec3 n_abs(std::abs(ab.y() * cd.z()) + std::abs(ab.z() * cd.y()),
                   std::abs(ab.z() * cd.x()) + std::abs(ab.x() * cd.z()),
                   std::abs(ab.x() * cd.y()) + std::abs(ab.y() * cd.x()));
  const double permanent = ac.cwiseAbs().dot(n_abs);
  const double height = std::abs(ac.dot(n)) - 32 * eps * permanent;
  const double norm = n.norm() * (1 + 8 * eps) + 32 * eps * n_abs.norm();
  if (!(height > 0) || !(norm > 0) || !std::isfinite(height)) return 0.0;
  return height / norm;
}

}  // namespace delmesh::detail
