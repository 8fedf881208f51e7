#pragma once
// Internal: the outer loop of Algorithm 1 (Section 4.2.1), shared by both
// runners: scan, queue, passes within the budget, a full exact scan as the
// loop condition, and the report. A mode (swaps and TetRefine in
// make_delaunay.cpp, the geometry-preserving refinement in conforming.cpp)
// supplies the queues and the pass through a small interface (run_passes).

#include <chrono>
#include <cstddef>
#include <vector>

#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/predicates.h"
#include "scan.h"
#include "split_point.h"

namespace delmesh::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The growth bound that applies (MakeDelaunayOptions::max_vertices): four
// times the most the corpus and the generated families need (docs/design.md,
// "Growth bound"), and room for small inputs.
inline std::size_t vertex_bound(const MakeDelaunayOptions& options, std::size_t input_vertices) {
  return options.max_vertices ? options.max_vertices : 16 * input_vertices + 10'000;
}

// The operation budget that applies (MakeDelaunayOptions::max_operations).
inline std::size_t operation_budget(const MakeDelaunayOptions& options, std::size_t input_edges) {
  return options.max_operations ? options.max_operations : 1'000'000 + 50 * input_edges;
}

// True if e must be handled: interior NLD, or (boundary edges checked) an
// obtuse boundary edge.
inline bool needs_work(const HalfedgeMesh& m, const Positions& pos, Edge e, bool check_boundary) {
  if (m.is_boundary(e) && !check_boundary) return false;
  return !is_locally_delaunay(m, pos, e);
}

// True if swapping interior edge e would make a face of zero area: an
// endpoint of e lies on the line through the apexes c and d (exact test; it
// also holds where two of the points coincide). That needs the four points
// coplanar, and where e's faces lie side by side in their plane an NLD
// edge's quad is strictly convex and its swap proper: it happens where the
// two faces fold onto one side of e (a flat mesh whose coordinates were
// rounded). A face with an angle of 0 or pi is one that no later decision
// can take (validate_input refuses it), so the swap runner counts such an
// edge as unswappable (Runner::blocked_reason) and splits it, and the
// preserving runner makes no such surface swap (Conformer::surface_flip).
inline bool swap_makes_zero_area_face(const HalfedgeMesh& m, const Positions& pos, Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const Vec3& c = pos[m.tip(m.next(h))];
  const Vec3& d = pos[m.tip(m.next(t))];
  return collinear(c, d, pos[m.tail(h)]) || collinear(c, d, pos[m.tip(h)]);
}

// The star walk after a split: visit(h) for every halfedge h out of v,
// clockwise from m.halfedge(v).
template <class Visit>
void for_each_outgoing(const HalfedgeMesh& m, Vertex v, Visit&& visit) {
  const Halfedge start = m.halfedge(v);
  Halfedge h = start;
  do {
    visit(h);
    h = m.rotate_cw(h);
  } while (h != start);
}

// A run's limits (operations, vertices) and whether one stopped it. A runner
// derives from it, so that its counters read as its own members.
class RunBudget {
 public:
  [[nodiscard]] bool out_of_operations() const { return ops_ >= max_ops_ || stuck_ || grown_; }
  // Why a run that ran out of a bound stopped.
  [[nodiscard]] MakeDelaunayStatus stop_status() const {
    return stuck_   ? MakeDelaunayStatus::split_not_representable
           : grown_ ? MakeDelaunayStatus::max_vertices_reached
                    : MakeDelaunayStatus::max_operations_reached;
  }

 protected:
  void set_limits(const MakeDelaunayOptions& opt, const HalfedgeMesh& m, MakeDelaunayReport& rep) {
    max_ops_ = operation_budget(opt, m.num_edges());
    rep.max_operations = max_ops_;
    max_vertices_ = vertex_bound(opt, m.num_vertices());
    rep.max_vertices = max_vertices_;
  }
  // False, and the run stops (max_vertices_reached), when `added` more
  // vertices would pass the growth bound.
  bool may_grow(const HalfedgeMesh& m, std::size_t added) {
    if (m.num_vertices() + added <= max_vertices_) return true;
    grown_ = true;
    return false;
  }
  // The run stops (split_not_representable) at edge e, for `why`.
  void not_representable(const HalfedgeMesh& m, Edge e, UnsplittableReason why,
                         MakeDelaunayReport& rep) {
    stuck_ = true;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    rep.unsplittable = {m.tail(h), m.tip(h)};
    rep.unsplittable_reason = why;
  }
  // False, and the run stops, when the rounded split point would make a
  // degenerate face (split_point_problem).
  bool splittable(const HalfedgeMesh& m, const Positions& pos, Edge e, const Vec3& point,
                  MakeDelaunayReport& rep) {
    const UnsplittableReason why = split_point_problem(m, pos, e, point);
    if (why == UnsplittableReason::none) return true;
    not_representable(m, e, why, rep);
    return false;
  }

  std::size_t ops_ = 0;
  std::size_t max_ops_ = 0;
  std::size_t max_vertices_ = 0;
  bool stuck_ = false;  // a split point was not representable
  bool grown_ = false;  // a split would have passed max_vertices_
};

// When the run began, and when on_pass was last called (in or after a pass).
class ProgressClock {
 public:
  void start() { start_ = last_ = Clock::now(); }
  [[nodiscard]] double elapsed() const { return seconds_since(start_); }
  void reported() { last_ = Clock::now(); }
  // During a long pass: on_pass with done = false, at most once per
  // progress_interval; make(seconds) gives the progress.
  template <class Make>
  [[gnu::cold, gnu::noinline]] void report_running(const MakeDelaunayOptions& opt, Make&& make) {
    if (!opt.on_pass) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < opt.progress_interval) return;
    last_ = now;
    PassProgress p = make(std::chrono::duration<double>(now - start_).count());
    p.done = false;
    opt.on_pass(p);
  }

 private:
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
};

// What one pass did, for on_pass.
struct PassCounts {
  std::size_t swaps = 0;
  std::size_t refinements = 0;
  std::size_t queued = 0;    // left in the queues
  double area_change = 0.0;  // of the surface, by every swap so far
};

// Fills `rep` (all but seconds_total and what the mode reports itself) by
// Algorithm 1's loop over `mode`, which provides:
//   SurfaceStats first_scan();        the first exact scan; queues its NLD edges
//                                     (statistics: first_scan_statistics(opt))
//   bool idle() const;                nothing queued
//   ScanResult check_all();           the loop condition: every NLD edge, by
//                                     increasing index (statistics: opt.statistics)
//   void queue_scan(const std::vector<std::uint32_t>& nld);   a later scan's edges
//   PassCounts pass();                one pass: swaps, then refinement
//   bool out_of_operations() const;   MakeDelaunayStatus stop_status() const;
//   bool needs_work(Edge) const;
// Whether the first scan computes the statistics: when the caller asked, or
// for the area of the progress reports (PassProgress::area starts from it).
inline bool first_scan_statistics(const MakeDelaunayOptions& opt) {
  return opt.statistics || (opt.on_pass && opt.progress_area);
}

template <class Mode>
void run_passes(Mode& mode, const HalfedgeMesh& m, const Positions& pos,
                const MakeDelaunayOptions& opt, MakeDelaunayReport& rep, ProgressClock& clock) {
  SurfaceStats stats = mode.first_scan();
  if (opt.statistics) rep.angles_before = stats.angles;
  rep.area_before = stats.area;
  rep.status = MakeDelaunayStatus::converged;
  bool stats_current = true;  // `stats` describes the current mesh
  while (true) {
    if (mode.idle()) {
      // Algorithm 1's loop condition, by exact tests of every edge (or of
      // every edge not certified since the first scan), so that a queue that
      // missed an edge cannot end the run; the final statistics are computed
      // alongside and kept if the check finds nothing.
      if (rep.passes == 0) break;  // the initial scan found nothing
      const auto t0 = Clock::now();
      const ScanResult scan = mode.check_all();
      const std::size_t missed = scan.nld.size();
      mode.queue_scan(scan.nld);
      stats = scan.stats;
      rep.seconds_verify += seconds_since(t0);
      stats_current = missed == 0;
      if (missed == 0) break;
    }
    if (rep.passes >= opt.max_passes) {
      rep.status = MakeDelaunayStatus::max_passes_reached;
      break;
    }
    ++rep.passes;
    stats_current = false;
    const PassCounts done = mode.pass();
    if (opt.on_pass) {
      clock.reported();
      opt.on_pass(PassProgress{rep.passes, done.swaps, done.refinements, m.num_vertices(),
                               done.queued, rep.area_before + done.area_change, clock.elapsed()});
    }
    if (mode.out_of_operations()) {
      rep.status = mode.stop_status();
      break;
    }
  }

  const auto t0 = Clock::now();
  if (rep.status == MakeDelaunayStatus::converged) {
    rep.nld_edges_remaining = 0;  // confirmed by the last full scan
  } else {
    std::size_t remaining = 0;
    for (std::size_t i = 0; i < m.num_edges(); ++i)
      remaining += mode.needs_work(Edge(static_cast<std::uint32_t>(i)));
    rep.nld_edges_remaining = remaining;
    if (remaining == 0) rep.status = MakeDelaunayStatus::converged;
  }
  if (opt.statistics) {
    if (!stats_current) stats = surface_stats(m, pos);
    rep.angles_after = stats.angles;
    rep.area_after = stats.area;
  } else {
    rep.area_before = 0.0;  // computed only for the progress reports
  }
  rep.output = mesh_counts(m);
  rep.vertices_added = rep.output.vertices - rep.input.vertices;
  rep.seconds_verify += seconds_since(t0);
}

}  // namespace delmesh::detail
