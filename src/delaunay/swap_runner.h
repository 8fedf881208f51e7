#pragma once
// Internal: the swap mode's runner (Algorithm 1, Section 4.2.1): the queue,
// stamps and work lists, the swap phase, the parallel first pass
// (parallel_pass.cpp) and TetRefine (make_delaunay.cpp). The loop itself is
// run_passes (pass_driver.h).

#include <array>
#include <atomic>
#include <chrono>
#include <limits>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/prefetch.h"
#include "certificate.h"
#include "core/workers.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "excess_key.h"
#include "pass_driver.h"
#include "provenance.h"
#include "refine_points.h"
#include "scan.h"
#include "swap_queue.h"
#include "delmesh/core/growth.h"

namespace delmesh::detail {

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
  ScanResult check_all();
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
      certified(e);
      return;
    }
    queue(e);
  }
  // check_all's certificate (certificate.h): every change to an edge's
  // faces (a swap, a split) marks it first.
  void changed(Edge e) { certificate_.changed(e, m_.num_edges()); }
  void certified(Edge e) { certificate_.certified(e); }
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
  void prepare_parts(std::uint64_t mult, const std::vector<std::uint64_t>& mixed);
  std::size_t parallel_swaps();
  // During a long pass: on_pass with done = false, at most once per
  // progress_interval (from the calling thread only), the pass's `swaps` and
  // `refinements` so far.
  void report_running(std::size_t swaps, std::size_t refinements = 0) {
    clock_.report_running(opt_, [&](double seconds) {
      return PassProgress{rep_.passes, swaps, refinements, m_.num_vertices(), queue_.size(),
                          opt_.progress_area ? rep_.area_before + area_change_
                                             : std::numeric_limits<double>::quiet_NaN(),
                          seconds};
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
    if (opt_.on_pass && opt_.progress_area) {
      const Halfedge fh = HalfedgeMesh::halfedge(e, 0);
      const Face f0 = m_.face(fh), f1 = m_.face(HalfedgeMesh::twin(fh));
      const double area_old = face_area(m_, pos_, f0) + face_area(m_, pos_, f1);
      m_.flip(e);
      area += face_area(m_, pos_, f0) + face_area(m_, pos_, f1) - area_old;
    } else {
      m_.flip(e);
    }
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const std::array<Edge, 4> sides{
        HalfedgeMesh::edge(m_.next(h)), HalfedgeMesh::edge(m_.next(m_.next(h))),
        HalfedgeMesh::edge(m_.next(t)), HalfedgeMesh::edge(m_.next(m_.next(t)))};
    changed(e);  // LD by Lemma 6, but left to check_all to confirm
    for (const Edge x : sides) changed(x);
    for (const Edge x : sides) recheck(x);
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
  // Stage distances in pops (docs/design.md, "Speed").
  static constexpr std::array<std::size_t, 5> kPf{32, 24, 16, 8, 4};
  std::size_t refine_phase(std::size_t swaps);
  // The one place a vertex is added (the run stops instead where no double
  // lies at the point or the growth bound would be passed).
  void split_at(Edge e, const Vec3& point, std::vector<std::uint32_t>& touched) {
    if (!may_grow(m_, 1) || !splittable(m_, pos_, e, point, rep_)) return;
    const Halfedge h = split_edge(m_, pos_, e, point);
    if (prov_) prov_->on_split(m_, pos_, h);
    const std::size_t first = touched.size();
    collect_around(m_.tip(h), touched);
    for (std::size_t i = first; i < touched.size(); ++i) changed(Edge(touched[i]));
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
  detail::EdgeCertificate certificate_;
  std::vector<std::uint32_t> refine_;
  double area_change_ = 0.0;  // sum of the area changes of all swaps
  const detail::FaceCheck* check_face_ = nullptr;  // for the first scan
  detail::ProgressClock clock_;
  // Where each added vertex lies (MakeDelaunayOptions::record_provenance).
  std::unique_ptr<detail::Provenance> prov_ = detail::Provenance::make(m_, opt_, false);
};

}  // namespace delmesh::detail
