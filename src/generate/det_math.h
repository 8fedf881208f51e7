#pragma once
// Platform-independent arithmetic for the generators. Positions are computed
// with a plain 3-double struct (fixed evaluation order, no SIMD reductions) and
// our own sin/cos (argument reduction plus Taylor polynomials), because libm
// results differ between platforms. Only +, -, *, / and sqrt are used, which
// IEEE 754 rounds exactly; the generator sources are built with
// -ffp-contract=off so no FMA changes the rounding.

#include <cmath>

namespace delmesh::gen {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 6.28318530717958647692;

struct P3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

inline P3 operator+(P3 a, P3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline P3 operator-(P3 a, P3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline P3 operator*(double s, P3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline P3 operator*(P3 a, double s) {
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(P3 a, P3 b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
inline P3 cross(P3 a, P3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(P3 a) {
  return std::sqrt(dot(a, a));
}
inline P3 normalized(P3 a) {
  const double n = norm(a);
  return {a.x / n, a.y / n, a.z / n};
}
inline double distance(P3 a, P3 b) {
  return norm(a - b);
}

/// sin and cos of x (|x| < 1e6), within about one ulp of the true values, and
/// bit-identical on every IEEE 754 platform.
inline void sin_cos(double x, double& s, double& c) {
  // Cody-Waite reduction x = k * pi/2 + r with pi/2 split in three parts; the
  // first two have trailing zero bits so k * part is exact.
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2a = 1.57079632673412561417e+00;
  constexpr double kPio2b = 6.07710050630396597660e-11;
  constexpr double kPio2c = 2.02226624879595063154e-21;
  const double k = std::floor(x * kTwoOverPi + 0.5);
  const double r = ((x - k * kPio2a) - k * kPio2b) - k * kPio2c;
  const double r2 = r * r;
  // Taylor series on |r| <= pi/4 + tiny: truncation error below 1e-19.
  double ps = 1.0 / 355687428096000.0;  // 1/17!
  ps = ps * r2 - 1.0 / 1307674368000.0;
  ps = ps * r2 + 1.0 / 6227020800.0;
  ps = ps * r2 - 1.0 / 39916800.0;
  ps = ps * r2 + 1.0 / 362880.0;
  ps = ps * r2 - 1.0 / 5040.0;
  ps = ps * r2 + 1.0 / 120.0;
  ps = ps * r2 - 1.0 / 6.0;
  const double sr = r + r * (r2 * ps);
  double pc = 1.0 / 6402373705728000.0;  // 1/18!
  pc = pc * r2 - 1.0 / 20922789888000.0;
  pc = pc * r2 + 1.0 / 87178291200.0;
  pc = pc * r2 - 1.0 / 479001600.0;
  pc = pc * r2 + 1.0 / 3628800.0;
  pc = pc * r2 - 1.0 / 40320.0;
  pc = pc * r2 + 1.0 / 720.0;
  pc = pc * r2 - 1.0 / 24.0;
  pc = pc * r2 + 0.5;
  const double cr = 1.0 - r2 * pc;
  const double q = k - 4.0 * std::floor(k * 0.25);  // k mod 4, exact
  if (q == 0.0) {
    s = sr;
    c = cr;
  } else if (q == 1.0) {
    s = cr;
    c = -sr;
  } else if (q == 2.0) {
    s = -sr;
    c = -cr;
  } else {
    s = -cr;
    c = sr;
  }
}

inline double det_sin(double x) {
  double s, c;
  sin_cos(x, s, c);
  return s;
}
inline double det_cos(double x) {
  double s, c;
  sin_cos(x, s, c);
  return c;
}

/// cot of the angle at `apex` in the triangle (a, apex, b): cos/sin from the
/// dot and cross products, no inverse trigonometry. Two angles alpha, beta in
/// (0, pi) sum to more than pi exactly when cot(alpha) + cot(beta) < 0.
inline double cot_at(P3 apex, P3 a, P3 b) {
  const P3 u = a - apex;
  const P3 v = b - apex;
  return dot(u, v) / norm(cross(u, v));
}

}  // namespace delmesh::gen
