// Lawson flips on edge lengths. The flip decision is exact with respect to the
// metric of the input positions wherever the input triangulation still stands:
// an edge whose two triangles are made of input edges is decided by the
// extrinsic predicate on the positions (the intrinsic cot formula on exact
// squared lengths is the same real number as dot / |cross| on the positions).
// Elsewhere it is the exact predicate on the stored doubles,
// delaunay_sign_from_lengths (geometry/predicates.h); new lengths are rounded.
// In the flip loop both sit behind one filter on the stored lengths whose
// certificate holds for either reading (length_filter below).

#include "delmesh/intrinsic/intrinsic_delaunay.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdint>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"
#include "geometry/filter.h"
#include "geometry/power_scale.h"

namespace delmesh {
namespace {

// The lengths of one triangle seen from one of its halfedges h: l0 = |h|,
// l1 = |next(h)|, l2 = |next(next(h))|. The corner opposite h is between the
// sides l1 and l2.
struct Corner {
  double l0, l1, l2;
};
Corner corner(const HalfedgeMesh& m, const EdgeData<double>& len, Halfedge h) {
  const Halfedge h1 = m.next(h);
  const Halfedge h2 = m.next(h1);
  return {len[HalfedgeMesh::edge(h)], len[HalfedgeMesh::edge(h1)], len[HalfedgeMesh::edge(h2)]};
}

// 2^k, for |k| <= 1000 (a normal double).
double pow2(int k) { return std::bit_cast<double>(static_cast<std::uint64_t>(1023 + k) << 52); }

// x 2^k, the same double as std::ldexp(x, k) (both are the correctly rounded
// product), by one multiplication while 2^k is a normal double.
double scale_by(double x, int k) { return k < -1000 || k > 1000 ? std::ldexp(x, k) : x * pow2(k); }

// Kahan's product of four sums, a >= b >= c: 16 area^2.
double heron_product(double a, double b, double c) {
  return (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
}

// Area from three side lengths, Kahan's arrangement of Heron's formula
// (stable for needle-like triangles); 0 if the sides violate the triangle
// inequality.
// The sides are scaled to at most 1 first (exactly, by a power of two), so
// that the product of four sums neither overflows nor underflows. With the
// largest side in [2^-100, 2^100] and a product of at least 2^-596, every
// intermediate is a normal double with and without that scaling, which then
// changes no bit of the result and is skipped.
[[gnu::always_inline]] inline double heron(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  if (a >= 0x1p-100 && a <= 0x1p100) {
    const double p = heron_product(a, b, c);
    if (p >= 0x1p-596) return 0.25 * std::sqrt(p);
  }
  const int e = detail::scale_exponent({a, b, c});
  const double p = heron_product(scale_by(a, -e), scale_by(b, -e), scale_by(c, -e));
  return p > 0 ? scale_by(0.25 * std::sqrt(p), 2 * e) : 0.0;
}

// `l` clamped to the lengths for which a side l makes triangles with both
// (b1, c1) and (b2, c2); NaN when there is no such length (the two old
// faces' rounded lengths fit no quad: a needle of the input).
double within_triangle_bounds(double l, double b1, double c1, double b2, double c2) {
  const double lo = std::max(std::abs(b1 - c1), std::abs(b2 - c2));
  const double hi = std::min(b1 + c1, b2 + c2);
  if (!(lo <= hi)) return std::numeric_limits<double>::quiet_NaN();
  return std::min(std::max(l, lo), hi);
}

// Length of the edge [c, d] that replaces interior edge e = [a, b], from the
// two triangles (a, b, c) and (b, a, d) unfolded into the plane with a at the
// origin and b on the positive x axis, c above and d below.
double flipped_length(double lab, double lbc, double lca, double lad, double ldb) {
  // With every side in [2^-100, 2^100] every intermediate below is a normal
  // double; otherwise the sides are first scaled by 2^-s (exactly) to put
  // the largest in [1/2, 1), which changes no bit where both ways are normal
  // (docs/design.md, "The intrinsic flip loop at its floor").
  // On the bits: positive doubles order as integers, NaN and negative
  // values above +infinity.
  const std::uint64_t bits[] = {std::bit_cast<std::uint64_t>(lab), std::bit_cast<std::uint64_t>(lbc),
                                std::bit_cast<std::uint64_t>(lca), std::bit_cast<std::uint64_t>(lad),
                                std::bit_cast<std::uint64_t>(ldb)};
  const std::uint64_t lo = std::min({bits[0], bits[1], bits[2], bits[3], bits[4]});
  const std::uint64_t hi = std::max({bits[0], bits[1], bits[2], bits[3], bits[4]});
  const bool unscaled =
      lo >= std::bit_cast<std::uint64_t>(0x1p-100) && hi <= std::bit_cast<std::uint64_t>(0x1p100);
  int s = 0;
  if (!unscaled) {
    s = detail::scale_exponent({lab, lbc, lca, lad, ldb});
    for (double* l : {&lab, &lbc, &lca, &lad, &ldb}) *l = scale_by(*l, -s);
  }
  // c = (cx, cy) and d = (dx, dy) with cx - dx = n / (2 ab), the ab^2 of
  // the two cosine laws cancelling exactly in n, and cy - dy = h / (2 ab),
  // h = 4 (area(a, b, c) + area(b, a, d)): one division, no hypot (whose
  // care is for squares that overflow or lose their digits, which these
  // reach only below 2^-900). n pairs the sides from a and those from b:
  // where c and d nearly coincide they nearly agree, and their differences
  // are exact; (ca^2 - bc^2) - (ad^2 - db^2) rounded to 0 there.
  const double n = (lca - lad) * (lca + lad) - (lbc - ldb) * (lbc + ldb);
  const double h = 4 * (heron(lab, lbc, lca) + heron(lab, lad, ldb));
  const double sq = n * n + h * h;
  const double l = (sq >= 0x1p-900 ? std::sqrt(sq) : std::hypot(n, h)) / (2 * lab);
  return unscaled ? l : scale_by(l, s);
}

// The predicate of intrinsic_delaunay_sign(tri, e) for an interior edge, the
// quad's halfedges gathered once: h = a -> b in (a, b, c), t = b -> a in
// (b, a, d). If all five edges are input edges, both triangles have exactly the
// metric of the positions, and the extrinsic predicate decides on them.
Sign quad_sign(const IntrinsicTriangulation& tri, Edge e) {
  const HalfedgeMesh& m = tri.mesh;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge h1 = m.next(h), h2 = m.next(h1);
  const Halfedge t = HalfedgeMesh::twin(h);
  const Halfedge t1 = m.next(t), t2 = m.next(t1);
  const Edge e1 = HalfedgeMesh::edge(h1), e2 = HalfedgeMesh::edge(h2);
  const Edge f1 = HalfedgeMesh::edge(t1), f2 = HalfedgeMesh::edge(t2);
  const EdgeData<char>& input = tri.is_input_edge;
  if (input.size() != 0 && input[e] && input[e1] && input[e2] && input[f1] && input[f2]) {
    const Positions& pos = tri.positions;
    return delaunay_sign(pos[m.tip(h2)], pos[m.tip(h)], pos[m.tip(h1)], pos[m.tip(t1)]);
  }
  const EdgeData<double>& len = tri.lengths;
  return delaunay_sign_from_lengths(len[e], len[e1], len[e2], len[f1], len[f2]);
}

}  // namespace

EdgeData<double> edge_lengths(const HalfedgeMesh& mesh, const Positions& positions) {
  validate_position_count(mesh, positions);
  const auto n = static_cast<std::uint32_t>(mesh.num_edges());
  std::vector<double> len(n);
  const Vec3* const pos = positions.raw().data();
  // edge_length() without a call per edge: the same expression, and the
  // function itself, after, for the rare squares it scales. With the call in
  // the loop the loop reloaded its pointers and constants for every edge.
  const auto scaled = [](double sq) { return !(sq > 1e-290 && sq < 1e290); };
  const auto squared_length = [&](std::uint32_t i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i));
    return (pos[mesh.tip(h).idx()] - pos[mesh.tail(h).idx()]).squaredNorm();
  };
  bool any = false;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double sq = squared_length(i);
    len[i] = Eigen::numext::sqrt(sq);
    any |= scaled(sq);
  }
  if (any) [[unlikely]] {
    for (std::uint32_t i = 0; i < n; ++i)
      if (scaled(squared_length(i))) len[i] = edge_length(mesh, positions, Edge(i));
  }
  return EdgeData<double>(std::move(len));
}

Sign intrinsic_delaunay_sign(const HalfedgeMesh& mesh, const EdgeData<double>& lengths, Edge e) {
  if (mesh.is_boundary(e)) return Sign::positive;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Corner c1 = corner(mesh, lengths, h), c2 = corner(mesh, lengths, HalfedgeMesh::twin(h));
  return delaunay_sign_from_lengths(c1.l0, c1.l1, c1.l2, c2.l1, c2.l2);
}

Sign intrinsic_delaunay_sign(const IntrinsicTriangulation& tri, Edge e) {
  // An input quad is decided on the positions, not on the rounded square roots
  // stored as lengths: an exact cocircular tie of the input stays a tie.
  if (tri.mesh.is_boundary(e)) return Sign::positive;
  return quad_sign(tri, e);
}

namespace {

// The sizes the flip loop relies on, checked at the API edge like the
// position count of the (mesh, positions) overload.
void validate_triangulation(const IntrinsicTriangulation& tri) {
  const HalfedgeMesh& m = tri.mesh;
  if (tri.lengths.size() != m.num_edges())
    throw InputError(fmt::format("{} lengths for {} edges", tri.lengths.size(), m.num_edges()));
  if (tri.positions.size() != 0) validate_position_count(m, tri.positions);
  if (tri.is_input_edge.size() == 0) return;
  if (tri.is_input_edge.size() != m.num_edges())
    throw InputError(fmt::format("{} input-edge marks for {} edges", tri.is_input_edge.size(),
                                 m.num_edges()));
  if (tri.positions.size() == 0)
    throw InputError("input-edge marks without positions");
}

// True if every input edge's stored length is the one edge_lengths() takes
// from the positions, the condition under which length_filter() may decide
// an input quad.
bool lengths_from_positions(const IntrinsicTriangulation& tri) {
  if (tri.is_input_edge.size() == 0) return true;
  for (std::uint32_t i = 0; i < tri.mesh.num_edges(); ++i) {
    const Edge e(i);
    if (tri.is_input_edge[e] && tri.lengths[e] != edge_length(tri.mesh, tri.positions, e))
      return false;
  }
  return true;
}

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double>(t1 - t0).count();
}

// What the flip loop knows of an edge. A recorded sign (delaunay, tie, nld)
// stays the predicate's answer until the edge's quad changes: its two faces,
// the five lengths and input marks on them. Only a flip changes quads, those
// of the flipped edge, which the loop decides at once, and of the four sides,
// which it queues. So every edge not queued has the sign a full exact scan
// would find, and the final check evaluates the predicate only on edges still
// queued when max_flips stops the loop (docs/design.md, "The intrinsic flip
// loop at its floor").
enum EdgeState : std::uint8_t { kDelaunay, kTie, kNld, kQueued, kBoundary };

EdgeState state_of(Sign s) {
  return s == Sign::negative ? kNld : (s == Sign::zero ? kTie : kDelaunay);
}

// The quad of interior edge e = [a, b]: h = a -> b in (a, b, c), t = b -> a
// in (b, a, d), and the lengths of e, [b, c], [c, a], [a, d], [d, b].
struct Quad {
  Halfedge h, h1, h2, t, t1, t2;
  double ab, bc, ca, ad, db;
};
[[gnu::always_inline]] inline Quad gather(const HalfedgeMesh& m, const EdgeData<double>& len, Edge e) {
  Quad q;
  q.h = HalfedgeMesh::halfedge(e, 0);
  q.t = HalfedgeMesh::twin(q.h);
  q.h1 = m.next(q.h);
  q.h2 = m.next(q.h1);
  q.t1 = m.next(q.t);
  q.t2 = m.next(q.t1);
  q.ab = len[e];
  q.bc = len[HalfedgeMesh::edge(q.h1)];
  q.ca = len[HalfedgeMesh::edge(q.h2)];
  q.ad = len[HalfedgeMesh::edge(q.t1)];
  q.db = len[HalfedgeMesh::edge(q.t2)];
  return q;
}

// Filter of the flip decision on the quad's five stored lengths: +1 or -1
// when the rounded evaluation certifies the sign of cot(alpha) + cot(beta),
// 0 when it cannot (then the exact predicate decides). Certified for two
// readings of the lengths at once: the stored doubles themselves (what
// delaunay_sign_from_lengths decides) and, for an input quad, the exact
// squared distances between the positions they were rounded from (what
// delaunay_sign decides): such a stored length l = fl(sqrt(fl(|p - q|^2)))
// gives fl(l * l) within gamma_8 (8 eps, relative) of the exact square.
// The bounds are those of lengths_sign (predicates.cpp: 4, 16, 32 eps on d,
// Q, E) plus that perturbation (d is of degree 1 in the squares, Q of degree
// 2, E of degree 4: 8, 16, 32 eps more), rounded up: 32, 64, 128 eps of the
// same expressions on absolute values. For d, an absolute 2^-1000 more covers
// squares that underflow, and a bound that overflows (or NaN) certifies
// nothing; Q and E are evaluated only with sums of squares in [1e-60, 1e60],
// where nothing overflows and a certified d or Q is above 1e-140, so the terms
// of E are normal doubles. A certified sign is never a tie.
// The first stage: the signs of d1 and d2, with r an error bound of both.
struct FirstStage {
  double x1, y1, x2, y2, d1, d2, a1, a2, r;
  FirstStage(double ab, double bc, double ca, double ad, double db) {
    constexpr double kUnderflow = 0x1p-1000;
    const double z = ab * ab;
    x1 = bc * bc, y1 = ca * ca, x2 = ad * ad, y2 = db * db;
    const double s1 = x1 + y1, s2 = x2 + y2;
    d1 = s1 - z, d2 = s2 - z;
    a1 = s1 + z, a2 = s2 + z;
    // One bound for both: rounding is monotone, so it is at least each
    // 32 eps a + 2^-1000 (what it certifies, those certify).
    r = 32 * detail::kEps * (s1 + s2 + z) + kUnderflow;
  }
};

// The second stage, when the signs of d1 and d2 differ or one is below its
// bound: the sign of d1 sqrt(Q2) + d2 sqrt(Q1), Q = 4xy - d^2 = 16 area^2
// (error below 64 eps (4xy + a^2)). Mixed signs are common (one obtuse
// angle) and stay inline; the near-right angle is rare and out of line.
[[gnu::noinline]] int near_right_angle(double ab, double bc, double ca, double ad, double db);

[[gnu::always_inline]] inline int second_stage(const FirstStage& f, const Quad& q) {
  using detail::kEps;
  constexpr double lo = 1e-60, hi = 1e60;
  const bool sure1 = std::abs(f.d1) > f.r, sure2 = std::abs(f.d2) > f.r;
  if (!(sure1 && sure2)) return near_right_angle(q.ab, q.bc, q.ca, q.ad, q.db);
  // Mixed signs, both triangles certainly non-degenerate.
  if (!(f.a1 >= lo && f.a1 <= hi && f.a2 >= lo && f.a2 <= hi)) return 0;
  const double q1 = 4 * f.x1 * f.y1 - f.d1 * f.d1, q2 = 4 * f.x2 * f.y2 - f.d2 * f.d2;
  const double b1 = 4 * f.x1 * f.y1 + f.a1 * f.a1, b2 = 4 * f.x2 * f.y2 + f.a2 * f.a2;
  if (!(q1 > 64 * kEps * b1 && q2 > 64 * kEps * b2)) return 0;
  const double e = f.d1 * f.d1 * q2 - f.d2 * f.d2 * q1;
  const double eabs = f.a1 * f.a1 * b2 + f.a2 * f.a2 * b1;
  if (!(std::abs(e) > 128 * kEps * eabs)) return 0;
  return (e > 0) == (f.d1 > 0) ? 1 : -1;
}

// The first stage recomputed (from registers) rather than stored for it.
int near_right_angle(double ab, double bc, double ca, double ad, double db) {
  using detail::kEps;
  const FirstStage f(ab, bc, ca, ad, db);
  constexpr double lo = 1e-60, hi = 1e60;
  if (!(f.a1 >= lo && f.a1 <= hi && f.a2 >= lo && f.a2 <= hi)) return 0;
  const double q1 = 4 * f.x1 * f.y1 - f.d1 * f.d1, q2 = 4 * f.x2 * f.y2 - f.d2 * f.d2;
  const double b1 = 4 * f.x1 * f.y1 + f.a1 * f.a1, b2 = 4 * f.x2 * f.y2 + f.a2 * f.a2;
  const bool sure1 = std::abs(f.d1) > f.r, sure2 = std::abs(f.d2) > f.r;
  if (sure1 == sure2) return 0;  // both below the bound (both certain: not here)
  // One angle within rounding of 90 degrees (u), the other (c) certain: the
  // sign is c's if |D_u| sqrt(Q_c) < |D_c| sqrt(Q_u) for the exact values,
  // which the bounds |D_u| <= |d_u| + r, |D_c| >= |d_c| - r and Q within
  // 64 eps b ensure, with 16 eps for the rounding of the two sides.
  const double du = sure1 ? f.d2 : f.d1, dc = sure1 ? f.d1 : f.d2;
  const double qu = sure1 ? q2 : q1, bu = sure1 ? b2 : b1;
  const double qc = sure1 ? q1 : q2, bcert = sure1 ? b1 : b2;
  const double qu_low = qu - 64 * kEps * bu, qc_high = qc + 64 * kEps * bcert;
  if (!(qu_low > 0)) return 0;
  const double mu = std::abs(du) + f.r, mc = std::abs(dc) - f.r;
  if (!(mu * mu * qc_high * (1 + 16 * kEps) < mc * mc * qu_low * (1 - 16 * kEps))) return 0;
  return dc > 0 ? 1 : -1;
}

[[gnu::always_inline]] inline int length_filter(const Quad& q) {
  const FirstStage f(q.ab, q.bc, q.ca, q.ad, q.db);
  if (f.d1 > f.r && f.d2 > f.r) return 1;     // both opposite angles acute
  if (-f.d1 > f.r && -f.d2 > f.r) return -1;  // both obtuse
  return second_stage(f, q);
}

// The flip decision: the filter, or the exact predicate of quad_sign when it
// cannot tell or the input lengths are not the positions' (then an input
// quad is decided on the positions alone). Same answer as
// intrinsic_delaunay_sign(tri, e).
[[gnu::always_inline]] inline Sign loop_sign(const IntrinsicTriangulation& tri, bool use_filter,
                                             Edge e, const Quad& q) {
  if (use_filter) {
    const int f = length_filter(q);
    if (f != 0) return f > 0 ? Sign::positive : Sign::negative;
  }
  return quad_sign(tri, e);
}

// The length to store for a flip's new edge whose rounded length l makes it
// NLD on the stored lengths (a quad within rounding of cocircular, e.g. four
// points of a parabola; flipping it again would only flip it back), and its
// sign: the largest double of [max(lo, l - 2B), l) for which the new edge is
// Delaunay or a tie by the exact predicate, lo the clamp's lower bound and B
// the error bound of flipped_length (8 (big / ab) big + 16 l, in units of
// 2^-53; test NewLengthIsTheExactOneWithinItsRoundingBound). The old edge was
// NLD, so at the exact length L of the new one (of the same stored lengths)
// the new edge is strictly Delaunay; its cot sum falls as its length grows,
// so every length up to some L+ > L is Delaunay, and the largest such double
// below l is no farther from L than l is (plus an ulp), within the window.
// l itself when no length in the window is Delaunay (an input quad decided
// on the positions, whose stored lengths may disagree): then the edge stays
// NLD, as before. Bisection on the doubles' bits; out of line, rare. The
// lengths come by value: with the quad by reference, the loop kept every
// quad on the stack, 14 instructions more an edge (horse.ply +7 %).
struct NewLength {
  double length;
  Sign sign;
};
[[gnu::noinline, gnu::cold]] NewLength delaunay_side_length(double ab, double bc, double ca,
                                                            double ad, double db, double l) {
  const auto sign = [&](double x) { return delaunay_sign_from_lengths(x, db, bc, ca, ad); };
  const double big = std::max({ab, bc, ca, ad, db});
  const double bound = 0x1p-53 * (8 * (big / ab) * big + 16 * l) + 0x1p-1074;
  const double lo = std::max({std::abs(db - bc), std::abs(ca - ad), l - 2 * bound, 0x1p-1074});
  if (!(lo < l)) return {l, Sign::negative};
  const Sign at_lo = sign(lo);
  if (at_lo == Sign::negative) return {l, Sign::negative};
  // Positive doubles order as their bits: good is Delaunay, bad is not.
  auto good = std::bit_cast<std::uint64_t>(lo), bad = std::bit_cast<std::uint64_t>(l);
  Sign good_sign = at_lo;
  while (bad - good > 1) {
    const std::uint64_t mid = good + (bad - good) / 2;
    const Sign s = sign(std::bit_cast<double>(mid));
    if (s == Sign::negative) {
      bad = mid;
    } else {
      good = mid, good_sign = s;
    }
  }
  return {std::bit_cast<double>(good), good_sign};
}

// The flip loop, on a triangulation the report takes over (moved, not copied).
// `start` is when the caller began (copies and lengths count as set-up);
// `filter_input_quads` is lengths_from_positions(input).
IntrinsicReport lawson_flips(IntrinsicTriangulation input, const IntrinsicOptions& options,
                             Clock::time_point start, bool filter_input_quads) {
  IntrinsicReport report;
  report.triangulation = std::move(input);
  IntrinsicTriangulation& tri = report.triangulation;
  HalfedgeMesh& m = tri.mesh;
  EdgeData<double>& len = tri.lengths;
  DELMESH_ASSERT(len.size() == m.num_edges());
  DELMESH_ASSERT(tri.is_input_edge.size() == 0 || (tri.is_input_edge.size() == m.num_edges() &&
                                                   tri.positions.size() == m.num_vertices()));
  const auto n = static_cast<std::uint32_t>(m.num_edges());
  const std::size_t max_flips = options.max_flips > 0 ? options.max_flips : 1'000'000 + 100 * n;

  // FIFO of edges to test, a ring of capacity n: an edge is queued at most
  // once at a time (state kQueued).
  std::vector<std::uint32_t> ring(n);
  // An enum, not a char type: a store to a char may alias every array, so
  // each would make the loop reload their addresses.
  std::vector<EdgeState> state(n);
  std::uint32_t head = 0, size = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (m.is_boundary(Edge(i))) {
      state[i] = kBoundary;
    } else {
      state[i] = kQueued;
      ring[size++] = i;
    }
  }
  const bool use_filter = filter_input_quads || tri.is_input_edge.size() == 0;
  const Clock::time_point loop_start = Clock::now();
  report.seconds_setup = seconds_between(start, loop_start);

  while (size > 0) {
    const Edge e(ring[head]);
    if (++head == n) head = 0;
    --size;
    const Quad q = gather(m, len, e);
    const Sign s = loop_sign(tri, use_filter, e, q);
    state[e.idx()] = state_of(s);
    if (s != Sign::negative) continue;
    // A self-folded edge (both sides in one face) cannot be flipped; it is
    // Delaunay anyway in exact arithmetic (its opposite angles are two
    // corners of one triangle), so this needs rounded or degenerate lengths.
    if (m.face(q.h) == m.face(q.t)) {
      ++report.unflippable;
      continue;
    }
    if (report.flips >= max_flips) {
      report.status = IntrinsicStatus::max_flips_reached;
      break;
    }
    // On needles the unfolding cancels (its error grows as max^2 / ab), and
    // the new side can leave the lengths for which both new faces, (c, d, b)
    // and (d, c, a), are triangles; the exact length lies in that interval,
    // so it is clamped into it and the metric stays one.
    const double new_length = within_triangle_bounds(flipped_length(q.ab, q.bc, q.ca, q.ad, q.db),
                                                     q.db, q.bc, q.ca, q.ad);
    if (!(new_length > 0.0) || !std::isfinite(new_length)) {  // degenerate input, or no quad
      ++report.unflippable;
      continue;
    }
    // The new edge [c, d] (faces (c, d, b) and (d, c, a)) is no input edge,
    // so it is decided on its stored lengths: the filter, which is certified
    // for them whatever use_filter says, or delaunay_sign_from_lengths.
    // Everything before the flip, so that nothing of the quad lives across
    // the call (with the quad live, the loop spilled it on every edge).
    Quad flipped;
    flipped.ab = new_length, flipped.bc = q.db, flipped.ca = q.bc, flipped.ad = q.ca,
    flipped.db = q.ad;
    const int certain = length_filter(flipped);
    NewLength settled{new_length, certain > 0 ? Sign::positive : Sign::negative};
    if (certain == 0) settled.sign = delaunay_sign_from_lengths(new_length, q.db, q.bc, q.ca, q.ad);
    if (settled.sign == Sign::negative) [[unlikely]]
      settled = delaunay_side_length(q.ab, q.bc, q.ca, q.ad, q.db, new_length);
    len[e] = settled.length;
    state[e.idx()] = state_of(settled.sign);
    // The new edge is known by its rounded length only.
    if (tri.is_input_edge.size() != 0) tri.is_input_edge[e] = 0;
    ++report.flips;
    m.flip_unchecked(e);
    // The four sides of the quad may have lost their Delaunay property. In
    // the order of the new faces, next(h), next(next(h)), next(t),
    // next(next(t)) (h = c -> d, t = d -> c): the order decides which flips
    // the run makes.
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const Halfedge h1 = m.next(h), t1 = m.next(t);
    for (const Halfedge side : {h1, m.next(h1), t1, m.next(t1)}) {
      const std::uint32_t x = HalfedgeMesh::edge(side).idx();
      if (state[x] >= kQueued) continue;  // queued already, or boundary
      state[x] = kQueued;
      std::uint32_t slot = head + size++;
      if (slot >= n) slot -= n;
      ring[slot] = x;
    }
  }
  const Clock::time_point loop_end = Clock::now();
  report.seconds_flips = seconds_between(loop_start, loop_end);

  // The final exact check: recorded signs are current (see EdgeState), so
  // only edges still queued after max_flips take the predicate.
  for (; size > 0; --size) {
    state[ring[head]] = state_of(quad_sign(tri, Edge(ring[head])));
    if (++head == n) head = 0;
  }
  // 32-bit counts (n is below 2^32): with size_t ones GCC 12 does not
  // vectorize the loop, 7 instead of 2 instructions an edge.
  std::uint32_t nld = 0, ties = 0;
  const EdgeState* const states = state.data();
  for (std::size_t i = 0; i < n; ++i) {
    nld += states[i] == kNld;
    ties += states[i] == kTie;
  }
  report.nld_edges_remaining = nld;
  report.ties = ties;
  // "converged" only when the check agrees: the queue can empty with an edge
  // left NLD by rounding, which the fuzz target found (docs/design.md).
  if (report.status == IntrinsicStatus::converged && report.nld_edges_remaining > 0)
    report.status = IntrinsicStatus::nld_edges_remain;
  const Clock::time_point end = Clock::now();
  report.seconds_verify = seconds_between(loop_end, end);
  // The three phases partition the call; their sum is its time.
  report.seconds_total = report.seconds_setup + report.seconds_flips + report.seconds_verify;
  return report;
}

}  // namespace

IntrinsicReport intrinsic_delaunay(const HalfedgeMesh& mesh, const Positions& positions,
                                   const IntrinsicOptions& options) {
  const Clock::time_point start = Clock::now();
  validate_position_count(mesh, positions);
  return lawson_flips(IntrinsicTriangulation{mesh, edge_lengths(mesh, positions), positions,
                                             EdgeData<char>(mesh.num_edges(), 1)},
                      options, start, true);
}

IntrinsicReport intrinsic_delaunay(const IntrinsicTriangulation& input,
                                   const IntrinsicOptions& options) {
  const Clock::time_point start = Clock::now();
  validate_triangulation(input);
  return lawson_flips(input, options, start, lengths_from_positions(input));
}

double intrinsic_face_area(const IntrinsicTriangulation& tri, Face f) {
  const Corner c = corner(tri.mesh, tri.lengths, tri.mesh.halfedge(f));
  return heron(c.l0, c.l1, c.l2);
}

double intrinsic_surface_area(const IntrinsicTriangulation& tri) {
  double sum = 0.0;
  for (std::uint32_t i = 0; i < tri.mesh.num_faces(); ++i) sum += intrinsic_face_area(tri, Face(i));
  return sum;
}

const char* to_string(IntrinsicStatus status) {
  switch (status) {
    case IntrinsicStatus::converged:
      return "converged";
    case IntrinsicStatus::max_flips_reached:
      return "max_flips_reached";
    case IntrinsicStatus::nld_edges_remain:
      return "nld_edges_remain";
  }
  return "unknown";
}

}  // namespace delmesh
