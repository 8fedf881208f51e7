// Algorithm 1 (Section 4.2.1): passes of prioritized Delaunay swaps followed by
// refinement of what could not be swapped, until a full exact scan finds no
// NLD edge. The loop itself is run_passes (pass_driver.h); Runner is the swap
// mode: the queue, stamps and work lists, the swap phase and TetRefine.

#include "core/prefetch.h"
#include "delmesh/delaunay/make_delaunay.h"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <queue>
#include <span>
#include <vector>

#include "conforming.h"
#include "core/workers.h"
#include "excess_key.h"
#include "pass_driver.h"
#include "provenance.h"
#include "refine_points.h"
#include "run_scale.h"
#include "scan.h"
#include "swap_queue.h"
#include "delmesh/core/errors.h"
#include "delmesh/core/growth.h"
#include "geometry/power_scale.h"

namespace delmesh {
namespace {

using detail::Clock;
using detail::scan_mesh;
using detail::ScanResult;
using detail::seconds_since;
using detail::QueueEntry;

// The first pass is cut into parts on meshes of at least this many edges
// whose first scan finds at least this many NLD edges (below, the merge costs
// more than the parts save). The number of parts depends on the mesh only
// (never on the threads, so neither does the output): one per kPartVertices
// vertices, at least kMinParts, and at most kMaxParts (part numbers are
// bytes).
constexpr std::size_t kPartsMinEdges = 100000, kPartsMinNld = 16384;
constexpr std::size_t kMinParts = 8, kMaxParts = 254, kPartVertices = 65536;
// The first scan's NLD edges are keyed in this many slices, merged in order.
constexpr std::size_t kKeySlices = 16;

// Why an NLD edge cannot simply be swapped.
enum class Blocked { none, boundary, unswappable };

class Runner : public detail::RunBudget {
public:
  Runner(HalfedgeMesh& m, Positions& pos, const MakeDelaunayOptions& opt, MakeDelaunayReport& rep,
         detail::Workers& workers)
      : m_(m), pos_(pos), opt_(opt), rep_(rep), workers_(workers) {}

  void run(const detail::FaceCheck& check_face);

  // The mode interface of run_passes.
  SurfaceStats first_scan();
  [[nodiscard]] bool idle() const {
    return queue_.empty() && refine_.empty() && first_nld_.empty();
  }
  detail::ScanOptions rescan_options() const { return {check_boundary(), {}, 0, &workers_}; }
  void queue_scan(const std::vector<std::uint32_t>& nld) { queue_all(nld); }
  detail::PassCounts pass();
  bool needs_work(Edge e) const { return detail::needs_work(m_, pos_, e, check_boundary()); }

private:
  bool check_boundary() const { return opt_.boundary == BoundaryMode::split; }

  Blocked blocked_reason(Edge e) const;

  // Queue e for a swap (interior, not blocked) or for refinement. Every change
  // to e's faces comes here, so a queue entry whose stamp is current is for an
  // edge still NLD: an LD edge's entry is made stale.
  void consider(Edge e) {
    if (!needs_work(e)) {
      if (e.idx() < stamp_.size()) ++stamp_[e.idx()];
      return;
    }
    queue(e);
  }
  // Queue an edge known to need work. Whether an interior edge can be
  // swapped is asked when it is popped, once (the mesh may change before then
  // anyway): the opposing-edge search is a large part of a swap
  // (docs/design.md, "Speed").
  void queue(Edge e) {
    if (m_.is_boundary(e)) {
      refine_.push_back(e.idx());
    } else {
      push(e);
    }
  }
  QueueEntry entry(Edge e) {
    if (stamp_.size() <= e.idx()) detail::grow_to(stamp_, m_.num_edges(), std::uint32_t{0});
    return {detail::excess_key(m_, pos_, e), e.idx(), ++stamp_[e.idx()]};
  }
  void push(Edge e) { queue_.push(entry(e)); }
  // Queue a scan's edges (each known to need work) as queue() would, in one
  // bulk fill.
  void queue_all(const std::vector<std::uint32_t>& edges) {
    std::vector<QueueEntry> entries;
    detail::reserve_huge(entries, edges.size());
    for (const std::uint32_t i : edges) {
      if (m_.is_boundary(Edge(i))) {
        refine_.push_back(i);
      } else {
        entries.push_back(entry(Edge(i)));
      }
    }
    queue_.bulk(std::move(entries));
  }
  // Every edge whose opposite angles changed around vertex v (after a split):
  // the edges at v and the edges opposite v in its faces.
  void collect_around(Vertex v, std::vector<std::uint32_t>& out) const {
    detail::for_each_outgoing(m_, v, [&](Halfedge h) {
      out.push_back(HalfedgeMesh::edge(h).idx());
      if (!m_.is_boundary(h)) out.push_back(HalfedgeMesh::edge(m_.next(h)).idx());
    });
  }

  std::size_t swap_phase();

  // The first pass's swaps in parts that the workers take as they go
  // (docs/design.md, "Parallel first pass"). The vertices are cut into parts
  // of consecutive indices; a vertex is a core vertex of its part when no neighbour is in
  // another. A part's queue holds only edges whose quad has four core
  // vertices of that part: such a swap changes faces whose vertices are all
  // of the part, and makes its four vertices neighbours of each other only,
  // so a core vertex stays one, and no part reads what another writes.
  // Every other NLD edge waits for the sequential queue.
  // A cache line apart: two workers pop and count in neighbouring parts.
  struct alignas(64) PartWorker {
    detail::SwapQueue queue;
    std::vector<QueueEntry> deferred;  // NLD edges of no part's core
    std::vector<std::uint32_t> refine;
    std::size_t swaps = 0;
    double area_change = 0.0;
  };
  static constexpr std::uint8_t kNoPart = 0xff;
  [[nodiscard]] std::uint32_t part_of(Vertex v) const {
    return static_cast<std::uint32_t>((std::uint64_t{v.idx()} * part_mult_) >> 32);
  }
  [[nodiscard]] bool core(std::uint32_t part, Vertex v) const {
    const std::uint32_t i = v.idx();
    return part_of(v) == part && ((border_[i >> 6] >> (i & 63)) & 1u) == 0;
  }
  // The part whose queue may hold interior edge e, or kNoPart.
  [[nodiscard]] std::uint8_t owner(Edge e) const {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const std::uint32_t part = part_of(m_.tail(h));
    const bool all = core(part, m_.tail(h)) && core(part, m_.tip(h)) &&
                     core(part, m_.tip(m_.next(h))) && core(part, m_.tip(m_.next(t)));
    return all ? static_cast<std::uint8_t>(part) : kNoPart;
  }
  void prepare_parts(std::uint64_t mult, const std::vector<std::uint32_t>& mixed);
  std::size_t parallel_swaps();
  // During a long pass: on_pass with done = false, at most once per
  // progress_interval (from the calling thread only), the pass's `swaps` and
  // `refinements` so far.
  void report_running(std::size_t swaps, std::size_t refinements = 0) {
    clock_.report_running(opt_, [&](double seconds) {
      return PassProgress{rep_.passes, swaps, refinements, m_.num_vertices(), queue_.size(),
                          rep_.area_before + area_change_, seconds};
    });
  }
  void swap_part(std::uint32_t part, PartWorker& w, std::size_t budget);
  // Swaps e (swappable), adds the change of area to `area` where the passes
  // report it (on_pass), and hands the new quad's four sides to `recheck`.
  // The new edge is strictly LD (Lemma 6: the angles of a space quad sum to
  // at most 2 pi), and the popped entry was its only current one. Never
  // found otherwise on the corpus and the generated families; were it to
  // happen, the final full scan would find it.
  template <class Recheck>
  void swap_and_recheck(Edge e, double& area, Recheck&& recheck) {
    if (opt_.on_pass) {
      const Halfedge fh = HalfedgeMesh::halfedge(e, 0);
      const Face f0 = m_.face(fh), f1 = m_.face(HalfedgeMesh::twin(fh));
      const double area_old = face_area(m_, pos_, f0) + face_area(m_, pos_, f1);
      m_.flip(e);
      area += face_area(m_, pos_, f0) + face_area(m_, pos_, f1) - area_old;
    } else {
      m_.flip(e);
    }
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    recheck(HalfedgeMesh::edge(m_.next(h)));
    recheck(HalfedgeMesh::edge(m_.next(m_.next(h))));
    recheck(HalfedgeMesh::edge(m_.next(t)));
    recheck(HalfedgeMesh::edge(m_.next(m_.next(t))));
  }
  // The swap phase pops the run in key order, which is random in space, so
  // nearly every swap starts with cache and TLB misses along chains of
  // dependent loads (edge -> next -> tip -> position). Each stage below
  // prefetches one link further for an entry closer to the front, so the
  // data a swap reads, and that of the four edges it re-tests, is in cache
  // when its turn comes. Hints only: the mesh may change before then.
  [[gnu::always_inline]] void prefetch_ahead(const detail::SwapQueue& queue) const {
    const HalfedgeMesh& m = m_;
    auto pos = [&](Halfedge g) { detail::prefetch(&pos_[m.tip(g)]); };
    auto stamp = [&](Halfedge g) {
      detail::prefetch(stamp_.data() + HalfedgeMesh::edge(g).idx());
    };
    auto out = [&](Halfedge g) { return m.next(HalfedgeMesh::twin(g)); };
    const QueueEntry* q;
    if ((q = queue.run_ahead(kPf[0]))) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(q->edge), 0);
      detail::prefetch(m, h);
      stamp(h);
    }
    if ((q = queue.run_ahead(kPf[1]))) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(q->edge), 0), t = HalfedgeMesh::twin(h);
      detail::prefetch(m, m.next(h));
      detail::prefetch(m, m.next(t));
      pos(h);
      pos(t);
      detail::prefetch(m, m.tip(h));
      detail::prefetch(m, m.tip(t));
    }
    if ((q = queue.run_ahead(kPf[2]))) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(q->edge), 0), t = HalfedgeMesh::twin(h);
      const Halfedge h1 = m.next(h), t1 = m.next(t);
      detail::prefetch(m, m.next(h1));
      detail::prefetch(m, m.next(t1));
      pos(h1);
      pos(t1);
      detail::prefetch(m, out(h1));
      detail::prefetch(m, out(t1));
      stamp(h1);
      stamp(t1);
    }
    if ((q = queue.run_ahead(kPf[3]))) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(q->edge), 0), t = HalfedgeMesh::twin(h);
      const Halfedge h1 = m.next(h), t1 = m.next(t);
      const Halfedge h2 = m.next(h1), t2 = m.next(t1);
      detail::prefetch(m, out(h2));
      detail::prefetch(m, out(t2));
      pos(out(h1));
      pos(out(t1));
      stamp(h2);
      stamp(t2);
    }
    if ((q = queue.run_ahead(kPf[4]))) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(q->edge), 0), t = HalfedgeMesh::twin(h);
      const Halfedge o1 = out(m.next(m.next(h)));
      pos(o1);
      pos(out(m.next(m.next(t))));
      detail::prefetch(m, out(o1));
    }
    // can_flip walks around the apex c of the first face, from c -> a; the
    // stages above reach its first two steps, these the next ones.
    for (std::size_t k = 1; k < 4; ++k) {
      if ((q = queue.run_ahead(kPf[4] - k))) {
        Halfedge g = m.next(m.next(HalfedgeMesh::halfedge(Edge(q->edge), 0)));
        for (std::size_t i = 0; i < k + 2; ++i) g = out(g);
        detail::prefetch(m, g);
      }
    }
  }
  // Stage distances in pops (torus-knot-1M: 16 to 40 for the first all
  // measured alike; 64 was slower).
  static constexpr std::array<std::size_t, 5> kPf{32, 24, 16, 8, 4};
  std::size_t refine_phase(std::size_t swaps);
  // The one place a vertex is added (the run stops instead where no double
  // lies at the point or the growth bound would be passed).
  void split_at(Edge e, const Vec3& point, std::vector<std::uint32_t>& touched) {
    if (!may_grow(m_, 1) || !splittable(m_, pos_, e, point, rep_)) return;
    const Halfedge h = split_edge(m_, pos_, e, point);
    if (prov_) prov_->on_split(m_, pos_, h);
    collect_around(m_.tip(h), touched);
    ++ops_;
  }
  void refine_tet(Edge e);
  // Definition 4's split point of boundary edge h (interior side).
  Vec3 boundary_split_point(Halfedge h) const {
    const Halfedge hb = m_.next(h), hc = m_.next(hb);  // b -> c, c -> a
    return detail::boundary_split_point(pos_[m_.tail(h)], pos_[m_.tip(h)], pos_[m_.tip(hb)],
                                        m_.is_boundary(HalfedgeMesh::edge(hc)),
                                        m_.is_boundary(HalfedgeMesh::edge(hb)),
                                        opt_.boundary_split);
  }

  HalfedgeMesh& m_;
  Positions& pos_;
  const MakeDelaunayOptions& opt_;
  MakeDelaunayReport& rep_;
  detail::Workers& workers_;
  detail::SwapQueue queue_;
  std::uint64_t part_mult_ = 0;  // vertex v is in part (v * part_mult_) >> 32
  std::uint32_t num_parts_ = 0;
  std::vector<std::uint64_t> border_;     // a bit per vertex: not a core vertex
  std::vector<std::uint32_t> first_nld_;  // the first scan's NLD edges, for parallel_swaps
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> refine_;
  double area_change_ = 0.0;  // sum of the area changes of all swaps
  const detail::FaceCheck* check_face_ = nullptr;  // for the first scan
  detail::ProgressClock clock_;
  // Where each added vertex lies (MakeDelaunayOptions::record_provenance).
  std::unique_ptr<detail::Provenance> prov_ = detail::Provenance::make(m_, opt_, false);
};

Blocked Runner::blocked_reason(Edge e) const {
  if (m_.is_boundary(e)) return Blocked::boundary;
  if (!m_.can_flip(e)) return Blocked::unswappable;
  return Blocked::none;
}

void Runner::prepare_parts(std::uint64_t mult, const std::vector<std::uint32_t>& mixed) {
  part_mult_ = mult;
  const std::size_t nv = m_.num_vertices();
  num_parts_ = static_cast<std::uint32_t>(((nv - 1) * mult >> 32) + 1);
  border_.assign((nv + 63) / 64, 0);
  // A vertex with a neighbour in another part has a face with vertices in two
  // parts: the scan's mixed faces.
  for (const std::uint32_t f : mixed)
    for (const Vertex v : m_.face_vertices(Face(f)))
      border_[v.idx() >> 6] |= std::uint64_t{1} << (v.idx() & 63);
}

void Runner::swap_part(std::uint32_t part, PartWorker& w, std::size_t budget) {
  auto consider_here = [&](Edge x) {
    if (!needs_work(x)) {
      ++stamp_[x.idx()];
      return;
    }
    if (m_.is_boundary(x)) {
      w.refine.push_back(x.idx());
      return;
    }
    const QueueEntry en{detail::excess_key(m_, pos_, x), x.idx(), ++stamp_[x.idx()]};
    if (owner(x) == part) {
      w.queue.push(en);
    } else {
      w.deferred.push_back(en);
    }
  };
  std::size_t ops = 0;
  while (!w.queue.empty()) {
    if (ops >= budget) {  // the rest goes to the sequential queue, which stops too
      while (!w.queue.empty()) w.deferred.push_back(w.queue.pop());
      break;
    }
    prefetch_ahead(w.queue);
    const QueueEntry top = w.queue.pop();
    const Edge e(top.edge);
    if (top.stamp != stamp_[top.edge]) continue;  // stale
    DELMESH_ASSERT(needs_work(e) && owner(e) == part);
    if (!m_.can_flip(e)) {
      w.refine.push_back(e.idx());
      continue;
    }
    swap_and_recheck(e, w.area_change, consider_here);
    ++w.swaps;
    ++ops;
  }
}

std::size_t Runner::parallel_swaps() {
  const std::vector<std::uint32_t> nld = std::move(first_nld_);
  first_nld_ = {};
  // The scan's list keyed in slices (read only: nothing is swapped yet, so a
  // slice may read the whole mesh), noting each entry's part.
  struct Keyed {
    std::vector<QueueEntry> entries;
    std::vector<std::uint8_t> part;  // per entry: owner(), or kNoPart
    std::vector<std::uint32_t> refine;
  };
  std::vector<Keyed> keyed(kKeySlices);
  workers_.for_each(kKeySlices, [&](std::size_t i) {
    Keyed& k = keyed[i];
    const std::size_t begin = nld.size() * i / kKeySlices;
    const std::size_t end = nld.size() * (i + 1) / kKeySlices;
    detail::reserve_huge(k.entries, end - begin);
    k.part.reserve(end - begin);
    for (std::size_t j = begin; j < end; ++j) {
      const Edge x(nld[j]);
      if (m_.is_boundary(x)) {
        k.refine.push_back(x.idx());
        continue;
      }
      k.entries.push_back({detail::excess_key(m_, pos_, x), x.idx(), ++stamp_[x.idx()]});
      k.part.push_back(owner(x));
    }
  });
  // The parts' runs side by side in one array, and one scatter buffer for
  // their sorts: many small arrays cost a page fault per 4 KiB each in a
  // fresh process, where these two get huge pages.
  std::vector<std::size_t> start(num_parts_ + 1, 0);
  for (const Keyed& k : keyed)
    for (const std::uint8_t p : k.part)
      if (p != kNoPart) ++start[p + 1];
  for (std::uint32_t p = 0; p < num_parts_; ++p) start[p + 1] += start[p];
  std::vector<QueueEntry> runs = detail::huge_vector<QueueEntry>(start[num_parts_]);
  std::vector<QueueEntry> scatter = detail::huge_vector<QueueEntry>(start[num_parts_]);
  {
    std::vector<std::size_t> at(start.begin(), start.end() - 1);
    for (const Keyed& k : keyed)
      for (std::size_t j = 0; j < k.entries.size(); ++j)
        if (k.part[j] != kNoPart) runs[at[k.part[j]]++] = k.entries[j];
  }
  // What a part does depends on nothing but the part, so the result depends
  // neither on which worker took it nor on how many there are. A part's
  // entries come in the scan's order.
  std::vector<PartWorker> parts(num_parts_);
  const std::size_t budget = (max_ops_ - std::min(max_ops_, ops_)) / num_parts_;
  std::atomic<std::size_t> done_swaps{0};  // of the parts finished, for progress
  workers_.for_each(num_parts_, [&](std::size_t item) {
    const auto p = static_cast<std::uint32_t>(item);
    const std::span<QueueEntry> run(runs.data() + start[p], start[p + 1] - start[p]);
    detail::SwapQueue::sort_run(run, {scatter.data() + start[p], run.size()});
    parts[p].queue.bulk_sorted(run);
    swap_part(p, parts[p], budget);
    done_swaps.fetch_add(parts[p].swaps, std::memory_order_relaxed);
    // on_pass stays on the caller's thread; it reads only the shared
    // counter and the report, which no part writes.
    if (workers_.on_caller()) report_running(done_swaps.load(std::memory_order_relaxed));
  });
  // The rest, in a fixed order, for the sequential queue and the refinement.
  std::vector<QueueEntry> rest;
  std::size_t swaps = 0;
  for (const Keyed& k : keyed) {
    for (std::size_t j = 0; j < k.entries.size(); ++j)
      if (k.part[j] == kNoPart) rest.push_back(k.entries[j]);
    refine_.insert(refine_.end(), k.refine.begin(), k.refine.end());
  }
  for (PartWorker& w : parts) {
    rest.insert(rest.end(), w.deferred.begin(), w.deferred.end());
    refine_.insert(refine_.end(), w.refine.begin(), w.refine.end());
    swaps += w.swaps;
    area_change_ += w.area_change;
  }
  ops_ += swaps;
  rep_.parallel_swaps = swaps;
  queue_.bulk(std::move(rest));
  return swaps;
}

std::size_t Runner::swap_phase() {
  std::size_t swaps = 0;
  if (!first_nld_.empty()) swaps = parallel_swaps();
  while (!queue_.empty() && !out_of_operations()) {
    prefetch_ahead(queue_);
    const QueueEntry top = queue_.pop();
    const Edge e(top.edge);
    if (top.stamp != stamp_[top.edge]) continue;  // stale
    DELMESH_ASSERT(needs_work(e));
    if (blocked_reason(e) != Blocked::none) {
      refine_.push_back(e.idx());
      continue;
    }
    swap_and_recheck(e, area_change_, [this](Edge x) { consider(x); });
    ++swaps;
    ++ops_;
    if ((swaps & 0xffff) == 0) report_running(swaps);
  }
  return swaps;
}

void Runner::refine_tet(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  const Vertex p = m_.tail(h), q = m_.tip(h);
  const Vertex u = m_.tip(m_.next(h)), v = m_.tip(m_.next(t));
  // Swap tet (p, q, u, v): faces (p,q,u), (q,p,v) are in the mesh; is either
  // face on [u, v] a face of the tet too?
  const Halfedge uv = m_.find_halfedge(u, v);
  DELMESH_ASSERT(uv.is_valid());
  auto third = [&](Halfedge g) {
    return m_.is_boundary(g) ? Vertex() : m_.tip(m_.next(g));
  };
  const Vertex w1 = third(uv), w2 = third(HalfedgeMesh::twin(uv));
  const bool has_p = w1 == p || w2 == p;
  const bool has_q = w1 == q || w2 == q;
  std::vector<std::uint32_t> touched;
  if (!has_p && !has_q) {
    // 2-exposed (Figure 6): split e where the unfolded diagonal [u, v] crosses it.
    const double tpar = unfolded_crossing_parameter(m_, pos_, e);
    const Vec3 x = pos_[p] + tpar * (pos_[q] - pos_[p]);
    split_at(e, x, touched);
    if (stuck_ || grown_) return;
    ++rep_.refined.exposed2;
  } else {
    // 3-exposed: the endpoint whose faces are all in the tet has valence 3
    // (Figure 7); 4-exposed: the mesh is the tet, treated the same way.
    const Vertex w = has_p ? p : q;
    DELMESH_ASSERT(m_.valence(w) == 3);
    std::array<Edge, 3> edges;
    std::array<Vec3, 3> ends;
    Halfedge g = m_.halfedge(w);
    for (int i = 0; i < 3; ++i, g = m_.rotate_cw(g)) {
      edges[i] = HalfedgeMesh::edge(g);
      ends[i] = pos_[m_.tip(g)];
    }
    const std::array<Vec3, 3> points = detail::exposed3_split_points(pos_[w], ends);
    // All three or none, so that a stop leaves no half-done repair.
    if (!may_grow(m_, 3)) return;
    for (int i = 0; i < 3; ++i)
      if (!splittable(m_, pos_, edges[i], points[i], rep_)) return;
    for (int i = 0; i < 3; ++i) split_at(edges[i], points[i], touched);
    if (has_p && has_q) {
      ++rep_.refined.exposed4;
    } else {
      ++rep_.refined.exposed3;
    }
  }
  for (std::uint32_t x : touched) consider(Edge(x));
}

std::size_t Runner::refine_phase(std::size_t swaps) {
  std::size_t count = 0, steps = 0;
  std::vector<std::uint32_t> touched;
  while (!refine_.empty() && !out_of_operations()) {
    // A repair's split cascade can run for minutes (issue 25). Reports here
    // count a refinement at least, which tells them from the swap phase's.
    if ((++steps & 15) == 0 && count > 0) report_running(swaps, count);
    const Edge e(refine_.back());
    refine_.pop_back();
    if (!needs_work(e)) continue;
    touched.clear();
    switch (blocked_reason(e)) {
      case Blocked::none:
        push(e);  // became swappable: next pass
        continue;
      case Blocked::boundary: {
        Halfedge h = HalfedgeMesh::halfedge(e, 0);
        if (m_.is_boundary(h)) h = HalfedgeMesh::twin(h);
        split_at(e, boundary_split_point(h), touched);
        if (stuck_ || grown_) return count;
        ++rep_.refined.boundary;
        break;
      }
      case Blocked::unswappable:
        refine_tet(e);
        if (stuck_ || grown_) return count;  // not made
        ++count;
        continue;
    }
    ++count;
    for (std::uint32_t x : touched) consider(Edge(x));
  }
  return count;
}

SurfaceStats Runner::first_scan() {
  const auto t0 = Clock::now();
  // A first pass in parts where the scan finds enough NLD edges for them:
  // the vertices in parts of (nearly) equal size, the part of vertex v
  // (v * mult) >> 32 (no division per vertex).
  std::uint64_t mult = 0;
  if (opt_.parallel_swaps && m_.num_edges() >= kPartsMinEdges) {
    const std::size_t parts = std::clamp(m_.num_vertices() / kPartVertices, kMinParts, kMaxParts);
    mult = (std::uint64_t{parts} << 32) / m_.num_vertices();
  }
  ScanResult scan = scan_mesh(m_, pos_, {check_boundary(), *check_face_, mult, &workers_});
  rep_.nld_edges_before = scan.nld.size();
  if (mult != 0 && scan.nld.size() >= kPartsMinNld) {
    prepare_parts(mult, scan.mixed);
    first_nld_ = std::move(scan.nld);
  } else {
    queue_all(scan.nld);
  }
  rep_.seconds_verify += seconds_since(t0);
  return scan.stats;
}

detail::PassCounts Runner::pass() {
  auto t0 = Clock::now();
  const std::size_t swaps = swap_phase();
  rep_.swaps += swaps;
  rep_.seconds_swap += seconds_since(t0);
  t0 = Clock::now();
  const std::size_t refinements = refine_phase(swaps);
  rep_.seconds_refine += seconds_since(t0);
  return {swaps, refinements, queue_.size(), area_change_};
}

void Runner::run(const detail::FaceCheck& check_face) {
  clock_.start();
  check_face_ = &check_face;
  set_limits(opt_, m_, rep_);
  // With the room from_triangles leaves for refinement (a quarter more
  // vertices, three edges each): growing the stamps on the first split
  // copied them into fresh pages (docs/design.md, "Page faults").
  detail::reserve_huge(stamp_, m_.num_edges() + 3 * (m_.num_vertices() / 4));
  stamp_.assign(m_.num_edges(), 0);
  rep_.input = mesh_counts(m_);
  detail::run_passes(*this, m_, pos_, opt_, rep_, clock_);
  if (prov_) prov_->finish(rep_);
}

}  // namespace

MeshCounts mesh_counts(const HalfedgeMesh& mesh) {
  MeshCounts c{mesh.num_vertices(), mesh.num_edges(), mesh.num_faces(), 0};
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i)
    c.isolated_vertices += mesh.is_isolated(Vertex(static_cast<std::uint32_t>(i)));
  return c;
}

const char* to_string(MakeDelaunayStatus status) {
  switch (status) {
    case MakeDelaunayStatus::converged: return "converged";
    case MakeDelaunayStatus::max_passes_reached: return "max_passes_reached";
    case MakeDelaunayStatus::max_operations_reached: return "max_operations_reached";
    case MakeDelaunayStatus::max_vertices_reached: return "max_vertices_reached";
    case MakeDelaunayStatus::split_not_representable: return "split_not_representable";
  }
  return "unknown";
}

MakeDelaunayReport make_delaunay(HalfedgeMesh& mesh, Positions& positions,
                                 const MakeDelaunayOptions& options) {
  const auto t_start = Clock::now();
  const bool conforming = options.preserve_geometry ||
                          options.feature_threshold != -std::numeric_limits<double>::infinity();
  // validate_input's rule, found before anything is changed: the positions
  // first (the predicates need finite coordinates), then each face the first
  // scan does not certify proper (a certified face has no zero angle).
  validate_positions(mesh, positions);
  if (options.threads < 0)
    throw InputError(
        fmt::format("threads {} is negative (0 = all the caller's cores)", options.threads));
  if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance))
    throw InputError(fmt::format("tolerance {} is not a finite number >= 0", options.tolerance));
  if (options.tolerance > 0 && !options.preserve_geometry)
    throw InputError("a tolerance applies only with preserve_geometry");
  const detail::FaceCheck faces = [&](Face f, bool surely_proper) {
    if (!surely_proper) validate_face(mesh, positions, f);
  };
  MakeDelaunayReport rep;
  {
    const detail::RunScale scale(positions);
    MakeDelaunayOptions scaled_options;
    const MakeDelaunayOptions* opt = &options;
    if (scale.active() && options.on_pass) {  // progress in the input's units
      scaled_options = options;
      scaled_options.on_pass = [&](const PassProgress& p) {
        PassProgress q = p;
        q.area = scale.area(p.area);
        options.on_pass(q);
      };
      opt = &scaled_options;
    }
    detail::Workers workers(options.threads);
    if (conforming) {
      detail::run_conforming(mesh, positions, *opt, rep, faces, workers);
    } else {
      Runner(mesh, positions, *opt, rep, workers).run(faces);
    }
    rep.area_before = scale.area(rep.area_before);
    rep.area_after = scale.area(rep.area_after);
  }
  rep.seconds_total = seconds_since(t_start);
  return rep;
}

}  // namespace delmesh
