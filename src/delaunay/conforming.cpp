// Geometry-preserving refinement: the surface is a union of flat regions
// (maximal sets of exactly coplanar, consistently oriented faces). Inside a
// region edges are flipped (Lawson, planar: the surface does not move) until
// the region is a constrained Delaunay triangulation; the region borders
// (creases and boundary edges) are the constraints, and one that is not
// locally Delaunay is split at a point on it. docs/design.md, "Preserving the
// geometry", gives the termination argument that the split rules follow.
//
// With a feature threshold the same machinery runs, but an edge between two
// regions whose normals agree to the threshold may also be swapped (moving
// the surface), up to a budget; after it only planar flips remain, so the run
// terminates for every threshold. With a tolerance (preserve_geometry) the
// same holds for swaps whose accumulated bound on how far the surface moved
// stays within it.

#include "conforming.h"
#include "core/huge_arena.h"
#include "core/page_toucher.h"
#include "excess_key.h"
#include "provenance.h"
#include "geometry/power_scale.h"
#include "scan.h"
#include "split_point.h"
#include "swap_displacement.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <type_traits>
#include <vector>

#include "delmesh/core/assert.h"
#include "delmesh/core/growth.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh::detail {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kWild = 0xffffffffu;     // label of a collinear (zero-area) face
constexpr std::uint32_t kUnknown = 0xfffffffeu;  // an input face not labelled yet

// An input constraint edge [a, b]; its pieces (subedges) share it.
struct Segment {
  Vertex a, b;
  // Below these distances from a and b only shell points are used (the
  // termination argument needs non-shell points bounded away from them).
  double ra, rb;
};

// Fraction of the shortest input edge at a vertex inside which only shell
// points are used (1/8 before the forced splits were deferred; 3/32 then
// measured best: docs/design.md).
constexpr double kFreeRadius = 0.09375;
// Fraction of a subedge's length that a split point keeps from its ends.
constexpr double kEndMargin = 1.0 / 128;
// Points tried across a cell of the lens rule's arrangement: k / 8, k = 1..7.
constexpr int kCellSamples = 8;

// The first scan's NLD edges above 1/this of the edges: record every input
// vertex's shortest edge in one pass (Conformer::record_all_input_edges).
constexpr std::size_t kEagerMinEdgeShare = 64;

// A squared length whose square root is the length to full precision (no
// under- or overflow in the square); outside, lengths are computed scaled.
inline bool square_in_range(double sq) { return sq > 1e-290 && sq < 1e290; }

// sqrt(x^2 + y^2); std::hypot only where the plain form over- or underflows
// (it was a tenth of the run time).
inline double norm2(double x, double y) {
  const double r = std::sqrt(x * x + y * y);
  return (std::isfinite(r) && r > 1e-150) ? r : std::hypot(x, y);
}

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

// --- the lens rule's geometry, in coordinates along a subedge [p, q] ---
// The split point is at distance x from p; an apex is (ax, ay), ay > 0, in
// its face's plane. The angle at the split point between the directions to p
// and to the apex has cot = (x - ax) / ay, so "this edge stays locally
// Delaunay after the split" is a bound on x.

// A side of a face other than the subedge whose local Delaunay property the
// split may break (every interior side, and boundary sides in split mode),
// with the cot of the angle that faces it from across (0 for a boundary edge).
struct Neighbour {
  bool constraint = false;
  double cot_gamma = 0;
};
struct SideGeom {
  bool present = false;
  double ax = 0, ay = 0;
  Neighbour at_p, at_q;  // the face's sides at p and at q
};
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

// The bounding-box diagonal of the vertices that faces use (what `delmesh
// distance` measures percentages against).
double used_bbox_diagonal(const HalfedgeMesh& m, const Positions& pos) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t v = 0; v < m.num_vertices(); ++v) {
    if (m.is_isolated(Vertex(v))) continue;
    lo = lo.cwiseMin(pos[Vertex(v)]);
    hi = hi.cwiseMax(pos[Vertex(v)]);
  }
  return (hi - lo).stableNorm();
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

// Orientation inside the plane of a reference triangle (a, b, c), exact: the
// sign of orient3d against a point off that plane.
class PlaneTurn {
 public:
  PlaneTurn(const Vec3& a, const Vec3& b, const Vec3& c)
      : r_(a + (b - a).cross(c - a)), s_(orient3d(a, b, c, r_)) {}
  // (x, y, z) turns as the reference does, which is not degenerate.
  [[nodiscard]] bool same(const Vec3& x, const Vec3& y, const Vec3& z) const {
    return s_ != Sign::zero && orient3d(x, y, z, r_) == s_;
  }

 private:
  Vec3 r_;
  Sign s_;
};

struct QueueEntry {
  double key;
  std::uint32_t edge;
  std::uint32_t stamp;
  bool operator<(const QueueEntry& o) const { return key < o.key; }
};

class Conformer {
public:
 Conformer(HalfedgeMesh& m, Positions& pos, const MakeDelaunayOptions& opt, MakeDelaunayReport& rep)
     : m_(m),
       pos_(pos),
       opt_(opt),
       rep_(rep),
       label_(&arena_),
       segment_(&arena_),
       segments_(&arena_),
       input_min_edge_(&arena_),
       stamp_(&arena_),
       lost_edge_(&arena_) {}
 void run(const FaceCheck& check_face);

private:
  [[nodiscard]] bool check_boundary() const { return opt_.boundary == BoundaryMode::split; }
  [[nodiscard]] bool needs_work(Edge e) const {
    if (m_.is_boundary(e) && !check_boundary()) return false;
    return !is_locally_delaunay(m_, pos_, e);
  }
  std::uint32_t label(Halfedge h) { return resolve(m_.face(h).idx()); }
  // Swaps that move the surface: by a feature threshold, or within a tolerance.
  [[nodiscard]] bool surface_swap_mode() const {
    return tolerance_ > 0 || (!opt_.preserve_geometry && opt_.feature_threshold <= 1.0);
  }
  [[nodiscard]] bool surface_swaps_allowed() const {
    return surface_swap_mode() && rep_.surface_swaps < max_surface_swaps_;
  }
  // The bound on how far a label's faces lie from the input surface (both
  // ways, Hausdorff): 0 for input regions and their parts; a surface swap's
  // two new labels get its sides' larger bound plus what the swap moves.
  [[nodiscard]] double label_error(std::uint32_t l) const {
    return l < label_error_.size() ? label_error_[l] : 0.0;
  }
  // label_error of e's faces after swapping it, rounded up; infinity where
  // that certainly passes the tolerance.
  [[nodiscard]] double error_after_swap(Edge e) const;
  // Flipping e keeps the surface: both faces in one region, or e is the
  // straight-angle edge of a collinear face (its apex lies on e).
  [[nodiscard]] bool planar_flip(Edge e);
  [[nodiscard]] bool surface_flip(Edge e) const;

  std::uint32_t resolve(std::uint32_t f);
  [[nodiscard]] bool joins_region(Edge e) const;
  [[nodiscard]] double shortest_edge_at(Vertex v) const;
  // Records v's shortest input edge before an operation changes its star.
  void record_input_edges(Vertex v) {
    if (v.idx() < input_min_edge_.size() && std::isnan(input_min_edge_[v.idx()]))
      input_min_edge_[v.idx()] = shortest_edge_at(v);
  }
  // All of them at once, in edge order: where many vertices are recorded,
  // one pass costs less than a star walk each (see run()).
  void record_all_input_edges();
  void grow() {
    detail::grow_to(label_, m_.num_faces(), kWild);
    detail::grow_to(segment_, m_.num_edges(), kNone);
    detail::grow_to(stamp_, m_.num_edges(), std::uint32_t{0});
    if (prune_wanted_) detail::grow_to(lost_edge_, m_.num_vertices(), std::uint8_t{0});
  }
  // Pruning looks only at added vertices that lost an edge (a flip or split
  // of an edge at them) since they were made: without that, the edge they
  // split still sees the apexes that made it NLD, or ones at larger angles.
  void mark_lost_edge(Vertex v) {
    if (v.idx() < lost_edge_.size()) lost_edge_[v.idx()] = 1;  // empty unless pruning
  }
  void consider(Edge e);
  void queue(Edge e);  // e known to need work (found by a scan)
  void push(std::priority_queue<QueueEntry>& q, Edge e) {
    const std::uint32_t s = ++stamp_[e.idx()];
    q.push({excess_key(e), e.idx(), s});
  }
  [[nodiscard]] double excess_key(Edge e) const { return detail::excess_key(m_, pos_, e); }
  void flip(Edge e, bool surface);
  void consider_quad(Edge e);
  // False when the split was deferred (may_force false and every candidate
  // point of the lens rule leaves a neighbour not locally Delaunay): nothing
  // changed.
  bool split(Edge e, bool may_force);
  bool split_constraint(Edge e, bool may_force);
  [[nodiscard]] Segment make_segment(Vertex a, Vertex b) const;
  // pos_[v] - origin in the current split's frame: times 2^-frame_ (exact),
  // so that a subedge a few subnormals long, or one near 1e200, keeps its
  // squares and products in range; lengths and distances along the subedge
  // are in the same unit, and cotangents and fractions do not depend on it.
  [[nodiscard]] Vec3 rel(Vertex v, const Vec3& origin) const {
    // A product with a power of two rounds like std::ldexp, and is faster
    // (ldexp here made the refinement of horse.ply 15 % slower).
    if (frame_scale_ != 0.0) return frame_scale_ * (pos_[v] - origin);
    return scaled(pos_[v] - origin, -frame_);
  }
  void set_frame(int e) {
    frame_ = e;
    frame_scale_ = (e > -1000 && e < 1000) ? std::ldexp(1.0, -e) : 0.0;
  }
  [[nodiscard]] Neighbour neighbour_info(Halfedge side) const;
  [[nodiscard]] SideGeom side_geom(Halfedge h, Vertex pv, const Vec3& p, const Vec3& u) const;
  [[nodiscard]] struct Lookahead prepare_lookahead(Halfedge side, Vertex corner, bool at_p,
                                                   const SideGeom& s, const SideGeom& other,
                                                   double len) const;
  void split_planar(Edge e);
  void split_at(Edge e, const Vec3& x);
  // on_pass with done = false, at most once per progress_interval.
  [[gnu::cold, gnu::noinline]] void report_running();
  void drain();
  void drain_planar();
  // Pruning (after the refinement): removes added vertex v if that leaves
  // every edge locally Delaunay; true if it did.
  void prune();
  bool prune_vertex(Vertex v);
  [[nodiscard]] bool flip_keeps_region(Edge e) const;
  void take_live_splits(std::vector<std::uint32_t>& live);
  void unsplit(Halfedge into, std::vector<std::uint32_t>& follow);
  [[nodiscard]] bool out_of_operations() const { return ops_ >= max_ops_ || stuck_ || grown_; }
  [[gnu::always_inline]] void prefetch_edge(std::uint32_t e) const {
    if (e >= stamp_.size()) return;  // a stale entry
    __builtin_prefetch(stamp_.data() + e);
    __builtin_prefetch(segment_.data() + e);
    m_.prefetch(HalfedgeMesh::halfedge(Edge(e), 0));
  }
  [[gnu::always_inline]] void prefetch_edge_points(std::uint32_t e) const {
    if (e >= stamp_.size()) return;
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e), 0), t = HalfedgeMesh::twin(h);
    __builtin_prefetch(&pos_[m_.tail(h)]);
    __builtin_prefetch(&pos_[m_.tip(h)]);
    m_.prefetch(m_.next(h));
    m_.prefetch(m_.next(t));
  }

  HalfedgeMesh& m_;
  Positions& pos_;
  const MakeDelaunayOptions& opt_;
  MakeDelaunayReport& rep_;
  // The per-element arrays below, filled at the start (see run()).
  detail::HugeArena arena_;
  std::pmr::vector<std::uint32_t> label_;    // per face: region id, kWild or kUnknown
  std::pmr::vector<std::uint32_t> segment_;  // per edge: index into segments_, or kNone
  std::pmr::vector<Segment> segments_;
  // Per input vertex: its shortest input edge, recorded before the first
  // operation that changes its star (NaN until then: the star is the input's).
  std::pmr::vector<double> input_min_edge_;
  std::vector<std::uint32_t> region_stack_;
  std::pmr::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> planar_;  // planar flips to do (order is irrelevant)
  std::priority_queue<QueueEntry> surface_;  // surface-moving swaps, largest excess first
  std::priority_queue<QueueEntry> splits_;   // constraint edges to split, largest excess first
  std::priority_queue<QueueEntry> forced_;   // deferred splits: made when nothing else is left
  std::uint32_t next_label_ = 0;
  double area_change_ = 0.0;  // of the surface-moving swaps
  std::size_t ops_ = 0;
  std::size_t max_ops_ = 0;
  std::size_t max_vertices_ = 0;
  std::size_t pass_swaps0_ = 0, pass_splits0_ = 0;  // counts when the pass began
  Clock::time_point t_start_ = Clock::now();
  Clock::time_point last_report_ = t_start_;  // of on_pass, in or after a pass
  bool stuck_ = false;  // a split point was not representable
  bool grown_ = false;  // a split would have passed max_vertices_
  int frame_ = 0;       // exponent of the current split's unit (rel())
  double frame_scale_ = 1.0;  // 2^-frame_ when that is a double, else 0
  std::size_t max_surface_swaps_ = 0;
  // With a tolerance: in absolute units (0: none), and label_error's values.
  double tolerance_ = 0.0;
  double diagonal_ = 0.0;  // of the input's bounding box (vertices in use)
  std::vector<double> label_error_;
  std::vector<std::uint32_t> around_;
  std::vector<std::uint32_t> prune_edges_, prune_live_;
  bool prune_wanted_ = false;
  std::pmr::vector<std::uint8_t> lost_edge_;  // per vertex (see mark_lost_edge)
  double t_flip_ = 0.0, t_split_ = 0.0;
  // The room the splits append to, touched ahead on the helper while the
  // refinement runs (start_touching()).
  detail::PageToucher toucher_;
  // toucher_'s range per mesh array, then pos_, label_, segment_, stamp_
  std::array<int, 8> room_{};
  std::array<std::byte*, 8> room_base_{};
  ScanHelper* touch_helper_ = nullptr;  // non-null while touching
  std::function<void()> touch_work_;
  std::unique_ptr<Provenance> prov_ = Provenance::make(m_, opt_, true);
  [[nodiscard]] bool room_ready();
  void start_touching(ScanHelper* helper, std::size_t nld);
  void stop_touching();
  // Stops the touching when run() ends by an exception too, before the
  // storage or the helper goes.
  struct TouchGuard {
    Conformer& c;
    ~TouchGuard() { c.stop_touching(); }
  };
};

void Conformer::start_touching(ScanHelper* helper, std::size_t nld) {
  // At most the room for a few splits per NLD edge (horse.ply: 1.6), so that
  // a large mesh with little to refine does not make its room resident.
  const std::size_t splits = 3 * nld + 1024;
  // Per split: 6 halfedges, 2 faces, 1 vertex, 3 edges (an interior edge).
  auto add = [&](std::size_t i, std::byte* data, std::size_t used, std::size_t reserved,
                 std::size_t per_split) {
    room_base_[i] = data;
    room_[i] = toucher_.add(data + used, data + std::min(reserved, used + splits * per_split));
  };
  const auto st = m_.storage();
  const std::array<std::size_t, 4> mesh_per_split = {6 * 8, 6 * 4, 4, 2 * 4};
  for (std::size_t i = 0; i < st.size(); ++i)
    add(i, st[i].data, st[i].used, st[i].reserved, mesh_per_split[i]);
  auto add_vector = [&](std::size_t i, auto& v, std::size_t per_split) {
    using T = typename std::remove_reference_t<decltype(v)>::value_type;
    add(i, reinterpret_cast<std::byte*>(v.data()), v.size() * sizeof(T), v.capacity() * sizeof(T),
        per_split * sizeof(T));
  };
  add_vector(4, pos_.raw(), 1);
  add_vector(5, label_, 2);
  add_vector(6, segment_, 3);
  add_vector(7, stamp_, 3);
  touch_work_ = [this] { toucher_.run(); };
  touch_helper_ = helper;
  helper->post(&touch_work_);
}

void Conformer::stop_touching() {
  if (touch_helper_ == nullptr) return;
  toucher_.stop();
  touch_helper_->finish();  // run() has returned, or was never begun
  touch_helper_ = nullptr;
}

// Whether a split may append now: at most 6 halfedges (48 bytes of link_),
// 2 faces and a vertex, below what the toucher has done.
bool Conformer::room_ready() {
  constexpr std::size_t kSplitBytes = 64;
  const auto st = m_.storage();
  for (std::size_t i = 0; i < st.size(); ++i) {
    // No reallocation while touching (an array without a range may move).
    DELMESH_ASSERT(room_[i] < 0 || st[i].data == room_base_[i]);
    if (!toucher_.ready(room_[i], st[i].data + st[i].used + kSplitBytes)) return false;
  }
  auto ready = [&](std::size_t i, auto& v) {
    DELMESH_ASSERT(room_[i] < 0 || reinterpret_cast<std::byte*>(v.data()) == room_base_[i]);
    return toucher_.ready(room_[i],
                          reinterpret_cast<std::byte*>(v.data() + v.size()) + kSplitBytes);
  };
  return ready(4, pos_.raw()) && ready(5, label_) && ready(6, segment_) && ready(7, stamp_);
}

bool Conformer::planar_flip(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const std::uint32_t l0 = label(h), l1 = label(t);
  if (l0 != kWild && l1 != kWild) return l0 == l1;
  if (l0 == kWild && l1 == kWild) return false;
  // A collinear face next to a region: flipping its straight-angle edge gives
  // two faces whose union is the region's face (the apex lies on the edge).
  const Halfedge w = l0 == kWild ? h : t;
  return cot_sign(pos_[m_.tail(w)], pos_[m_.tip(w)], pos_[m_.tip(m_.next(w))]) == Sign::negative;
}

bool Conformer::surface_flip(Edge e) const {
  if (!surface_swaps_allowed()) return false;
  if (tolerance_ > 0) return error_after_swap(e) <= tolerance_;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const double dot = face_normal(m_, pos_, m_.face(h)).dot(face_normal(m_, pos_, m_.face(t)));
  return dot >= opt_.feature_threshold;
}

double Conformer::error_after_swap(Edge e) const {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const double before =
      std::max(label_error(label_[m_.face(h).idx()]), label_error(label_[m_.face(t).idx()]));
  const Vec3 &a = pos_[m_.tail(h)], &b = pos_[m_.tip(h)];
  const Vec3 &c = pos_[m_.tip(m_.next(h))], &d = pos_[m_.tip(m_.next(t))];
  // Most creases of a curved surface bend far more than the tolerance: the
  // rounded filter says so without the exact kernel (ten times the run's
  // time on horse.ply without it).
  if (before + detail::swap_displacement_lower_bound(a, b, c, d) > tolerance_)
    return std::numeric_limits<double>::infinity();
  const double moved = detail::swap_displacement_bound(a, b, c, d);
  return std::nextafter(before + moved, std::numeric_limits<double>::infinity());
}

// Regions: the faces joined by edges whose four vertices are exactly coplanar
// and whose two faces are not folded onto each other. A face's region is
// found the first time it is asked for (an NLD edge beside it, an operation on
// it), by a search from it: every operation asks for the faces it changes
// first, so the faces not asked for yet are untouched input faces, and the
// search sees the input's edges. A region is found whole the first time any
// of its faces is asked for, so this is the partition of the input into
// regions, computed only where the refinement goes.
bool Conformer::joins_region(Edge e) const {
  if (m_.is_boundary(e)) return false;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3& p = pos_[m_.tail(h)];
  const Vec3& q = pos_[m_.tip(h)];
  const Vec3& u = pos_[m_.tip(m_.next(h))];
  const Vec3& v = pos_[m_.tip(m_.next(t))];
  if (orient3d(p, q, u, v) != Sign::zero) return false;
  // Collinear faces join no region: every interior edge of one is coplanar.
  if (collinear(p, q, u) || collinear(q, p, v)) return false;
  // Not folded: (p, q, u) and (q, p, v) turn the same way seen from a point
  // off their common plane.
  return PlaneTurn(p, q, u).same(q, p, v);
}

std::uint32_t Conformer::resolve(std::uint32_t f) {
  if (label_[f] != kUnknown) return label_[f];
  const auto fv = m_.face_vertices(Face(f));
  if (collinear(pos_[fv[0]], pos_[fv[1]], pos_[fv[2]])) return label_[f] = kWild;
  const std::uint32_t id = next_label_++;
  label_[f] = id;
  region_stack_.assign(1, f);
  while (!region_stack_.empty()) {
    const Face g(region_stack_.back());
    region_stack_.pop_back();
    Halfedge h = m_.halfedge(g);
    for (int k = 0; k < 3; ++k, h = m_.next(h)) {
      const Halfedge t = HalfedgeMesh::twin(h);
      if (m_.is_boundary(t)) continue;
      const std::uint32_t n = m_.face(t).idx();
      if (label_[n] != kUnknown || !joins_region(HalfedgeMesh::edge(h))) continue;
      label_[n] = id;
      region_stack_.push_back(n);
    }
  }
  return id;
}

void Conformer::consider(Edge e) {
  if (needs_work(e)) queue(e);
}

void Conformer::queue(Edge e) {
  if (!m_.is_boundary(e)) {
    if (planar_flip(e) && m_.can_flip(e)) {
      planar_.push_back(e.idx());
      return;
    }
    if (surface_flip(e) && m_.can_flip(e)) {
      push(surface_, e);
      return;
    }
  }
  push(splits_, e);
}

void Conformer::consider_quad(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  consider(e);
  consider(HalfedgeMesh::edge(m_.next(h)));
  consider(HalfedgeMesh::edge(m_.next(m_.next(h))));
  consider(HalfedgeMesh::edge(m_.next(t)));
  consider(HalfedgeMesh::edge(m_.next(m_.next(t))));
}

void Conformer::flip(Edge e, bool surface) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const std::uint32_t f0 = m_.face(h).idx(), f1 = m_.face(t).idx();
  (void)resolve(f0);
  (void)resolve(f1);
  for (const Halfedge g : {h, t}) {
    record_input_edges(m_.tail(g));
    record_input_edges(m_.tip(m_.next(g)));
  }
  const double area_old = surface ? face_area(m_, pos_, Face(f0)) + face_area(m_, pos_, Face(f1)) : 0;
  const double error = surface && tolerance_ > 0 ? error_after_swap(e) : 0.0;
  mark_lost_edge(m_.tail(h));
  mark_lost_edge(m_.tip(h));
  m_.flip(e);
  if (surface) area_change_ += face_area(m_, pos_, Face(f0)) + face_area(m_, pos_, Face(f1)) - area_old;
  ++ops_;
  ++rep_.swaps;
  segment_[e.idx()] = kNone;
  if (surface) {
    // The two new faces are planes of their own.
    ++rep_.surface_swaps;
    if (prov_) prov_->on_surface_swap(Face(f0), Face(f1));
    label_[f0] = next_label_++;
    label_[f1] = next_label_++;
    if (tolerance_ > 0) {
      label_error_.resize(next_label_, 0.0);
      label_error_[label_[f0]] = label_error_[label_[f1]] = error;
    }
  } else {
    const std::uint32_t l = label_[f0] != kWild ? label_[f0] : label_[f1];
    label_[f0] = label_[f1] = l;
  }
  consider_quad(e);
}

void Conformer::split_at(Edge e, const Vec3& x) {
  const Halfedge h0 = HalfedgeMesh::halfedge(e, 0), h1 = HalfedgeMesh::twin(h0);
  const Vertex a = m_.tail(h0), b = m_.tip(h0);
  if (m_.num_vertices() >= max_vertices_) {  // the run stops: max_vertices_reached
    grown_ = true;
    return;
  }
  if (!split_point_ok(m_, pos_, e, x)) {  // the run stops: split_not_representable
    stuck_ = true;
    rep_.unsplittable = {a, b};
    return;
  }
  const bool side0 = !m_.is_boundary(h0), side1 = !m_.is_boundary(h1);
  const Vertex c = side0 ? m_.tip(m_.next(h0)) : Vertex();
  const std::uint32_t l0 = side0 ? label(h0) : kWild, l1 = side1 ? label(h1) : kWild;
  const std::uint32_t seg = segment_[e.idx()];
  record_input_edges(a);
  record_input_edges(b);
  mark_lost_edge(a);
  mark_lost_edge(b);
  if (side0) record_input_edges(c);
  if (side1) record_input_edges(m_.tip(m_.next(h1)));
  // Past what the helper has touched, the splits take their own faults.
  if (touch_helper_ != nullptr && !room_ready()) stop_touching();
  const Vertex mid = m_.tip(split_edge(m_, pos_, e, x));
  if (prov_) {  // with the ends of the input (or constraint) edge e is a piece of
    const Segment s = seg == kNone ? Segment{} : segments_[seg];
    prov_->on_split(m_, pos_, h0, {s.a, s.b});
  }
  ++ops_;
  grow();
  around_.clear();
  const Halfedge start = m_.halfedge(mid);
  Halfedge g = start;
  do {
    const Edge ge = HalfedgeMesh::edge(g);
    const Vertex tip = m_.tip(g);
    segment_[ge.idx()] = (tip == a || tip == b) ? seg : kNone;
    if (!m_.is_boundary(g)) {
      const auto fv = m_.face_vertices(m_.face(g));
      const bool has_c = side0 && (fv[0] == c || fv[1] == c || fv[2] == c);
      label_[m_.face(g).idx()] = has_c ? l0 : l1;
      around_.push_back(HalfedgeMesh::edge(m_.next(g)).idx());
    }
    around_.push_back(ge.idx());
    g = m_.rotate_cw(g);
  } while (g != start);
  for (std::uint32_t x2 : around_) consider(Edge(x2));
}

// A planar edge whose flip is blocked (its opposing edge exists: only in
// self-touching input): split where the diagonals cross, inside the region.
void Conformer::split_planar(Edge e) {
  const double tpar = unfolded_crossing_parameter(m_, pos_, e);
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Vec3 x = pos_[m_.tail(h)] + tpar * (pos_[m_.tip(h)] - pos_[m_.tail(h)]);
  ++rep_.split_points.crossing;
  ++rep_.refined.exposed2;
  split_at(e, x);
}

void Conformer::record_all_input_edges() {
  // In place (a fresh array cost a page fault per 4 KiB): the smallest
  // squares first, then what shortest_edge_at returns, the square root of
  // the same smallest square. Out of range, and for isolated vertices, NaN:
  // record_input_edges computes those as before.
  auto& r = input_min_edge_;
  std::fill(r.begin(), r.end(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m_.num_edges(); ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(static_cast<std::uint32_t>(i)), 0);
    const Vertex a = m_.tail(h), b = m_.tip(h);
    const double sq = (pos_[b] - pos_[a]).squaredNorm();
    r[a.idx()] = std::min(r[a.idx()], sq);
    r[b.idx()] = std::min(r[b.idx()], sq);
  }
  for (double& x : r)
    x = square_in_range(x) ? std::sqrt(x) : std::numeric_limits<double>::quiet_NaN();
}

double Conformer::shortest_edge_at(Vertex v) const {
  // One square root: it is monotone, so this is the shortest of the norms.
  double shortest = std::numeric_limits<double>::infinity();
  Halfedge arg;
  const Halfedge start = m_.halfedge(v);
  Halfedge h = start;
  do {
    const double sq = (pos_[m_.tip(h)] - pos_[v]).squaredNorm();
    if (sq < shortest) {
      shortest = sq;
      arg = h;
    }
    h = m_.rotate_cw(h);
  } while (h != start);
  if (square_in_range(shortest)) return std::sqrt(shortest);
  // The square under- or overflows: the length, computed scaled (exact).
  return edge_length(m_, pos_, HalfedgeMesh::edge(arg));
}

Segment Conformer::make_segment(Vertex a, Vertex b) const {
  // An input vertex's radius comes from its shortest input edge; a new
  // vertex's from its shortest edge now.
  auto radius = [&](Vertex v) {
    const bool recorded = v.idx() < input_min_edge_.size() && !std::isnan(input_min_edge_[v.idx()]);
    return kFreeRadius * (recorded ? input_min_edge_[v.idx()] : shortest_edge_at(v));
  };
  return {a, b, radius(a), radius(b)};
}

// The power of two nearest len / 2 (within [len / (2 sqrt 2), len / sqrt 2]).
double shell_radius(double len) { return std::exp2(std::round(std::log2(0.5 * len))); }

Neighbour Conformer::neighbour_info(Halfedge side) const {
  const Halfedge out = HalfedgeMesh::twin(side);
  if (m_.is_boundary(out)) return {check_boundary(), 0.0};  // a right angle is the limit
  // An edge inside a region would be flipped rather than split, but a flip
  // changes the triangles of the region and with them the apexes of other
  // constraint edges: keeping it Delaunay too measured far better (3holes
  // 1.106x -> 1.098x, knot_coarse 3.42x -> 3.12x, docs/design.md).
  const Vec3& o = pos_[m_.tip(m_.next(out))];
  const Vec3 e0 = rel(m_.tail(out), o), e1 = rel(m_.tip(out), o);
  const double cr = e0.cross(e1).norm();
  if (!(cr > 0)) return {};
  return {true, e0.dot(e1) / cr};
}

// The face of halfedge h (on [p, q] or [q, p]) in coordinates along [p, q].
SideGeom Conformer::side_geom(Halfedge h, Vertex pv, const Vec3& p, const Vec3& u) const {
  SideGeom sd;
  if (m_.is_boundary(h)) return sd;
  const Halfedge a = m_.next(h), b = m_.next(a);
  const Vec3 w = rel(m_.tip(a), p);
  sd.present = true;
  sd.ax = w.dot(u);
  sd.ay = (w - sd.ax * u).norm();
  const bool a_at_p = m_.tip(a) == pv || m_.tail(a) == pv;
  sd.at_p = neighbour_info(a_at_p ? a : b);
  sd.at_q = neighbour_info(a_at_p ? b : a);
  return sd;
}

// Look-ahead: if the split at x leaves the neighbour `side` of face `s` (the
// side at `corner`, p or q) not locally Delaunay, how many of that edge's own
// neighbours its best split would then violate. The part that does not depend
// on x (the face across the neighbour, from the mesh) is computed once.
struct Lookahead {
  double px = 0, lw = 0, ux = 0, uy = 0;  // the neighbour [P, C] in [p, q] coordinates
  SideGeom across;                        // the face across it, in its own frame
  const SideGeom* other = nullptr;        // the other face of [p, q]
  bool boundary_constraint = false;       // [P, x] is a boundary edge and counts
};

Lookahead Conformer::prepare_lookahead(Halfedge side, Vertex corner, bool at_p, const SideGeom& s,
                                       const SideGeom& other, double len) const {
  Lookahead la;
  la.px = at_p ? 0.0 : len;
  const double wx = s.ax - la.px, wy = s.ay;
  la.lw = norm2(wx, wy);
  la.ux = wx / la.lw;
  la.uy = wy / la.lw;
  la.other = &other;
  la.boundary_constraint = check_boundary();
  const Halfedge out = HalfedgeMesh::twin(side);
  if (!m_.is_boundary(out)) {
    const Vertex cv = m_.tail(out) == corner ? m_.tip(out) : m_.tail(out);
    const Vec3& P = pos_[corner];
    const Vec3 u3 = rel(cv, P) / rel(cv, P).norm();
    const Halfedge na = m_.next(out), nb = m_.next(na);
    const Vec3 w = rel(m_.tip(na), P);
    la.across.present = true;
    la.across.ax = w.dot(u3);
    la.across.ay = (w - la.across.ax * u3).norm();
    const bool na_at_p = m_.tip(na) == corner || m_.tail(na) == corner;
    la.across.at_p = neighbour_info(na_at_p ? na : nb);
    la.across.at_q = neighbour_info(na_at_p ? nb : na);
  }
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

bool Conformer::split_constraint(Edge e, bool may_force) {
  // The faces across the four other sides (side_geom, neighbour_info) are
  // scattered in the arrays: their links are asked for first, so that the
  // cache misses overlap rather than follow one another.
  for (const Halfedge g : {HalfedgeMesh::halfedge(e, 0), HalfedgeMesh::halfedge(e, 1)}) {
    if (m_.is_boundary(g)) continue;
    const Halfedge a = m_.next(g), b = m_.next(a);
    m_.prefetch(m_.next(HalfedgeMesh::twin(a)));
    m_.prefetch(m_.next(HalfedgeMesh::twin(b)));
  }
  if (segment_[e.idx()] == kNone) {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    segment_[e.idx()] = static_cast<std::uint32_t>(segments_.size());
    segments_.push_back(make_segment(m_.tail(h), m_.tip(h)));
  }
  const Segment s = segments_[segment_[e.idx()]];
  const Halfedge h0 = HalfedgeMesh::halfedge(e, 0), h1 = HalfedgeMesh::twin(h0);
  const Vertex pv = m_.tail(h0), qv = m_.tip(h0);
  const Vec3& p = pos_[pv];
  const Vec3& q = pos_[qv];
  // The split's unit: the largest of the differences to q and to the apexes
  // in [1/2, 1) (rel()); every length below is in it, and a split point is
  // a fraction of [p, q], which does not depend on it.
  {
    const Vec3 pq = q - p;
    double big = pq.cwiseAbs().maxCoeff();
    for (const Halfedge g : {h0, h1}) {
      if (m_.is_boundary(g)) continue;
      big = std::max(big, (pos_[m_.tip(m_.next(g))] - p).cwiseAbs().maxCoeff());
    }
    set_frame(scale_exponent({big}));
  }
  const double len = rel(qv, p).norm();
  const bool p_end = pv == s.a || pv == s.b, q_end = qv == s.a || qv == s.b;
  const double rp = std::ldexp(pv == s.a ? s.ra : s.rb, -frame_);
  const double rq = std::ldexp(qv == s.a ? s.ra : s.rb, -frame_);
  auto at = [&](double dist) { return Vec3(p + (dist / len) * (q - p)); };
  // Split at x, meant to be `dist` from p. The termination argument is for
  // exact points; where x is rounded by more than len / 1024 (a subedge a few
  // grid steps long, e.g. near subnormals) the rule's bounds no longer hold
  // for it and splits can cascade (a 5-vertex mesh reached 850 000 vertices),
  // so the run stops there: split_not_representable.
  auto split_to = [&](const Vec3& x, double dist) {
    const Vec3 want = (dist / len) * rel(qv, p), got = scaled(x - p, -frame_);
    if (!((got - want).norm() <= len / 1024)) {
      stuck_ = true;
      rep_.unsplittable = {pv, qv};
      return;
    }
    split_at(e, x);
  };

  if (opt_.split_rule == SplitRule::shell) {
    if (p_end) {
      ++rep_.split_points.shell;
      split_to(at(shell_radius(len)), shell_radius(len));
    } else if (q_end) {
      ++rep_.split_points.shell;
      split_to(at(len - shell_radius(len)), len - shell_radius(len));
    } else {
      ++rep_.split_points.midpoint;
      split_to(0.5 * (p + q), 0.5 * len);
    }
    return true;
  }

  // Lens rule: bounds on x from the halves and the constraint neighbours.
  const Vec3 u = rel(qv, p) / len;
  const SideGeom s0 = side_geom(h0, pv, p, u), s1 = side_geom(h1, pv, p, u);
  Intervals iv;
  const int n = lens_intervals(len, s0, s1, iv);

  // Where a non-shell point may go (docs/design.md): at least len / 128 from
  // both ends (any fixed fraction keeps the termination argument; smaller
  // ones measured better, down to about this one), and away from the input
  // endpoints.
  double lo = kEndMargin * len, hi = (1 - kEndMargin) * len;
  if (p_end) lo = std::max(lo, rp);
  if (q_end) hi = std::min(hi, len - rq);
  // Shell points of the input endpoints of this subedge.
  std::array<double, 4> shells;
  int ns = 0;
  auto add_shells = [&](bool from_p) {
    const double a = 0.25 * len * (1 + 1e-9), b = 0.75 * len * (1 - 1e-9);
    for (double r = std::exp2(std::ceil(std::log2(a))); r < b && ns < 4; r *= 2)
      shells[ns++] = from_p ? r : len - r;
  };
  if (p_end) add_shells(true);
  if (q_end) add_shells(false);

  // Best cell of the arrangement of interval endpoints inside [lo, hi].
  double best_x = 0.5 * len;
  Cuts cuts;
  const int ncut = cell_cuts(iv, n, lo, hi, cuts);
  const int best_score = best_cell(iv, n, cuts, ncut, best_x);
  // The candidates: isosceles points (at the distance of an apex from p or
  // from q: the new edge to that apex is the base of an isosceles triangle),
  // shell points of the input endpoints (they line up with the splits of the
  // other edges there), and the middles of the cells. The best keeps both
  // halves Delaunay if it can, then costs the least: each neighbour it leaves
  // not Delaunay counts one split plus the neighbours that split will in turn
  // leave (one step of look-ahead); ties go to isosceles, shell, middle, in
  // that order, which measured best (docs/design.md).
  struct Candidate {
    double x;
    int type;  // 0 isosceles, 1 shell, 2 middle of the widest best cell, 3 other cell
  };
  std::array<Candidate, 24> cands;
  struct Cell {
    double lo, hi;
  };
  std::array<Cell, 24> cell_of;  // a type-3 candidate's cell (set with it; no zeroing)
  int nc = 0;
  for (const SideGeom* sd : {&s0, &s1}) {
    if (!sd->present) continue;
    for (const double x : {norm2(sd->ax, sd->ay), len - norm2(len - sd->ax, sd->ay)})
      if (x > lo && x < hi) cands[nc++] = {x, 0};
  }
  for (int i = 0; i < ns; ++i) cands[nc++] = {shells[i], 1};
  if (best_score >= 0) cands[nc++] = {best_x, 2};
  // Every cell's middle: the look-ahead may prefer another cell.
  for (int i = 0; i + 1 < ncut && nc < 24; ++i)
    if (cuts[i + 1] > cuts[i]) {
      cell_of[nc] = {cuts[i], cuts[i + 1]};
      cands[nc++] = {0.5 * (cuts[i] + cuts[i + 1]), 3};
    }
  // Pass 1: halves kept and neighbours violated, per candidate.
  std::array<int, 24> must{}, violated{};
  int max_must = -1;
  for (int c = 0; c < nc; ++c) {
    for (int i = 0; i < n; ++i) {
      if (iv[i].must) {
        must[c] += inside(iv[i], cands[c].x);
      } else {
        violated[c] += !inside(iv[i], cands[c].x);
      }
    }
    max_must = std::max(max_must, must[c]);
  }
  int min_violated = n;
  for (int c = 0; c < nc; ++c)
    if (must[c] == max_must) min_violated = std::min(min_violated, violated[c]);
  // A split that must leave a neighbour behind (every candidate kept does)
  // waits until no other split is left (docs/design.md, "Forced splits
  // last"); decided before the look-ahead, which it alone needs.
  if (nc > 0 && min_violated > 0 && !may_force) return false;
  // Pass 2: the cost, with look-ahead only where every candidate leaves a
  // neighbour behind. Unit: a quarter split; a violated neighbour costs one
  // split plus two per neighbour its own best split would violate (weights
  // measured on the reference meshes).
  // Neighbour look-aheads, prepared when a candidate first needs them.
  std::array<std::optional<Lookahead>, 6> looks;  // unset: no zeroing of six
  auto look = [&](int i) -> const Lookahead& {
    if (!looks[i]) {
      const SideGeom& sd = iv[i].side == 0 ? s0 : s1;
      const SideGeom& other = iv[i].side == 0 ? s1 : s0;
      const Halfedge fh = iv[i].side == 0 ? h0 : h1;
      const Halfedge na = m_.next(fh), nb = m_.next(na);
      const bool na_at_p = m_.tip(na) == pv || m_.tail(na) == pv;
      const Halfedge side = (na_at_p == iv[i].at_p) ? na : nb;
      looks[i] = prepare_lookahead(side, iv[i].at_p ? pv : qv, iv[i].at_p, sd, other, len);
    }
    return *looks[i];
  };
  // The cost of splitting at x, or some value above `bound` once it exceeds it.
  auto cost_at = [&](double x, int bound) {
    int cost = 0;
    for (int i = 0; i < n && cost <= bound; ++i) {
      if (iv[i].must || inside(iv[i], x)) continue;
      cost += 4;
      if (min_violated > 0) cost += 8 * lookahead_deficit(look(i), x);
    }
    return cost;
  };
  auto eligible = [&](int c) { return must[c] == max_must && violated[c] <= min_violated + 1; };
  // A candidate that violates the fewest neighbours bounds the best cost:
  // one whose violations alone cost more cannot win, and is skipped without
  // its look-aheads (the choice is the same as with every cost computed).
  int first_min = -1;
  for (int c = 0; c < nc && first_min < 0; ++c)
    if (eligible(c) && violated[c] == min_violated) first_min = c;
  const int bound =
      first_min < 0 ? 0 : cost_at(cands[first_min].x, std::numeric_limits<int>::max());
  int best_i = -1, best_cost = 0;
  for (int c = 0; c < nc; ++c) {
    if (!eligible(c) || 4 * violated[c] > bound) continue;
    const int cost = c == first_min ? bound : cost_at(cands[c].x, best_i < 0 ? bound : best_cost);
    if (cost > bound) continue;  // cannot win: first_min costs less
    const bool better =
        best_i < 0 || cost < best_cost ||
        (cost == best_cost &&
         (cands[c].type < cands[best_i].type ||
          (cands[c].type == cands[best_i].type &&
           std::abs(cands[c].x - best_x) < std::abs(cands[best_i].x - best_x))));
    if (better) {
      best_i = c;
      best_cost = cost;
    }
  }
  // Inside a cell the halves and neighbours kept are the same, but the
  // look-ahead is not: the points k/8 of the way across a cell whose
  // violations leave room are tried too, and one wins only by costing less
  // (docs/design.md: 1 % fewer vertices on the reference meshes).
  if (best_i >= 0 && best_cost > 0 && min_violated > 0) {
    double best_xx = cands[best_i].x;
    int best_c = best_i;
    for (int c = 0; c < nc; ++c) {
      if (cands[c].type != 3 || !eligible(c) || 4 * violated[c] >= best_cost) continue;
      const auto [cl, cr] = cell_of[c];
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
    cands[best_i].x = best_xx;
  }
  if (best_i >= 0) {
    ++(cands[best_i].type == 1 ? rep_.split_points.lens_shell : rep_.split_points.lens_free);
    split_to(at(cands[best_i].x), cands[best_i].x);
  } else {
    // Nothing allowed off the shells and no shell inside the middle half
    // (cannot happen: an endpoint subedge always has one); the shell rule.
    ++rep_.split_points.shell;
    const double dist = p_end ? shell_radius(len) : len - shell_radius(len);
    split_to(at(dist), dist);
  }
  return true;
}

bool Conformer::split(Edge e, bool may_force) {
  const RefinementCounts refined = rep_.refined;
  const SplitPointCounts points = rep_.split_points;
  bool made = true;
  if (m_.is_boundary(e)) {
    ++rep_.refined.boundary;
    made = split_constraint(e, may_force);
  } else if (planar_flip(e)) {
    split_planar(e);
  } else {
    ++rep_.refined.feature;
    made = split_constraint(e, may_force);
  }
  if (!made || stuck_ || grown_) {  // deferred, not representable or no room: not counted
    rep_.refined = refined;
    rep_.split_points = points;
  }
  return made;
}

void Conformer::report_running() {
  if (!opt_.on_pass) return;
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_report_).count() < opt_.progress_interval) return;
  last_report_ = now;
  PassProgress p{rep_.passes,
                 rep_.swaps - pass_swaps0_,
                 rep_.refined.total() - pass_splits0_,
                 m_.num_vertices(),
                 splits_.size() + forced_.size() + surface_.size(),
                 rep_.area_before + area_change_,
                 std::chrono::duration<double>(now - t_start_).count()};
  p.done = false;
  opt_.on_pass(p);
}

void Conformer::drain() {
  auto t0 = Clock::now();
  bool splitting = false;
  auto switch_to = [&](bool s) {
    if (s == splitting) return;
    (splitting ? t_split_ : t_flip_) += seconds_since(t0);
    t0 = Clock::now();
    splitting = s;
  };
  std::size_t steps = 0;
  while (!out_of_operations()) {
    if ((++steps & 63) == 0) report_running();
    if (!planar_.empty()) {
      const Edge e(planar_.back());
      planar_.pop_back();
      if (!needs_work(e)) continue;
      switch_to(false);
      if (planar_flip(e) && m_.can_flip(e)) {
        flip(e, false);
      } else {
        consider(e);
      }
      continue;
    }
    std::priority_queue<QueueEntry>& q = !surface_.empty()  ? surface_
                                         : !splits_.empty() ? splits_
                                                            : forced_;
    if (q.empty()) break;
    const QueueEntry top = q.top();
    q.pop();
    // The next entry's edge is most often the next one worked on: its first
    // reads (random in the arrays) are started while this one is.
    const std::uint32_t next_edge = q.empty() ? kNone : q.top().edge;
    if (next_edge != kNone) prefetch_edge(next_edge);
    const Edge e(top.edge);
    if (top.stamp != stamp_[top.edge] || !needs_work(e)) continue;
    if (&q == &surface_) {
      if (!planar_flip(e) && surface_flip(e) && m_.can_flip(e)) {
        switch_to(false);
        flip(e, true);
      } else {
        consider(e);
      }
      continue;
    }
    // A split only once nothing can be flipped; the edge may have changed role.
    if (!m_.is_boundary(e) && (planar_flip(e) || surface_flip(e)) && m_.can_flip(e)) {
      consider(e);
      continue;
    }
    switch_to(true);
    // By now the next entry's links have arrived: its points and apex links.
    if (next_edge != kNone) prefetch_edge_points(next_edge);
    if (!split(e, &q == &forced_)) forced_.push(top);
  }
  switch_to(!splitting);
}

// Planar flips only, until none is left: after pruning changed a region, its
// constrained Delaunay triangulation again.
void Conformer::drain_planar() {
  while (!planar_.empty() && !out_of_operations()) {
    const Edge e(planar_.back());
    planar_.pop_back();
    if (!needs_work(e)) continue;
    if (planar_flip(e) && m_.can_flip(e)) {
      flip(e, false);
    } else {
      consider(e);
    }
  }
}

// Empties the split queues; the edges of live entries (not stale, still not
// locally Delaunay) go to `live`.
void Conformer::take_live_splits(std::vector<std::uint32_t>& live) {
  live.clear();
  for (std::priority_queue<QueueEntry>* q : {&splits_, &forced_}) {
    while (!q->empty()) {
      const QueueEntry top = q->top();
      q->pop();
      if (top.edge < m_.num_edges() && top.stamp == stamp_[top.edge] && needs_work(Edge(top.edge)))
        live.push_back(top.edge);
    }
  }
}

// Flipping e keeps its two faces a tiling of the same part of their plane:
// the quad is strictly convex, so both new faces turn as the old ones do,
// seen from a point off the plane (exact signs).
bool Conformer::flip_keeps_region(Edge e) const {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3& a = pos_[m_.tail(h)];
  const Vec3& b = pos_[m_.tip(h)];
  const Vec3& c = pos_[m_.tip(m_.next(h))];
  const Vec3& d = pos_[m_.tip(m_.next(t))];
  const PlaneTurn turn(a, b, c);
  return turn.same(b, a, d) && turn.same(c, d, b) && turn.same(d, c, a);
}

// m_.unsplit(into), with every array beside the mesh following its moves;
// the edge indices in `follow` follow too.
void Conformer::unsplit(Halfedge into, std::vector<std::uint32_t>& follow) {
  const Halfedge start = m_.halfedge(m_.tip(into));
  Halfedge g = start;
  do {
    mark_lost_edge(m_.tip(g));  // each loses its edge to the removed vertex
    g = m_.rotate_cw(g);
  } while (g != start);
  const HalfedgeMesh::Moves mv = m_.unsplit(into);
  if (prov_) prov_->on_unsplit(mv, m_);
  ++ops_;
  apply_moves(pos_.raw(), mv.vertices, mv.num_vertex_moves, m_.num_vertices());
  apply_moves(segment_, mv.edges, mv.num_edge_moves, m_.num_edges());
  apply_moves(stamp_, mv.edges, mv.num_edge_moves, m_.num_edges());
  apply_moves(label_, mv.faces, mv.num_face_moves, m_.num_faces());
  apply_moves(lost_edge_, mv.vertices, mv.num_vertex_moves, m_.num_vertices());
  for (std::uint32_t& e : follow)
    for (std::size_t i = 0; i < mv.num_edge_moves; ++i)
      if (e == mv.edges[i].from) {
        e = mv.edges[i].to;
        break;
      }
}

bool Conformer::prune_vertex(Vertex v) {
  if (m_.is_isolated(v) || m_.is_boundary(v)) return false;
  // Its two crease edges, to p and q; walking clockwise from [v, p], the
  // faces up to [v, q] are one side (fan 0), the rest the other.
  Halfedge hp, hq;
  const Halfedge start = m_.halfedge(v);
  Halfedge g = start;
  do {
    if (segment_[HalfedgeMesh::edge(g).idx()] != kNone) {
      if (!hp.is_valid()) {
        hp = g;
      } else if (!hq.is_valid()) {
        hq = g;
      } else {
        return false;
      }
    }
    g = m_.rotate_cw(g);
  } while (g != start);
  if (!hq.is_valid() ||
      segment_[HalfedgeMesh::edge(hp).idx()] != segment_[HalfedgeMesh::edge(hq).idx()])
    return false;
  const Vertex pv = m_.tip(hp), qv = m_.tip(hq);
  const Vec3& p = pos_[pv];
  const Vec3& q = pos_[qv];
  // Without v, [p, q]'s apex in each fan is the vertex of its rim that sees
  // it at the largest angle (the region's constrained Delaunay triangle on
  // it), so the sum of the two largest angles must not exceed pi: the sum of
  // their smallest cotangents >= 0. A rounded filter: the exact tests of
  // the queues decide below.
  double min_cot[2] = {std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity()};
  std::uint32_t lab[2] = {kNone, kNone};
  int side = 0;
  g = m_.rotate_cw(hp);
  while (true) {
    const std::uint32_t l = label(g);
    if (l == kWild || (lab[side] != kNone && l != lab[side])) return false;
    lab[side] = l;
    if (g == hq) {
      side = 1;
    } else if (g == hp) {
      break;
    } else {
      const Vec3& x = pos_[m_.tip(g)];
      const Vec3 u = p - x, w = q - x;
      min_cot[side] = std::min(min_cot[side], u.dot(w) / u.cross(w).norm());
    }
    g = m_.rotate_cw(g);
  }
  if (lab[0] == lab[1] || !(min_cot[0] + min_cot[1] >= -1e-9)) return false;

  // Flip v's fans down to one face each side, then unsplit.
  g = start;
  do {
    record_input_edges(m_.tip(g));
    g = m_.rotate_cw(g);
  } while (g != start);
  std::vector<std::uint32_t>& touched = prune_edges_;
  touched.clear();
  bool reduced = true;
  while (m_.valence(v) > 4 && reduced && !out_of_operations()) {
    reduced = false;
    const Halfedge s0 = m_.halfedge(v);
    g = s0;
    do {
      const Edge e = HalfedgeMesh::edge(g);
      // Never the last face of a fan: that flip would join p and q through
      // v, a straight angle (rounding would decide its orientation).
      const Vertex c = m_.tip(m_.next(g)), d = m_.tip(m_.next(HalfedgeMesh::twin(g)));
      const bool joins_pq = (c == pv && d == qv) || (c == qv && d == pv);
      if (!joins_pq && segment_[e.idx()] == kNone && m_.can_flip(e) && flip_keeps_region(e)) {
        mark_lost_edge(m_.tail(g));
        mark_lost_edge(m_.tip(g));
        m_.flip(e);
        ++ops_;
        ++rep_.swaps;
        touched.push_back(e.idx());
        reduced = true;
        break;
      }
      g = m_.rotate_cw(g);
    } while (g != s0);
  }
  const Halfedge into = HalfedgeMesh::twin(hp);  // p -> v; crease edges are never flipped
  bool merged = false;
  const Vec3 x = pos_[v];
  if (m_.valence(v) == 4 && m_.can_unsplit(into)) {
    // The merged faces (p, q, c) and (q, p, d) turn as (p, v, c) and
    // (v, p, d) do, each seen from a point off its own plane.
    const Vec3& c = pos_[m_.tip(m_.next(into))];
    const Vec3& d = pos_[m_.tip(m_.next(hp))];
    merged = PlaneTurn(p, x, c).same(p, q, c) && PlaneTurn(x, p, d).same(q, p, d);
  }
  std::vector<std::uint32_t>& live = prune_live_;
  if (merged) {
    touched.push_back(HalfedgeMesh::edge(into).idx());
    unsplit(into, touched);
    for (const std::uint32_t e : touched) consider_quad(Edge(e));
    drain_planar();
    take_live_splits(live);
    if (live.empty()) {
      ++rep_.vertices_removed;
      return true;
    }
    // Not locally Delaunay somewhere: v goes back where it was, and the
    // regions' flips give back their triangulations (unique up to ties, so
    // every crease sees the same apex angles as before).
    split_at(Edge(touched.back()), x);
    touched.pop_back();
  } else {
    for (const std::uint32_t e : touched) consider_quad(Edge(e));
  }
  drain_planar();
  take_live_splits(live);
  for (const std::uint32_t e : live) consider(Edge(e));
  return false;
}

void Conformer::prune() {
  const std::size_t n_in = rep_.input.vertices;
  // Sweeps from the last added vertex down, each trying the vertices that
  // lost an edge since they were last tried, until one removes nothing; each
  // sweep but the last removes one or more, so they are at most the added
  // vertices in number.
  std::size_t removed;
  do {
    removed = rep_.vertices_removed;
    for (std::size_t i = m_.num_vertices(); i-- > n_in && !out_of_operations();) {
      if (!lost_edge_[i]) continue;
      lost_edge_[i] = 0;
      (void)prune_vertex(Vertex(static_cast<std::uint32_t>(i)));
    }
  } while (rep_.vertices_removed > removed && !out_of_operations());
}

void Conformer::run(const FaceCheck& check_face) {
  const auto t_start = t_start_ = last_report_ = Clock::now();
  // Started first, so that it is running by the first scan (ScanHelper).
  std::optional<ScanHelper> helper;
  if (m_.num_edges() >= kScanTwoThreadsMinEdges) helper.emplace();
  ScanHelper* const second = helper ? &*helper : nullptr;
  rep_.conforming = true;
  max_ops_ = opt_.max_operations ? opt_.max_operations : 1'000'000 + 50 * m_.num_edges();
  rep_.max_operations = max_ops_;
  max_vertices_ = vertex_bound(opt_, m_.num_vertices());
  rep_.max_vertices = max_vertices_;
  max_surface_swaps_ =
      opt_.max_surface_swaps ? opt_.max_surface_swaps : 10 * m_.num_edges() + 1000;
  if (opt_.preserve_geometry && opt_.tolerance > 0) {
    // Rounded down, so that a bound that passes the test is within D.
    diagonal_ = used_bbox_diagonal(m_, pos_);
    tolerance_ = opt_.tolerance * diagonal_ * (1 - 0x1.0p-40);
  }
  rep_.input = mesh_counts(m_);
  // Room for a typical refinement (a fifth more vertices) without regrowth.
  const std::size_t nv = m_.num_vertices(), ne = m_.num_edges(), nf = m_.num_faces();
  m_.reserve(nv + nv / 5, ne + 3 * (nv / 5), nf + 2 * (nv / 5));
  pos_.reserve(nv + nv / 5);
  prune_wanted_ = opt_.prune && opt_.preserve_geometry && opt_.split_rule == SplitRule::lens;
  const std::size_t face_room = nf + 2 * (nv / 5), edge_room = ne + 3 * (nv / 5),
                    stamp_room = edge_room + 1024, vertex_room = prune_wanted_ ? nv + nv / 5 : 0;
  // One block for the five arrays, all filled below, and the segments: in a
  // fresh process a 4 KiB page cost 13 us to fault here, a 2 MiB one 0.15 ms,
  // and apart the arrays are each too small for a huge page (horse.ply:
  // 2.3 MiB together, 0.7 MiB the largest). The arena makes the block whole
  // huge pages once it is above one MiB, so that what the refinement appends
  // is in huge pages too (docs/design.md, "Page faults").
  using A = detail::HugeArena;
  const std::size_t segment_room = std::max<std::size_t>(1024, ne / 8);
  const std::size_t arena_bytes = A::footprint(face_room * sizeof(std::uint32_t)) +
                                  A::footprint(edge_room * sizeof(std::uint32_t)) +
                                  A::footprint(stamp_room * sizeof(std::uint32_t)) +
                                  A::footprint(nv * sizeof(double)) + A::footprint(vertex_room) +
                                  A::footprint(segment_room * sizeof(Segment));
  arena_.reserve(arena_bytes);
  input_min_edge_.reserve(nv);
  if (prune_wanted_) {
    lost_edge_.reserve(vertex_room);
    lost_edge_.assign(nv, 0);
  }
  label_.reserve(face_room);
  segment_.reserve(edge_room);
  stamp_.reserve(stamp_room);
  stamp_.assign(ne, 0);  // after the reserve, which would copy it otherwise
  // A segment per input edge split.
  segments_.reserve(segment_room);

  auto t0 = Clock::now();
  // Regions and input edge lengths are found where the refinement needs them.
  label_.assign(nf, kUnknown);
  segment_.assign(ne, kNone);
  input_min_edge_.assign(nv, std::numeric_limits<double>::quiet_NaN());
  SurfaceStats stats;
  std::vector<std::uint32_t> nld;
  {
    ScanResult scan = scan_mesh(m_, pos_, {check_boundary(), check_face, 0, second});
    stats = scan.stats;
    nld = std::move(scan.nld);
  }
  rep_.nld_edges_before = nld.size();
  // The input edge lengths, if recorded at once, on the helper while the
  // NLD edges are queued (which reads neither them nor anything they write);
  // on this thread if the helper has not got to it by then.
  const bool record_all = nld.size() > ne / kEagerMinEdgeShare;
  std::atomic<bool> recorded{false};
  const std::function<void()> record = [&] {
    record_all_input_edges();
    recorded.store(true, std::memory_order_release);
  };
  if (record_all && second != nullptr) second->post(&record);
  // Prefetched a few edges ahead, as in drain().
  for (std::size_t i = 0; i < nld.size(); ++i) {
    if (i + 16 < nld.size()) prefetch_edge(nld[i + 16]);
    if (i + 8 < nld.size()) prefetch_edge_points(nld[i + 8]);
    queue(Edge(nld[i]));
  }
  rep_.angles_before = stats.angles;
  rep_.area_before = stats.area;
  rep_.seconds_verify += seconds_since(t0);
  if (record_all) {
    t0 = Clock::now();
    if (second != nullptr) second->finish();
    if (!recorded.load(std::memory_order_acquire)) record_all_input_edges();
    t_split_ += seconds_since(t0);
  }
  const TouchGuard touch_guard{*this};
  if (second != nullptr) start_touching(second, nld.size());

  rep_.status = MakeDelaunayStatus::converged;
  bool stats_current = true;
  bool prune_pending = prune_wanted_;
  while (true) {
    if (planar_.empty() && surface_.empty() && splits_.empty() && forced_.empty()) {
      if (rep_.passes == 0) break;
      stop_touching();  // the helper is wanted for the scan
      t0 = Clock::now();
      const ScanResult scan = scan_mesh(m_, pos_, {check_boundary(), {}, 0, second});
      const std::size_t missed = scan.nld.size();
      for (std::uint32_t e : scan.nld) queue(Edge(e));
      stats = scan.stats;
      rep_.seconds_verify += seconds_since(t0);
      stats_current = missed == 0;
      if (missed == 0) break;
    }
    if (rep_.passes >= opt_.max_passes) {
      rep_.status = MakeDelaunayStatus::max_passes_reached;
      break;
    }
    ++rep_.passes;
    stats_current = false;
    const std::size_t swaps0 = pass_swaps0_ = rep_.swaps;
    const std::size_t splits0 = pass_splits0_ = rep_.refined.total();
    drain();
    // Pruning once, in the pass that first empties the queues; an undone
    // removal re-queues what the regions' flips did not restore, if anything.
    if (prune_pending && planar_.empty() && surface_.empty() && splits_.empty() &&
        forced_.empty() && !out_of_operations()) {
      prune_pending = false;
      stop_touching();
      if (second != nullptr) second->expect_work();  // the final scan follows
      t0 = Clock::now();
      prune();
      t_split_ += seconds_since(t0);
      drain();
    }
    if (opt_.on_pass) {
      last_report_ = Clock::now();
      opt_.on_pass(PassProgress{rep_.passes, rep_.swaps - swaps0, rep_.refined.total() - splits0,
                                m_.num_vertices(),
                                splits_.size() + forced_.size() + surface_.size(),
                                rep_.area_before + area_change_, seconds_since(t_start)});
    }
    if (out_of_operations()) {
      rep_.status = stop_status(stuck_, grown_);
      break;
    }
  }
  rep_.surface_swaps_exhausted = surface_swap_mode() && rep_.surface_swaps >= max_surface_swaps_;
  if (tolerance_ > 0 && !label_error_.empty())
    rep_.surface_error_bound =
        std::nextafter(*std::max_element(label_error_.begin(), label_error_.end()) / diagonal_,
                       std::numeric_limits<double>::infinity());
  rep_.seconds_swap = t_flip_;
  rep_.seconds_refine = t_split_;

  t0 = Clock::now();
  if (rep_.status != MakeDelaunayStatus::converged) {
    std::size_t remaining = 0;
    for (std::size_t i = 0; i < m_.num_edges(); ++i)
      remaining += needs_work(Edge(static_cast<std::uint32_t>(i)));
    rep_.nld_edges_remaining = remaining;
    if (remaining == 0) rep_.status = MakeDelaunayStatus::converged;
  }
  if (!stats_current) stats = surface_stats(m_, pos_);
  rep_.angles_after = stats.angles;
  rep_.area_after = stats.area;
  rep_.output = mesh_counts(m_);
  rep_.vertices_added = rep_.output.vertices - rep_.input.vertices;
  rep_.seconds_verify += seconds_since(t0);
  if (prov_) prov_->finish(rep_);
}

}  // namespace

void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report, const FaceCheck& check_face) {
  Conformer(mesh, positions, options, report).run(check_face);
}

}  // namespace delmesh::detail
