// The lens rule (src/delaunay/lens_rule.h) on hand-made subedges: the
// properties its split point must have, checked with angles computed here
// (atan2), independently of the rule's cotangent bounds.

#include "delaunay/lens_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace delmesh::detail {
namespace {

constexpr double kPi = std::numbers::pi;

// The angle at apex (ax, ay) between the directions to (x0, 0) and (x1, 0).
double apex_angle(double ax, double ay, double x0, double x1) {
  const double ux = x0 - ax, uy = -ay, vx = x1 - ax, vy = -ay;
  return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
}

// The piece [x0, x1] of the subedge is locally Delaunay against the apexes
// of its faces: opposite angles summing to at most pi (two faces), or one at
// most pi / 2 (a boundary edge).
bool piece_ld(const LensProblem& pr, double x0, double x1, double slack = 1e-9) {
  double sum = 0;
  int faces = 0;
  for (const SideGeom& f : pr.faces) {
    if (!f.present) continue;
    sum += apex_angle(f.ax, f.ay, x0, x1);
    ++faces;
  }
  return sum <= (faces == 2 ? kPi : kPi / 2) + slack;
}

bool halves_ld(const LensProblem& pr, double x, double slack = 1e-9) {
  return piece_ld(pr, 0, x, slack) && piece_ld(pr, x, pr.len, slack);
}

// Some point of the non-shell range keeps both halves locally Delaunay with
// room to spare (sampled; the rule's bounds are computed in floating point).
bool lens_nonempty(const LensProblem& pr) {
  const int n = 4000;
  for (int i = 1; i < n; ++i) {
    const double x = pr.len * (kEndMargin + (1 - 2 * kEndMargin) * i / n);
    if (halves_ld(pr, x, -1e-6)) return true;
  }
  return false;
}

SideGeom face(double ax, double ay) {
  SideGeom f;
  f.present = true;
  f.ax = ax;
  f.ay = ay;
  return f;
}

const auto no_across = [](int, bool) { return SideGeom{}; };

bool power_of_two(double r) { return r > 0 && std::exp2(std::round(std::log2(r))) == r; }

TEST(LensRule, SymmetricKiteIsSplitIntoTwoDelaunayHalves) {
  LensProblem pr;
  pr.faces = {face(0.5, 0.3), face(0.5, 0.3)};  // apex angles 118 degrees each
  ASSERT_FALSE(piece_ld(pr, 0, 1));
  const SplitChoice c = choose_split_point(pr, no_across);
  ASSERT_EQ(c.kind, SplitChoice::Kind::lens);
  EXPECT_GT(c.x, 0.0);
  EXPECT_LT(c.x, 1.0);
  EXPECT_TRUE(halves_ld(pr, c.x)) << c.x;
}

TEST(LensRule, PointInsideSubedgeAndHalvesDelaunayWhenLensIsNonEmpty) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ax(-0.3, 1.3), ay(0.02, 0.8);
  int nonempty = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    LensProblem pr;
    pr.len = trial % 2 ? 1.0 : 2.5;
    pr.faces = {face(pr.len * ax(rng), pr.len * ay(rng)), face(pr.len * ax(rng), pr.len * ay(rng))};
    if (trial % 5 == 0) pr.faces[1] = SideGeom{};  // a boundary subedge
    if (piece_ld(pr, 0, pr.len, 0)) continue;       // the rule is asked only for NLD subedges
    const SplitChoice c = choose_split_point(pr, no_across);
    ASSERT_EQ(c.kind, SplitChoice::Kind::lens);
    // Strictly inside, at least the end margin from both ends.
    EXPECT_GE(c.x, kEndMargin * pr.len);
    EXPECT_LE(c.x, (1 - kEndMargin) * pr.len);
    if (lens_nonempty(pr)) {
      ++nonempty;
      EXPECT_TRUE(halves_ld(pr, c.x)) << "trial " << trial << " x " << c.x;
    }
  }
  EXPECT_GT(nonempty, 100);  // the property was checked, not skipped
}

TEST(LensRule, SplitThatMustBreakANeighbourWaitsUnlessForced) {
  LensProblem pr;
  pr.faces = {face(0.5, 0.3), face(0.5, 0.3)};
  // The side [p, c] of the first face is a constraint whose other apex sees
  // it at nearly 180 degrees (cot -10): any new angle at x opposite it is too
  // large, wherever x is.
  pr.faces[0].at_p = {true, -10.0};
  pr.may_force = false;
  EXPECT_EQ(choose_split_point(pr, no_across).kind, SplitChoice::Kind::deferred);
  pr.may_force = true;
  int asked = 0;
  const auto across = [&](int, bool) {
    ++asked;
    return SideGeom{};
  };
  const SplitChoice c = choose_split_point(pr, across);
  ASSERT_EQ(c.kind, SplitChoice::Kind::lens);
  EXPECT_GT(c.x, 0.0);
  EXPECT_LT(c.x, 1.0);
  // The halves can still be kept; breaking the neighbour is what it costs.
  EXPECT_TRUE(halves_ld(pr, c.x));
  // The look-ahead asked for the face across the broken neighbour.
  EXPECT_GT(asked, 0);
}

TEST(LensRule, NearInputEndpointsOnlyShellPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ax(-0.2, 1.2), ay(0.05, 0.6), radius(0.05, 0.45);
  for (int trial = 0; trial < 2000; ++trial) {
    LensProblem pr;
    pr.len = trial % 3 ? 1.0 : 0.7;
    pr.faces = {face(pr.len * ax(rng), pr.len * ay(rng)), face(pr.len * ax(rng), pr.len * ay(rng))};
    if (piece_ld(pr, 0, pr.len, 0)) continue;
    pr.p_end = trial % 4 != 1;
    pr.q_end = trial % 4 != 2;
    pr.rp = pr.len * radius(rng);
    pr.rq = pr.len * radius(rng);
    const SplitChoice c = choose_split_point(pr, no_across);
    ASSERT_NE(c.kind, SplitChoice::Kind::deferred);
    // A shell point of an endpoint: a power of two from it, in the middle half.
    const bool shell_p = pr.p_end && power_of_two(c.x) && c.x > pr.len / 4 && c.x < 0.75 * pr.len;
    const bool shell_q = pr.q_end && power_of_two(pr.len - c.x) && c.x > pr.len / 4 &&
                         c.x < 0.75 * pr.len;
    if (c.on_shell) {
      EXPECT_TRUE(shell_p || shell_q) << c.x;
    } else {
      if (pr.p_end) {
        EXPECT_GE(c.x, pr.rp) << trial;
      }
      if (pr.q_end) {
        EXPECT_LE(c.x, pr.len - pr.rq) << trial;
      }
    }
  }
}

TEST(LensRule, ChoiceScalesWithTheUnit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ax(-0.2, 1.2), ay(0.05, 0.6);
  for (int trial = 0; trial < 500; ++trial) {
    LensProblem pr;
    pr.faces = {face(ax(rng), ay(rng)), face(ax(rng), ay(rng))};
    pr.faces[0].at_q = {true, 0.4};
    pr.p_end = true;
    pr.rp = 0.1;
    LensProblem big = pr;
    const double s = std::ldexp(1.0, 20);
    big.len *= s;
    big.rp *= s;
    for (SideGeom& f : big.faces) {
      f.ax *= s;
      f.ay *= s;
    }
    const SplitChoice a = choose_split_point(pr, no_across), b = choose_split_point(big, no_across);
    ASSERT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.on_shell, b.on_shell);
    EXPECT_DOUBLE_EQ(a.x * s, b.x);
  }
}

TEST(ShellRule, PowerOfTwoShellsAtInputEndpointsElseMidpoint) {
  for (const double len : {1.0, 0.3, 7.0, 1e-200, 1e200}) {
    const ShellChoice from_p = shell_rule_point(len, true, false);
    EXPECT_FALSE(from_p.midpoint);
    EXPECT_TRUE(power_of_two(from_p.x));
    EXPECT_GE(from_p.x, len / (2 * std::numbers::sqrt2) * (1 - 1e-15));
    EXPECT_LE(from_p.x, len / std::numbers::sqrt2 * (1 + 1e-15));
    const ShellChoice from_q = shell_rule_point(len, false, true);
    EXPECT_DOUBLE_EQ(len - from_q.x, from_p.x);
    const ShellChoice mid = shell_rule_point(len, false, false);
    EXPECT_TRUE(mid.midpoint);
    EXPECT_DOUBLE_EQ(mid.x, len / 2);
  }
}

}  // namespace
}  // namespace delmesh::detail
