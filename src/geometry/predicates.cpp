// Filtered exact predicates. Every filter bounds the rounding error of its
// floating-point evaluation by c * eps * (the same expression on absolute
// values), the standard forward bound for sums of products (Higham, ch. 3;
// Shewchuk 1997). When the bound cannot separate the value from zero, or a
// magnitude is outside the range where the relative bound holds (underflow,
// overflow), the expression is evaluated again in exact rationals (GMP).
// docs/design.md, "Exact predicates", gives the depth count behind each c.

#include "delmesh/geometry/predicates.h"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "delmesh/core/errors.h"
#include "geometry/filter.h"

namespace delmesh {
namespace {

using detail::in_range;
using detail::kEps;

thread_local PredicateCounters counters;

Sign sign_of(double x) { return x > 0 ? Sign::positive : (x < 0 ? Sign::negative : Sign::zero); }
Sign sign_of(const mpq_class& x) {
  const int s = sgn(x);
  return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero);
}
int as_int(Sign s) { return static_cast<int>(s); }

// The exact value of a double. GMP raises SIGFPE on an infinity or a NaN
// (a coordinate a caller rounded to float out of range, say): an InputError
// instead, so that no input can crash a predicate.
mpq_class exact(double x) {
  if (!std::isfinite(x))
    throw InputError("a non-finite coordinate or length reached an exact predicate");
  return mpq_class(x);
}

struct ExactVec {
  mpq_class x, y, z;
};
ExactVec exact_diff(const Vec3& a, const Vec3& b) {
  return {exact(a.x()) - exact(b.x()), exact(a.y()) - exact(b.y()), exact(a.z()) - exact(b.z())};
}
mpq_class exact_dot(const ExactVec& a, const ExactVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
ExactVec exact_cross(const ExactVec& a, const ExactVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The combination rule on exact signs and values; shared by filter and exact
// path so that both implement the same case analysis.
//   value = d1 * sqrt(N2) + d2 * sqrt(N1), with d = dot, N = |cross|^2 >= 0.
template <class SquareCompare>
Sign combine(Sign s1, Sign s2, bool n1_zero, bool n2_zero, SquareCompare&& compare) {
  if (n1_zero && n2_zero) {  // both faces degenerate: +inf/-inf per face
    if (s1 == Sign::negative && s2 == Sign::negative) return Sign::negative;
    if (s1 == Sign::positive && s2 == Sign::positive) return Sign::positive;
    return Sign::zero;
  }
  const int t1 = n2_zero ? 0 : as_int(s1);  // sign of d1 * sqrt(N2)
  const int t2 = n1_zero ? 0 : as_int(s2);  // sign of d2 * sqrt(N1)
  if (t1 >= 0 && t2 >= 0) return (t1 > 0 || t2 > 0) ? Sign::positive : Sign::zero;
  if (t1 <= 0 && t2 <= 0) return (t1 < 0 || t2 < 0) ? Sign::negative : Sign::zero;
  // Mixed signs: the sign of the positive term's square minus the other's.
  return compare(t1 > 0);
}

Sign delaunay_sign_exact(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  ++counters.exact;
  const ExactVec a1 = exact_diff(p, u), b1 = exact_diff(q, u);
  const ExactVec a2 = exact_diff(p, v), b2 = exact_diff(q, v);
  const mpq_class d1 = exact_dot(a1, b1), d2 = exact_dot(a2, b2);
  const ExactVec c1 = exact_cross(a1, b1), c2 = exact_cross(a2, b2);
  const mpq_class n1 = exact_dot(c1, c1), n2 = exact_dot(c2, c2);
  return combine(sign_of(d1), sign_of(d2), sgn(n1) == 0, sgn(n2) == 0, [&](bool first_positive) {
    const mpq_class e = d1 * d1 * n2 - d2 * d2 * n1;
    const Sign s = sign_of(e);
    return first_positive ? s : static_cast<Sign>(-as_int(s));
  });
}

// Exact integer images of doubles: every x times one common power of two, so
// that the exact path of orient3d and collinear runs in integers (mpz: no
// gcd per operation, several times faster than mpq on coplanar-heavy CAD
// meshes, where every coplanar edge takes the exact path). False when the
// exponents are too far apart for one shift; the callers then use mpq.
template <std::size_t N>
bool scaled_integers(const std::array<double, N>& xs, std::array<mpz_class, N>& out) {
  int emin = std::numeric_limits<int>::max(), emax = std::numeric_limits<int>::min();
  for (double x : xs) {
    if (x == 0) continue;
    int e = 0;
    (void)std::frexp(x, &e);
    emin = std::min(emin, e);
    emax = std::max(emax, e);
  }
  if (emin == std::numeric_limits<int>::max()) emin = emax = 0;
  const int shift = 53 - emin;  // x = m 2^(e - 53), m an integer
  if (emax + shift > 1000) return false;
  for (std::size_t i = 0; i < N; ++i) out[i] = std::ldexp(xs[i], shift);
  return true;
}

Sign orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  std::array<mpz_class, 12> z;
  if (!scaled_integers(std::array<double, 12>{a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(),
                                              c.y(), c.z(), d.x(), d.y(), d.z()},
                       z)) {
    const ExactVec eb = exact_diff(b, a), ec = exact_diff(c, a), ed = exact_diff(d, a);
    return sign_of(exact_dot(eb, exact_cross(ec, ed)));
  }
  const mpz_class bx = z[3] - z[0], by = z[4] - z[1], bz = z[5] - z[2];
  const mpz_class cx = z[6] - z[0], cy = z[7] - z[1], cz = z[8] - z[2];
  const mpz_class dx = z[9] - z[0], dy = z[10] - z[1], dz = z[11] - z[2];
  const mpz_class det = bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
  const int sg = sgn(det);
  return sg > 0 ? Sign::positive : (sg < 0 ? Sign::negative : Sign::zero);
}

bool collinear_exact(const Vec3& a, const Vec3& b, const Vec3& c) {
  std::array<mpz_class, 9> z;
  if (!scaled_integers(
          std::array<double, 9>{a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z()}, z)) {
    const ExactVec cr = exact_cross(exact_diff(b, a), exact_diff(c, a));
    return sgn(cr.x) == 0 && sgn(cr.y) == 0 && sgn(cr.z) == 0;
  }
  const mpz_class bx = z[3] - z[0], by = z[4] - z[1], bz = z[5] - z[2];
  const mpz_class cx = z[6] - z[0], cy = z[7] - z[1], cz = z[8] - z[2];
  return sgn(by * cz - bz * cy) == 0 && sgn(bz * cx - bx * cz) == 0 && sgn(bx * cy - by * cx) == 0;
}

// --- delaunay_sign_from_lengths ---------------------------------------------
//
// The sides of one triangle: l0 is the shared side e, the corner opposite it
// lies between l1 and l2.
struct Sides {
  double l0, l1, l2;
};

// Squared lengths outside [kLengthTiny, kLengthHuge] go exact: the filter's
// largest term is a product of four squared lengths, which then neither
// underflows nor overflows, so the relative error bounds hold (the range of
// filter.h would let it overflow).
constexpr double kLengthTiny = 1e-60;
constexpr double kLengthHuge = 1e60;

bool length_square_in_range(double square) {
  return square >= kLengthTiny && square <= kLengthHuge;
}

Sign negate(Sign s) { return static_cast<Sign>(-as_int(s)); }

// Case analysis shared by the filter and the exact path. Per triangle i,
// d_i = x + y - z (= 2 l1 l2 cos) and Q_i = 4xy - d_i^2 (= 16 area^2); the
// value is d1 / sqrt(Q1) + d2 / sqrt(Q2). A triangle with Q <= 0 is degenerate
// and contributes infinity with the sign of d (d != 0 there, since lengths are
// positive). Otherwise the sign is that of d1 sqrt(Q2) + d2 sqrt(Q1); with
// mixed signs, of the positive term's square minus the other's.
template <class Compare>
Sign combine_lengths(Sign s1, Sign s2, bool degenerate1, bool degenerate2, Compare&& compare) {
  if (degenerate1 && degenerate2) {
    if (s1 == Sign::negative && s2 == Sign::negative) return Sign::negative;
    if (s1 == Sign::positive && s2 == Sign::positive) return Sign::positive;
    return Sign::zero;  // +inf - inf: a tie
  }
  if (degenerate1) return s1;
  if (degenerate2) return s2;
  const int t1 = as_int(s1), t2 = as_int(s2);
  if (t1 >= 0 && t2 >= 0) return (t1 > 0 || t2 > 0) ? Sign::positive : Sign::zero;
  if (t1 <= 0 && t2 <= 0) return (t1 < 0 || t2 < 0) ? Sign::negative : Sign::zero;
  return compare(t1 > 0);
}

Sign lengths_sign_exact(const Sides& c1, const Sides& c2) {
  ++counters.exact;
  auto square = [](double l) {
    const mpq_class q = exact(l);
    return mpq_class(q * q);
  };
  const mpq_class z1 = square(c1.l0), x1 = square(c1.l1), y1 = square(c1.l2);
  const mpq_class z2 = square(c2.l0), x2 = square(c2.l1), y2 = square(c2.l2);
  const mpq_class d1 = x1 + y1 - z1, d2 = x2 + y2 - z2;
  const mpq_class q1 = 4 * x1 * y1 - d1 * d1, q2 = 4 * x2 * y2 - d2 * d2;
  return combine_lengths(sign_of(d1), sign_of(d2), sgn(q1) <= 0, sgn(q2) <= 0,
                         [&](bool first_positive) {
                           const mpq_class e = d1 * d1 * q2 - d2 * d2 * q1;
                           const Sign s = sign_of(e);
                           return first_positive ? s : negate(s);
                         });
}

// Error bounds, as multiples of eps times the same expression on absolute
// values (x, y, z carry one rounding each): d = (x + y) - z has depth 3, bound
// 4; Q = 4xy - d^2 inherits 2 * 4 from d^2 plus 3 roundings, bound 16; E =
// d1^2 Q2 - d2^2 Q1 adds the relative errors of d^2 (9) and Q (16) and three
// roundings, bound 32. The constants are rounded up generously: a larger bound
// only sends more cases to the exact path.
Sign lengths_sign(const Sides& c1, const Sides& c2) {
  // Only a degenerate input (coincident vertices) can bring a non-finite
  // length; GMP cannot represent it, so it is left undecided (a tie).
  for (const double l : {c1.l0, c1.l1, c1.l2, c2.l0, c2.l1, c2.l2}) {
    if (!std::isfinite(l)) return Sign::zero;
  }
  const double z1 = c1.l0 * c1.l0, x1 = c1.l1 * c1.l1, y1 = c1.l2 * c1.l2;
  const double z2 = c2.l0 * c2.l0, x2 = c2.l1 * c2.l1, y2 = c2.l2 * c2.l2;
  for (const double square : {z1, x1, y1, z2, x2, y2}) {
    if (!length_square_in_range(square)) return lengths_sign_exact(c1, c2);
  }
  const double d1 = x1 + y1 - z1, d2 = x2 + y2 - z2;
  const double d1abs = x1 + y1 + z1, d2abs = x2 + y2 + z2;
  if (std::abs(d1) <= 4 * kEps * d1abs || std::abs(d2) <= 4 * kEps * d2abs) {
    return lengths_sign_exact(c1, c2);
  }
  const double q1 = 4 * x1 * y1 - d1 * d1, q2 = 4 * x2 * y2 - d2 * d2;
  const double q1abs = 4 * x1 * y1 + d1abs * d1abs, q2abs = 4 * x2 * y2 + d2abs * d2abs;
  if (std::abs(q1) <= 16 * kEps * q1abs || std::abs(q2) <= 16 * kEps * q2abs) {
    return lengths_sign_exact(c1, c2);
  }
  const Sign s1 = sign_of(d1), s2 = sign_of(d2);
  bool undecided = false;
  const Sign s = combine_lengths(s1, s2, q1 < 0, q2 < 0, [&](bool first_positive) {
    const double e = d1 * d1 * q2 - d2 * d2 * q1;
    const double eabs = d1abs * d1abs * q2abs + d2abs * d2abs * q1abs;
    if (!std::isfinite(eabs) || std::abs(e) <= 32 * kEps * eabs) {
      undecided = true;
      return Sign::zero;
    }
    const Sign se = sign_of(e);
    return first_positive ? se : negate(se);
  });
  if (undecided) return lengths_sign_exact(c1, c2);
  ++counters.filtered;
  return s;
}

// --- normals_dot_sign ----------------------------------------------------------
//
// With e = q - p, a = u - p, b = v - p the face normals are n0 = e x a and
// n1 = b x e, and by Lagrange's identity n0 . n1 = (e.a)(e.b) - (e.e)(a.b): a
// polynomial of degree 4 in the coordinates, no cross product needed. The
// expression tree has depth 6 (difference, product, two sums for each dot
// product, then a product and a difference), so the rounding error is below
// gamma_6 * E_abs (Higham, ch. 3) with E_abs the same expression on absolute
// values; 8 eps leaves room for the rounding of E_abs itself.

Sign normals_dot_sign_exact(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  ++counters.exact;
  const ExactVec e = exact_diff(q, p), a = exact_diff(u, p), b = exact_diff(v, p);
  return sign_of(mpq_class(exact_dot(e, a) * exact_dot(e, b) - exact_dot(e, e) * exact_dot(a, b)));
}

}  // namespace

double squared_distance_to_plane(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  const Vec3& o = bc >= ab && bc >= ca ? a : (ca >= ab ? b : c);  // opposite the longest side
  const Vec3& u = &o == &a ? b : (&o == &b ? c : a);
  const Vec3& v = &o == &a ? c : (&o == &b ? a : b);
  const Vec3 e = u - o, f = v - o;
  const Vec3 n = e.cross(f);
  const Vec3 ea = e.cwiseAbs(), fa = f.cwiseAbs();
  // |n_i - fl(n_i)| <= 6 eps (|e_j f_k| + |e_k f_j|), the differences'
  // rounding included: while |n| >= |nabs| / 8 (the largest angle below
  // about 170 degrees) the normal is good to 50 ulps, and the distance to
  // some 50 ulps of |d - o|.
  const Vec3 nabs(ea.y() * fa.z() + ea.z() * fa.y(), ea.z() * fa.x() + ea.x() * fa.z(),
                  ea.x() * fa.y() + ea.y() * fa.x());
  const double n2 = n.squaredNorm();
  if (std::isfinite(n2) && n2 > 0 && nabs.squaredNorm() <= 64 * n2) {
    const double h = n.dot(d - o);
    return h * h / n2;
  }
  ++counters.exact;
  const ExactVec n_exact = exact_cross(exact_diff(u, o), exact_diff(v, o));
  const mpq_class h = exact_dot(n_exact, exact_diff(d, o));
  const mpq_class nn = exact_dot(n_exact, n_exact);
  if (sgn(nn) == 0) return std::numeric_limits<double>::quiet_NaN();
  return mpq_class(h * h / nn).get_d();
}

PredicateCounters& predicate_counters() { return counters; }

Sign delaunay_sign(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  const double a1x = p.x() - u.x(), a1y = p.y() - u.y(), a1z = p.z() - u.z();
  const double b1x = q.x() - u.x(), b1y = q.y() - u.y(), b1z = q.z() - u.z();
  const double a2x = p.x() - v.x(), a2y = p.y() - v.y(), a2z = p.z() - v.z();
  const double b2x = q.x() - v.x(), b2y = q.y() - v.y(), b2z = q.z() - v.z();

  // d = a . b, depth 4 (difference, product, two sums): |err| <= 6 eps |d|_abs.
  const double d1 = a1x * b1x + a1y * b1y + a1z * b1z;
  const double d2 = a2x * b2x + a2y * b2y + a2z * b2z;
  const double d1abs = std::abs(a1x * b1x) + std::abs(a1y * b1y) + std::abs(a1z * b1z);
  const double d2abs = std::abs(a2x * b2x) + std::abs(a2y * b2y) + std::abs(a2z * b2z);
  if (!in_range(d1abs) || !in_range(d2abs)) return delaunay_sign_exact(p, q, u, v);
  const double d1err = 6 * kEps * d1abs, d2err = 6 * kEps * d2abs;
  if (std::abs(d1) <= d1err || std::abs(d2) <= d2err) return delaunay_sign_exact(p, q, u, v);
  const Sign s1 = sign_of(d1), s2 = sign_of(d2);
  // Both acute or both obtuse: decided without the cross products.
  if (s1 == s2) {
    ++counters.filtered;
    return s1;
  }

  // Cross products: component depth 3; nonzero for sure if above 4 eps |c|_abs.
  const double c1x = a1y * b1z - a1z * b1y, c1y = a1z * b1x - a1x * b1z, c1z = a1x * b1y - a1y * b1x;
  const double c2x = a2y * b2z - a2z * b2y, c2y = a2z * b2x - a2x * b2z, c2z = a2x * b2y - a2y * b2x;
  const double k1x = std::abs(a1y * b1z) + std::abs(a1z * b1y);
  const double k1y = std::abs(a1z * b1x) + std::abs(a1x * b1z);
  const double k1z = std::abs(a1x * b1y) + std::abs(a1y * b1x);
  const double k2x = std::abs(a2y * b2z) + std::abs(a2z * b2y);
  const double k2y = std::abs(a2z * b2x) + std::abs(a2x * b2z);
  const double k2z = std::abs(a2x * b2y) + std::abs(a2y * b2x);
  const bool c1_nonzero = std::abs(c1x) > 4 * kEps * k1x || std::abs(c1y) > 4 * kEps * k1y ||
                          std::abs(c1z) > 4 * kEps * k1z;
  const bool c2_nonzero = std::abs(c2x) > 4 * kEps * k2x || std::abs(c2y) > 4 * kEps * k2y ||
                          std::abs(c2z) > 4 * kEps * k2z;
  if (!c1_nonzero || !c2_nonzero) return delaunay_sign_exact(p, q, u, v);

  // E = d1^2 N2 - d2^2 N1, depth 8: |err| <= 10 eps E_abs (see design.md).
  const double n1 = c1x * c1x + c1y * c1y + c1z * c1z;
  const double n2 = c2x * c2x + c2y * c2y + c2z * c2z;
  const double n1abs = k1x * k1x + k1y * k1y + k1z * k1z;
  const double n2abs = k2x * k2x + k2y * k2y + k2z * k2z;
  if (!in_range(n1abs) || !in_range(n2abs)) return delaunay_sign_exact(p, q, u, v);
  const double e = d1 * d1 * n2 - d2 * d2 * n1;
  const double eabs = d1abs * d1abs * n2abs + d2abs * d2abs * n1abs;
  if (!std::isfinite(eabs) || std::abs(e) <= 10 * kEps * eabs) return delaunay_sign_exact(p, q, u, v);
  ++counters.filtered;
  const Sign se = sign_of(e);
  // s1 != s2 here and both are nonzero; the term d1*sqrt(N2) is positive iff s1 > 0.
  return s1 == Sign::positive ? se : static_cast<Sign>(-as_int(se));
}

Sign cot_sign(const Vec3& p, const Vec3& q, const Vec3& u) {
  const double ax = p.x() - u.x(), ay = p.y() - u.y(), az = p.z() - u.z();
  const double bx = q.x() - u.x(), by = q.y() - u.y(), bz = q.z() - u.z();
  const double d = ax * bx + ay * by + az * bz;
  const double dabs = std::abs(ax * bx) + std::abs(ay * by) + std::abs(az * bz);
  if (in_range(dabs) && std::abs(d) > 6 * kEps * dabs) {
    ++counters.filtered;
    return sign_of(d);
  }
  ++counters.exact;
  return sign_of(exact_dot(exact_diff(p, u), exact_diff(q, u)));
}

Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // det[b - a, c - a, d - a]; Shewchuk's bound for this form is
  // (7 + 56 eps) eps * permanent; we use 8 eps.
  const double bx = b.x() - a.x(), by = b.y() - a.y(), bz = b.z() - a.z();
  const double cx = c.x() - a.x(), cy = c.y() - a.y(), cz = c.z() - a.z();
  const double dx = d.x() - a.x(), dy = d.y() - a.y(), dz = d.z() - a.z();
  const double m1 = cy * dz - cz * dy, m2 = cz * dx - cx * dz, m3 = cx * dy - cy * dx;
  const double det = bx * m1 + by * m2 + bz * m3;
  const double perm = std::abs(bx) * (std::abs(cy * dz) + std::abs(cz * dy)) +
                      std::abs(by) * (std::abs(cz * dx) + std::abs(cx * dz)) +
                      std::abs(bz) * (std::abs(cx * dy) + std::abs(cy * dx));
  if (in_range(perm) && std::abs(det) > 8 * kEps * perm) {
    ++counters.filtered;
    return sign_of(det);
  }
  // Four points with one coordinate in common lie in an axis-parallel plane:
  // exactly coplanar. Common on planar and CAD meshes, where the filter can
  // never certify the zero.
  if ((a.x() == b.x() && a.x() == c.x() && a.x() == d.x()) ||
      (a.y() == b.y() && a.y() == c.y() && a.y() == d.y()) ||
      (a.z() == b.z() && a.z() == c.z() && a.z() == d.z())) {
    ++counters.exact;  // an exact decision, if a cheap one
    return Sign::zero;
  }
  ++counters.exact;
  return orient3d_exact(a, b, c, d);
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double bx = b.x() - a.x(), by = b.y() - a.y(), bz = b.z() - a.z();
  const double cx = c.x() - a.x(), cy = c.y() - a.y(), cz = c.z() - a.z();
  const double x = by * cz - bz * cy, y = bz * cx - bx * cz, z = bx * cy - by * cx;
  const double kx = std::abs(by * cz) + std::abs(bz * cy);
  const double ky = std::abs(bz * cx) + std::abs(bx * cz);
  const double kz = std::abs(bx * cy) + std::abs(by * cx);
  if ((in_range(kx) && std::abs(x) > 4 * kEps * kx) || (in_range(ky) && std::abs(y) > 4 * kEps * ky) ||
      (in_range(kz) && std::abs(z) > 4 * kEps * kz))
    return false;
  ++counters.exact;
  return collinear_exact(a, b, c);
}

Sign delaunay_sign_from_lengths(double e, double a, double b, double c, double d) {
  return lengths_sign({e, a, b}, {e, c, d});
}

Sign orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
  const double det = l - r, k = std::abs(l) + std::abs(r);
  // Shewchuk's ccwerrboundA is (3 + 16 eps) eps.
  if (in_range(k) && std::abs(det) > 4 * kEps * k) {
    ++counters.filtered;
    return sign_of(det);
  }
  // Both products exactly zero: a factor is (a difference of doubles is 0
  // only for equal ones). k == 0 alone is not enough: products of tiny
  // differences underflow to 0 (1e-200 * 1e-200) and were called collinear.
  if ((bx == ax || cy == ay) && (by == ay || cx == ax)) {
    ++counters.filtered;
    return Sign::zero;
  }
  ++counters.exact;
  const mpq_class e = (exact(bx) - exact(ax)) * (exact(cy) - exact(ay)) -
                      (exact(by) - exact(ay)) * (exact(cx) - exact(ax));
  return sign_of(e);
}

Sign volume_sign(std::span<const Vec3> positions,
                 std::span<const std::array<std::uint32_t, 3>> triangles) {
  if (triangles.empty()) return Sign::zero;
  // Relative to one vertex, so that the terms are small where the surface is.
  const Vec3 o = positions[triangles[0][0]];
  double sum = 0, comp = 0, perm = 0, abs_sum = 0;
  bool in = true;
  for (const auto& t : triangles) {
    const Vec3 a = positions[t[0]] - o, b = positions[t[1]] - o, c = positions[t[2]] - o;
    const double det = a.dot(b.cross(c));
    const double k = std::abs(a.x()) * (std::abs(b.y() * c.z()) + std::abs(b.z() * c.y())) +
                     std::abs(a.y()) * (std::abs(b.z() * c.x()) + std::abs(b.x() * c.z())) +
                     std::abs(a.z()) * (std::abs(b.x() * c.y()) + std::abs(b.y() * c.x()));
    in = in && (k == 0 || in_range(k));
    perm += k;
    abs_sum += std::abs(det);
    // Neumaier's compensated sum: its error is 2 eps |sum| + O(n eps^2).
    const double s = sum + det;
    comp += std::abs(sum) >= std::abs(det) ? (sum - s) + det : (det - s) + sum;
    sum = s;
  }
  const double total = sum + comp;
  // Each term: the differences and the products, within 16 eps of its
  // absolute-value form; the sum's own error on top.
  const auto n = static_cast<double>(triangles.size());
  const double bound = 16 * kEps * perm + 4 * kEps * std::abs(total) + 4 * n * kEps * kEps * abs_sum;
  if (in && std::isfinite(perm) && std::abs(total) > bound) {
    ++counters.filtered;
    return sign_of(total);
  }
  ++counters.exact;
  mpq_class exact = 0;
  for (const auto& t : triangles) {
    const ExactVec a = exact_diff(positions[t[0]], o), b = exact_diff(positions[t[1]], o),
                   c = exact_diff(positions[t[2]], o);
    exact += exact_dot(a, exact_cross(b, c));
  }
  return sign_of(exact);
}

Sign normals_dot_sign(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  const Vec3 e = q - p, a = u - p, b = v - p;
  const Vec3 ae = e.cwiseAbs(), aa = a.cwiseAbs(), ab = b.cwiseAbs();
  const double ea = e.dot(a), eb = e.dot(b), ee = e.dot(e), ab_dot = a.dot(b);
  const double ea_abs = ae.dot(aa), eb_abs = ae.dot(ab), ee_abs = ee, ab_abs = aa.dot(ab);
  if (in_range(ea_abs) && in_range(eb_abs) && in_range(ee_abs) && in_range(ab_abs)) {
    const double value = ea * eb - ee * ab_dot;
    const double bound = 8 * kEps * (ea_abs * eb_abs + ee_abs * ab_abs);
    if (std::abs(value) > bound) {
      ++counters.filtered;
      return sign_of(value);
    }
  }
  return normals_dot_sign_exact(p, q, u, v);
}

}  // namespace delmesh
