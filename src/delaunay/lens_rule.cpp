// The lens rule (lens_rule.h): the candidates, their scores against the
// bounds that the halves and the constraint neighbours put on x, and the
// look-ahead that breaks ties between candidates that leave a neighbour
// behind.

#include "lens_rule.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace delmesh::detail {
namespace {

// Points tried across a cell of the arrangement: k / 8, k = 1..7.
constexpr int kCellSamples = 8;

// Root s of theta1(s) + theta2(s) = k, where theta_i = atan2(y_i, s - x_i)
// (y_i > 0) is the angle at (s, 0) between the direction to the origin side
// and apex i; the sum decreases from 2 pi to 0 over the real line, so there
// is one root for k in (0, 2 pi). k is given by (cos k, sin k); the caller
// handles k outside that range. No trigonometry: N(s) = sin(sum - k) r1 r2 is
// quadratic in s, and of its two roots the one with cos(sum - k) > 0 is the
// root (the other has sum = k +- pi).
double solve_angle_sum(double x1, double y1, double x2, double y2, double ck, double sk) {
  const double a = -sk;
  const double b = ck * (y1 + y2) + sk * (x1 + x2);
  const double c = -ck * (y1 * x2 + y2 * x1) - sk * (x1 * x2 - y1 * y2);
  double roots[2];
  int n = 0;
  if (std::abs(a) <= 1e-14 * (std::abs(b) + std::abs(c))) {
    if (b != 0) roots[n++] = -c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double qq = -0.5 * (b + std::copysign(sq, b));
      roots[n++] = qq / a;
      if (qq != 0) roots[n++] = c / qq;
    }
  }
  // cos(theta1 + theta2 - k) * r1 r2 at each root; r1 r2 > 0, so when one
  // root's is positive and the other's is not, that sign picks the root
  // without the two norms (the choice below makes the same one).
  auto scaled_cos = [&](double root) {
    const double u1 = root - x1, u2 = root - x2;
    return (u1 * u2 - y1 * y2) * ck + (y1 * u2 + u1 * y2) * sk;
  };
  if (n == 2) {
    const bool pos0 = scaled_cos(roots[0]) > 0, pos1 = scaled_cos(roots[1]) > 0;
    if (pos0 != pos1) return pos0 ? roots[0] : roots[1];
  }
  double best = std::numeric_limits<double>::quiet_NaN(), best_cos = -1e300;
  for (int i = 0; i < n; ++i) {
    const double u1 = roots[i] - x1, u2 = roots[i] - x2;
    const double r = norm2(u1, y1) * norm2(u2, y2);
    // cos(theta1 + theta2 - k) * r1 r2
    const double cs = (u1 * u2 - y1 * y2) * ck + (y1 * u2 + u1 * y2) * sk;
    if (cs / r > best_cos) {
      best_cos = cs / r;
      best = roots[i];
    }
  }
  return best;
}

struct Interval {
  double lo, hi;
  bool must;    // one of the two halves (else a neighbour)
  int side;     // neighbour: which face (0, 1)
  bool at_p;    // neighbour: the side at p (else at q)
};
using Intervals = std::array<Interval, 6>;

int lens_intervals(double len, const SideGeom& s0, const SideGeom& s1, Intervals& iv) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  int n = 0;
  if (s0.present && s1.present) {
    // cos and sin of the angles at p (a) and q (b) in the two faces.
    const double r0 = norm2(s0.ax, s0.ay), r1 = norm2(s1.ax, s1.ay);
    const double t0 = norm2(len - s0.ax, s0.ay), t1 = norm2(len - s1.ax, s1.ay);
    const double ca0 = s0.ax / r0, sa0 = s0.ay / r0, ca1 = s1.ax / r1, sa1 = s1.ay / r1;
    const double cb0 = (len - s0.ax) / t0, sb0 = s0.ay / t0;
    const double cb1 = (len - s1.ax) / t1, sb1 = s1.ay / t1;
    // [p, x] stays LD while theta_c + theta_d >= k1 = pi - a0 - a1; k1 <= 0
    // (sin k1 <= 0) means always. [x, q] needs the sum <= k2 = pi + b0 + b1;
    // k2 >= 2 pi (sin k2 >= 0) means always.
    const double ck1 = -(ca0 * ca1 - sa0 * sa1), sk1 = sa0 * ca1 + ca0 * sa1;
    const double ck2 = -(cb0 * cb1 - sb0 * sb1), sk2 = -(sb0 * cb1 + cb0 * sb1);
    const double hi = sk1 <= 0 ? inf : solve_angle_sum(s0.ax, s0.ay, s1.ax, s1.ay, ck1, sk1);
    const double lo = sk2 >= 0 ? -inf : solve_angle_sum(s0.ax, s0.ay, s1.ax, s1.ay, ck2, sk2);
    iv[n++] = {-inf, std::isnan(hi) ? inf : hi, true, -1, false};
    iv[n++] = {std::isnan(lo) ? -inf : lo, inf, true, -1, false};
  } else {
    const SideGeom& sd = s0.present ? s0 : s1;
    // [p, x] sees the apex at no more than 90 degrees: x <= ax + ay tan(A).
    iv[n++] = {-inf, sd.ax > 0 ? sd.ax + sd.ay * sd.ay / sd.ax : inf, true, -1, false};
    iv[n++] = {len - sd.ax > 0 ? sd.ax - sd.ay * sd.ay / (len - sd.ax) : -inf, inf, true, -1, false};
  }
  for (int k = 0; k < 2; ++k) {
    const SideGeom& sd = k == 0 ? s0 : s1;
    if (!sd.present) continue;
    // At p the angle at x must stay <= pi - gamma, at q >= gamma.
    if (sd.at_p.constraint) iv[n++] = {sd.ax - sd.ay * sd.at_p.cot_gamma, inf, false, k, true};
    if (sd.at_q.constraint) iv[n++] = {-inf, sd.ax + sd.ay * sd.at_q.cot_gamma, false, k, false};
  }
  return n;
}

bool inside(const Interval& i, double x) { return x >= i.lo && x <= i.hi; }

int score_at(const Intervals& iv, int n, double x) {
  int sc = 0;
  for (int i = 0; i < n; ++i)
    if (inside(iv[i], x)) sc += iv[i].must ? 8 : 1;
  return sc;
}

int full_score(const Intervals& iv, int n) {
  int sc = 0;
  for (int i = 0; i < n; ++i) sc += iv[i].must ? 8 : 1;
  return sc;
}

// The cells of the arrangement of the intervals' ends inside [lo, hi]: the
// sorted cut points, lo and hi included; returns their count (0 if the range
// is empty). The ends strictly inside are the only ones sorted.
using Cuts = std::array<double, 14>;
int cell_cuts(const Intervals& iv, int n, double lo, double hi, Cuts& cuts) {
  if (!(lo < hi)) return 0;
  int nc = 0;
  cuts[nc++] = lo;
  for (int i = 0; i < n; ++i) {
    if (iv[i].lo > lo && iv[i].lo < hi) cuts[nc++] = iv[i].lo;
    if (iv[i].hi > lo && iv[i].hi < hi) cuts[nc++] = iv[i].hi;
  }
  std::sort(cuts.begin() + 1, cuts.begin() + nc);
  cuts[nc++] = hi;
  return nc;
}

// Best score over the cells given by cell_cuts (-1 if there are none);
// best_x: the middle of the widest best cell.
int best_cell(const Intervals& iv, int n, const Cuts& cuts, int nc, double& best_x) {
  int best = -1;
  double best_width = -1;
  for (int i = 0; i + 1 < nc; ++i) {
    const double width = cuts[i + 1] - cuts[i];
    if (!(width > 0)) continue;
    const double mid = 0.5 * (cuts[i] + cuts[i + 1]);
    const int sc = score_at(iv, n, mid);
    if (sc > best || (sc == best && width > best_width)) {
      best = sc;
      best_width = width;
      best_x = mid;
    }
  }
  return best;
}

// Look-ahead: if the split at x leaves the neighbour `side` of face `s` (the
// side at p or q) not locally Delaunay, how many of that edge's own
// neighbours its best split would then violate. The part that does not
// depend on x is computed once.
struct Lookahead {
  double px = 0, lw = 0, ux = 0, uy = 0;  // the neighbour [P, C] in [p, q] coordinates
  SideGeom across;                        // the face across it, in its own frame
  const SideGeom* other = nullptr;        // the other face of [p, q]
  bool boundary_constraint = false;       // [P, x] is a boundary edge and counts
};

Lookahead make_lookahead(bool at_p, const SideGeom& s, const SideGeom& other, double len,
                         bool boundary_constraint, const SideGeom& across) {
  Lookahead la;
  la.px = at_p ? 0.0 : len;
  const double wx = s.ax - la.px, wy = s.ay;
  la.lw = norm2(wx, wy);
  la.ux = wx / la.lw;
  la.uy = wy / la.lw;
  la.other = &other;
  la.boundary_constraint = boundary_constraint;
  la.across = across;
  return la;
}

int lookahead_deficit(const Lookahead& la, double x) {
  SideGeom a;  // the new triangle (P, x, C) in the neighbour's frame
  a.present = true;
  a.ax = (x - la.px) * la.ux;
  a.ay = std::abs((x - la.px) * la.uy);
  // Its side [P, x] is a constraint (half of the split subedge); across it
  // lies the other face's apex, or the boundary.
  const SideGeom& o = *la.other;
  if (o.present) {
    const double e0x = la.px - o.ax, e0y = -o.ay, e1x = x - o.ax, e1y = -o.ay;
    const double cr = std::abs(e0x * e1y - e0y * e1x);
    if (cr > 0) a.at_p = {true, (e0x * e1x + e0y * e1y) / cr};
  } else if (la.boundary_constraint) {
    a.at_p = {true, 0.0};
  }
  Intervals iv;
  const int n = lens_intervals(la.lw, a, la.across, iv);
  const double lo = kEndMargin * la.lw, hi = (1 - kEndMargin) * la.lw;
  // Every interval met in one cell (the common case): nothing to pay. The
  // cells of the intersection have their middles inside every interval.
  double common_lo = lo, common_hi = hi;
  for (int i = 0; i < n; ++i) {
    common_lo = std::max(common_lo, iv[i].lo);
    common_hi = std::min(common_hi, iv[i].hi);
  }
  if (common_lo < common_hi) return 0;
  double bx = 0;
  Cuts cuts;
  const int ncut = cell_cuts(iv, n, lo, hi, cuts);
  const int best = best_cell(iv, n, cuts, ncut, bx);
  return best < 0 ? 8 : full_score(iv, n) - best;
}

// The candidates: isosceles points (at the distance of an apex from p or
// from q: the new edge to that apex is the base of an isosceles triangle),
// shell points of the input endpoints (they line up with the splits of the
// other edges there), and the middles of the cells. The best keeps both
// halves Delaunay if it can, then costs the least: each neighbour it leaves
// not Delaunay counts one split plus the neighbours that split will in turn
// leave (one step of look-ahead); ties go to isosceles, shell, middle, in
// that order, which measured best (docs/design.md).
class LensChooser {
 public:
  LensChooser(const LensProblem& pr, AcrossFace across) : pr_(pr), across_(across) {
    n_ = lens_intervals(pr.len, pr.faces[0], pr.faces[1], iv_);
  }
  SplitChoice choose();

 private:
  struct Candidate {
    double x;
    int type;  // 0 isosceles, 1 shell, 2 middle of the widest best cell, 3 other cell
  };
  struct Cell {
    double lo, hi;
  };
  void gather_candidates();
  void score_candidates();
  const Lookahead& look(int i);
  int cost_at(double x, int bound);
  [[nodiscard]] bool eligible(int c) const {
    return must_[c] == max_must_ && violated_[c] <= min_violated_ + 1;
  }
  int pick_cheapest();
  void sample_cells(int& best_i, int& best_cost);

  const LensProblem& pr_;
  AcrossFace across_;
  Intervals iv_;
  int n_ = 0;
  double lo_ = 0, hi_ = 0;
  double best_x_ = 0;  // the middle of the widest best cell
  Cuts cuts_;
  int ncut_ = 0;
  std::array<Candidate, 24> cands_;
  std::array<Cell, 24> cell_of_;  // a type-3 candidate's cell (set with it; no zeroing)
  int nc_ = 0;
  std::array<int, 24> must_{}, violated_{};  // per candidate: halves kept, neighbours violated
  int max_must_ = -1, min_violated_ = 0;
  std::array<std::optional<Lookahead>, 6> looks_;  // unset: no zeroing of six
};

void LensChooser::gather_candidates() {
  const double len = pr_.len;
  // Where a non-shell point may go (docs/design.md): at least len / 128 from
  // both ends (any fixed fraction keeps the termination argument), and away
  // from the input endpoints.
  lo_ = kEndMargin * len, hi_ = (1 - kEndMargin) * len;
  if (pr_.p_end) lo_ = std::max(lo_, pr_.rp);
  if (pr_.q_end) hi_ = std::min(hi_, len - pr_.rq);
  // Shell points of the input endpoints of this subedge.
  std::array<double, 4> shells;
  int ns = 0;
  auto add_shells = [&](bool from_p) {
    const double a = 0.25 * len * (1 + 1e-9), b = 0.75 * len * (1 - 1e-9);
    for (double r = std::exp2(std::ceil(std::log2(a))); r < b && ns < 4; r *= 2)
      shells[ns++] = from_p ? r : len - r;
  };
  if (pr_.p_end) add_shells(true);
  if (pr_.q_end) add_shells(false);

  // Best cell of the arrangement of interval endpoints inside [lo, hi].
  best_x_ = 0.5 * len;
  ncut_ = cell_cuts(iv_, n_, lo_, hi_, cuts_);
  const int best_score = best_cell(iv_, n_, cuts_, ncut_, best_x_);
  for (const SideGeom* sd : {&pr_.faces[0], &pr_.faces[1]}) {
    if (!sd->present) continue;
    for (const double x : {norm2(sd->ax, sd->ay), len - norm2(len - sd->ax, sd->ay)})
      if (x > lo_ && x < hi_) cands_[nc_++] = {x, 0};
  }
  for (int i = 0; i < ns; ++i) cands_[nc_++] = {shells[i], 1};
  if (best_score >= 0) cands_[nc_++] = {best_x_, 2};
  // Every cell's middle: the look-ahead may prefer another cell.
  for (int i = 0; i + 1 < ncut_ && nc_ < 24; ++i)
    if (cuts_[i + 1] > cuts_[i]) {
      cell_of_[nc_] = {cuts_[i], cuts_[i + 1]};
      cands_[nc_++] = {0.5 * (cuts_[i] + cuts_[i + 1]), 3};
    }
}

// Halves kept and neighbours violated, per candidate.
void LensChooser::score_candidates() {
  for (int c = 0; c < nc_; ++c) {
    for (int i = 0; i < n_; ++i) {
      if (iv_[i].must) {
        must_[c] += inside(iv_[i], cands_[c].x);
      } else {
        violated_[c] += !inside(iv_[i], cands_[c].x);
      }
    }
    max_must_ = std::max(max_must_, must_[c]);
  }
  min_violated_ = n_;
  for (int c = 0; c < nc_; ++c)
    if (must_[c] == max_must_) min_violated_ = std::min(min_violated_, violated_[c]);
}

// Neighbour i's look-ahead, prepared when a candidate first needs it.
const Lookahead& LensChooser::look(int i) {
  if (!looks_[i]) {
    const int face = iv_[i].side;
    const SideGeom& sd = pr_.faces[face];
    const SideGeom& other = pr_.faces[1 - face];
    looks_[i] = make_lookahead(iv_[i].at_p, sd, other, pr_.len, pr_.boundary_constraint,
                               across_(face, iv_[i].at_p));
  }
  return *looks_[i];
}

// The cost of splitting at x, or some value above `bound` once it exceeds it.
// Unit: a quarter split; a violated neighbour costs one split plus two per
// neighbour its own best split would violate (weights measured on the
// reference meshes), with look-ahead only where every candidate leaves a
// neighbour behind.
int LensChooser::cost_at(double x, int bound) {
  int cost = 0;
  for (int i = 0; i < n_ && cost <= bound; ++i) {
    if (iv_[i].must || inside(iv_[i], x)) continue;
    cost += 4;
    if (min_violated_ > 0) cost += 8 * lookahead_deficit(look(i), x);
  }
  return cost;
}

// The eligible candidate of least cost (ties: by type, then nearest the
// middle of the widest best cell), or -1.
int LensChooser::pick_cheapest() {
  // A candidate that violates the fewest neighbours bounds the best cost:
  // one whose violations alone cost more cannot win, and is skipped without
  // its look-aheads (the choice is the same as with every cost computed).
  int first_min = -1;
  for (int c = 0; c < nc_ && first_min < 0; ++c)
    if (eligible(c) && violated_[c] == min_violated_) first_min = c;
  const int bound =
      first_min < 0 ? 0 : cost_at(cands_[first_min].x, std::numeric_limits<int>::max());
  int best_i = -1, best_cost = 0;
  for (int c = 0; c < nc_; ++c) {
    if (!eligible(c) || 4 * violated_[c] > bound) continue;
    const int cost = c == first_min ? bound : cost_at(cands_[c].x, best_i < 0 ? bound : best_cost);
    if (cost > bound) continue;  // cannot win: first_min costs less
    const bool better =
        best_i < 0 || cost < best_cost ||
        (cost == best_cost &&
         (cands_[c].type < cands_[best_i].type ||
          (cands_[c].type == cands_[best_i].type &&
           std::abs(cands_[c].x - best_x_) < std::abs(cands_[best_i].x - best_x_))));
    if (better) {
      best_i = c;
      best_cost = cost;
    }
  }
  if (best_i >= 0 && best_cost > 0 && min_violated_ > 0) sample_cells(best_i, best_cost);
  return best_i;
}

// Inside a cell the halves and neighbours kept are the same, but the
// look-ahead is not: the points k/8 of the way across a cell whose
// violations leave room are tried too, and one wins only by costing less
// (docs/design.md).
void LensChooser::sample_cells(int& best_i, int& best_cost) {
  double best_xx = cands_[best_i].x;
  int best_c = best_i;
  for (int c = 0; c < nc_; ++c) {
    if (cands_[c].type != 3 || !eligible(c) || 4 * violated_[c] >= best_cost) continue;
    const auto [cl, cr] = cell_of_[c];
    for (int k = 1; k < kCellSamples; ++k) {
      if (2 * k == kCellSamples) continue;  // the middle
      const double x = cl + (cr - cl) * (static_cast<double>(k) / kCellSamples);
      const int cost = cost_at(x, best_cost - 1);
      if (cost < best_cost) {
        best_cost = cost;
        best_xx = x;
        best_c = c;
      }
    }
  }
  best_i = best_c;
  cands_[best_i].x = best_xx;
}

SplitChoice LensChooser::choose() {
  gather_candidates();
  score_candidates();
  // A split that must leave a neighbour behind (every candidate kept does)
  // waits until no other split is left (docs/design.md, "Forced splits
  // last"); decided before the look-ahead, which it alone needs.
  if (nc_ > 0 && min_violated_ > 0 && !pr_.may_force) return {};
  const int best = pick_cheapest();
  if (best >= 0) return {SplitChoice::Kind::lens, cands_[best].x, cands_[best].type == 1};
  // Nothing allowed off the shells and no shell inside the middle half
  // (cannot happen: an endpoint subedge always has one); the shell rule.
  const double len = pr_.len;
  return {SplitChoice::Kind::shell, pr_.p_end ? shell_radius(len) : len - shell_radius(len),
          true};
}

}  // namespace

SplitChoice choose_split_point(const LensProblem& problem, AcrossFace across) {
  return LensChooser(problem, across).choose();
}

}  // namespace delmesh::detail
