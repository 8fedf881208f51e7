// Geometry-preserving refinement: the surface is a union of flat regions
// (regions.h). Inside a region edges are flipped (Lawson, planar: the surface
// does not move) until the region is a constrained Delaunay triangulation;
// the region borders (creases and boundary edges) are the constraints, and
// one that is not locally Delaunay is split at a point on it
// (conformer_split.cpp). docs/design.md, "Preserving the geometry", gives the
// termination argument that the split rules follow.
//
// With a feature threshold the same machinery runs, but an edge between two
// regions whose normals agree to the threshold may also be swapped (moving
// the surface), up to a budget; after it only planar flips remain, so the run
// terminates for every threshold. With a tolerance (preserve_geometry) the
// same holds for swaps whose accumulated bound on how far the surface moved
// stays within it.

#include "conforming.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "conformer.h"
#include "delmesh/core/growth.h"
#include "swap_displacement.h"

namespace delmesh::detail {
namespace {

// The first scan's NLD edges above 1/this of the edges: record every input
// vertex's shortest edge in one pass (Constraints::record_all_input_edges).
constexpr std::size_t kEagerMinEdgeShare = 64;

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

}  // namespace

void Conformer::grow() {
  detail::grow_to(regions_.labels(), m_.num_faces(), kWild);
  detail::grow_to(constraints_.per_edge(), m_.num_edges(), kNone);
  detail::grow_to(queues_.stamps(), m_.num_edges(), std::uint32_t{0});
  if (prune_wanted_) detail::grow_to(lost_edge_, m_.num_vertices(), std::uint8_t{0});
}

bool Conformer::surface_flip(Edge e) const {
  if (!surface_swaps_allowed() || is_fixed(e)) return false;
  // A swap into a face of zero area (a fold) is refused as in Algorithm 1
  // (pass_driver.h): the edge is split instead. A planar flip never makes
  // one: its two faces are in one region, side by side.
  if (swap_makes_zero_area_face(m_, pos_, e)) return false;
  if (tolerance_ > 0) return error_after_swap(e) <= tolerance_;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const double dot = face_normal(m_, pos_, m_.face(h)).dot(face_normal(m_, pos_, m_.face(t)));
  return dot >= opt_.feature_threshold;
}

double Conformer::error_after_swap(Edge e) const {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const double before = std::max(regions_.error(regions_.stored(m_.face(h).idx())),
                                 regions_.error(regions_.stored(m_.face(t).idx())));
  const Vec3 &a = pos_[m_.tail(h)], &b = pos_[m_.tip(h)];
  const Vec3 &c = pos_[m_.tip(m_.next(h))], &d = pos_[m_.tip(m_.next(t))];
  // Most creases of a curved surface bend far more than the tolerance: the
  // rounded filter says so without the exact kernel (docs/design.md).
  if (before + detail::swap_displacement_lower_bound(a, b, c, d) > tolerance_)
    return std::numeric_limits<double>::infinity();
  const double moved = detail::swap_displacement_bound(a, b, c, d);
  return std::nextafter(before + moved, std::numeric_limits<double>::infinity());
}

void Conformer::queue(Edge e) {
  if (!m_.is_boundary(e)) {
    if (planar_flip(e) && m_.can_flip(e)) {
      queues_.planar.push_back(e.idx());
      return;
    }
    if (surface_flip(e) && m_.can_flip(e)) {
      queues_.push(queues_.surface, m_, pos_, e);
      return;
    }
  }
  queues_.push(queues_.splits, m_, pos_, e);
}

void Conformer::changed_quad(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  changed(e);
  for (const Halfedge g : {h, t}) {
    if (m_.is_boundary(g)) continue;
    changed(HalfedgeMesh::edge(m_.next(g)));
    changed(HalfedgeMesh::edge(m_.next(m_.next(g))));
  }
}

void Conformer::changed_around(Vertex v) {
  for_each_outgoing(m_, v, [&](Halfedge g) {
    changed(HalfedgeMesh::edge(g));
    if (!m_.is_boundary(g)) changed(HalfedgeMesh::edge(m_.next(g)));
  });
}

ScanResult Conformer::check_all() {
  // With statistics, a full scan computes them alongside; otherwise only the
  // edges not certified since the first scan are tested (changed()).
  if (opt_.statistics) return scan_mesh(m_, pos_, {check_boundary(), {}, 0, &workers_});
  ScanResult r;
  r.nld = certificate_.check(m_.num_edges(), [this](Edge e) { return needs_work(e); });
  return r;
}

void Conformer::consider_quad(Edge e) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  consider(e);
  consider(HalfedgeMesh::edge(m_.next(h)));
  consider(HalfedgeMesh::edge(m_.next(m_.next(h))));
  consider(HalfedgeMesh::edge(m_.next(t)));
  consider(HalfedgeMesh::edge(m_.next(m_.next(t))));
}

// A planar flip keeps the faces' region; a surface swap (Section 4.2.1's
// swap) makes each new face a plane of its own.
void Conformer::flip(Edge e, bool surface) {
  const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
  const std::uint32_t f0 = m_.face(h).idx(), f1 = m_.face(t).idx();
  (void)regions_.resolve(f0);
  (void)regions_.resolve(f1);
  for (const Halfedge g : {h, t}) {
    record_input_edges(m_.tail(g));
    record_input_edges(m_.tip(m_.next(g)));
  }
  const double area_old = surface ? face_area(m_, pos_, Face(f0)) + face_area(m_, pos_, Face(f1)) : 0;
  const double error = surface && tolerance_ > 0 ? error_after_swap(e) : 0.0;
  mark_lost_edge(m_.tail(h));
  mark_lost_edge(m_.tip(h));
  m_.flip(e);
  changed_quad(e);
  if (surface) area_change_ += face_area(m_, pos_, Face(f0)) + face_area(m_, pos_, Face(f1)) - area_old;
  ++ops_;
  ++rep_.swaps;
  constraints_.set(e, kNone);
  if (surface) {
    ++rep_.surface_swaps;
    if (prov_) prov_->on_surface_swap(Face(f0), Face(f1));
    regions_.set(f0, regions_.fresh());
    regions_.set(f1, regions_.fresh());
    if (tolerance_ > 0) {
      regions_.set_error(regions_.stored(f0), error);
      regions_.set_error(regions_.stored(f1), error);
    }
  } else {
    const std::uint32_t l = regions_.stored(f0) != kWild ? regions_.stored(f0) : regions_.stored(f1);
    regions_.set(f0, l);
    regions_.set(f1, l);
  }
  consider_quad(e);
}

// Planar flips first, then the priority queues (RefineQueues); a split only
// once nothing can be flipped.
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
    if ((++steps & 63) == 0)
      clock_.report_running(opt_, [&](double seconds) {
        return PassProgress{rep_.passes,        rep_.swaps - pass_swaps0_,
                            rep_.refined.total() - pass_splits0_, m_.num_vertices(),
                            queues_.waiting(), rep_.area_before + area_change_, seconds};
      });
    if (!queues_.planar.empty()) {
      const Edge e(queues_.planar.back());
      queues_.planar.pop_back();
      if (!needs_work(e)) continue;
      switch_to(false);
      if (planar_flip(e) && m_.can_flip(e)) {
        flip(e, false);
      } else {
        consider(e);
      }
      continue;
    }
    RefineQueues::Queue& q = queues_.next();
    if (q.empty()) break;
    const QueueEntry top = q.top();
    q.pop();
    // The next entry's edge is most often the next one worked on: its first
    // reads (random in the arrays) are started while this one is.
    const std::uint32_t next_edge = q.empty() ? kNone : q.top().edge;
    if (next_edge != kNone) prefetch_edge(next_edge);
    const Edge e(top.edge);
    if (!queues_.current(top) || !needs_work(e)) continue;
    if (&q == &queues_.surface) {
      if (!planar_flip(e) && surface_flip(e) && m_.can_flip(e)) {
        switch_to(false);
        flip(e, true);
      } else {
        consider(e);
      }
      continue;
    }
    // The edge may have changed role since it was queued.
    if (!m_.is_boundary(e) && (planar_flip(e) || surface_flip(e)) && m_.can_flip(e)) {
      consider(e);
      continue;
    }
    switch_to(true);
    // By now the next entry's links have arrived: its points and apex links.
    if (next_edge != kNone) prefetch_edge_points(next_edge);
    if (!split(e, &q == &queues_.forced)) queues_.forced.push(top);
  }
  switch_to(!splitting);
}

// Planar flips only, until none is left: after pruning changed a region, its
// constrained Delaunay triangulation again.
void Conformer::drain_planar() {
  while (!queues_.planar.empty() && !out_of_operations()) {
    const Edge e(queues_.planar.back());
    queues_.planar.pop_back();
    if (!needs_work(e)) continue;
    if (planar_flip(e) && m_.can_flip(e)) {
      flip(e, false);
    } else {
      consider(e);
    }
  }
}

SurfaceStats Conformer::first_scan() {
  auto t0 = Clock::now();
  ScanResult scan = scan_mesh(m_, pos_, {check_boundary(), *check_face_, 0, &workers_,
                                         first_scan_statistics(opt_)});
  const std::vector<std::uint32_t> nld = std::move(scan.nld);
  rep_.nld_edges_before = nld.size();
  certificate_.start(m_.num_edges(), nld, 0);
  // The input edge lengths, if recorded at once, beside the queueing of the
  // NLD edges, which reads neither them nor anything they write.
  const bool record_all = nld.size() > m_.num_edges() / kEagerMinEdgeShare;
  workers_.for_each(record_all ? 2 : 1, [&](std::size_t item) {
    if (item == 1) {
      constraints_.record_all_input_edges();
      return;
    }
    // Prefetched a few edges ahead, as in drain().
    for (std::size_t i = 0; i < nld.size(); ++i) {
      if (i + 16 < nld.size()) prefetch_edge(nld[i + 16]);
      if (i + 8 < nld.size()) prefetch_edge_points(nld[i + 8]);
      queue(Edge(nld[i]));
    }
  });
  rep_.seconds_verify += seconds_since(t0);
  return scan.stats;
}

PassCounts Conformer::pass() {
  const std::size_t swaps0 = pass_swaps0_ = rep_.swaps;
  const std::size_t splits0 = pass_splits0_ = rep_.refined.total();
  drain();
  // Pruning once, in the pass that first empties the queues; an undone
  // removal re-queues what the regions' flips did not restore, if anything.
  if (prune_pending_ && queues_.empty() && !out_of_operations()) {
    prune_pending_ = false;
    const auto t0 = Clock::now();
    prune();
    t_split_ += seconds_since(t0);
    drain();
  }
  return {rep_.swaps - swaps0, rep_.refined.total() - splits0, queues_.waiting(), area_change_};
}

void Conformer::run(const FaceCheck& check_face) {
  clock_.start();
  check_face_ = &check_face;
  rep_.conforming = true;
  set_limits(opt_, m_, rep_);
  max_surface_swaps_ =
      opt_.max_surface_swaps ? opt_.max_surface_swaps : 10 * m_.num_edges() + 1000;
  if (opt_.preserve_geometry && opt_.tolerance > 0) {
    // Rounded down, so that a bound that passes the test is within D.
    diagonal_ = used_bbox_diagonal(m_, pos_);
    tolerance_ = opt_.tolerance * diagonal_ * (1 - 0x1.0p-40);
  }
  rep_.input = mesh_counts(m_);
  prune_wanted_ = opt_.prune && opt_.preserve_geometry && opt_.split_rule == SplitRule::lens;
  prune_pending_ = prune_wanted_;
  // Regions and input edge lengths are found where the refinement needs them.
  storage_.reserve(prune_wanted_, kUnknown, kNone);
  fix_edges();

  run_passes(*this, m_, pos_, opt_, rep_, clock_);

  rep_.surface_swaps_exhausted = surface_swap_mode() && rep_.surface_swaps >= max_surface_swaps_;
  const std::vector<double>& errors = regions_.errors();
  if (tolerance_ > 0 && !errors.empty())
    rep_.surface_error_bound =
        std::nextafter(*std::max_element(errors.begin(), errors.end()) / diagonal_,
                       std::numeric_limits<double>::infinity());
  rep_.seconds_swap = t_flip_;
  rep_.seconds_refine = t_split_;
  if (prov_) prov_->finish(rep_);
}

// Each fixed edge ends its regions and gets a segment now, so that it is a
// constraint from the start and its pieces stay one (is_fixed).
void Conformer::fix_edges() {
  if (opt_.fixed_edges.empty()) return;
  std::vector<std::uint8_t> fixed(m_.num_edges(), 0);
  for (const Edge e : opt_.fixed_edges) {
    fixed[e.idx()] = 1;
    (void)constraints_.segment_of(e);
  }
  fixed_segments_ = static_cast<std::uint32_t>(constraints_.segments().size());
  regions_.set_fixed(std::move(fixed));
}

void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report, const FaceCheck& check_face, Workers& workers) {
  Conformer(mesh, positions, options, report, workers).run(check_face);
}

}  // namespace delmesh::detail
