#pragma once
// Internal: the geometry-preserving refinement's runner (a mode of
// run_passes, pass_driver.h). Its parts: Regions (labels and planar flips),
// Constraints (the segments), RefineQueues, the lens rule (lens_rule.h),
// pruning (pruning.cpp) and ConformerStorage (the memory machinery).

#include <cstdint>
#include <functional>
#include <memory>
#include <memory_resource>
#include <vector>

#include "certificate.h"
#include "core/prefetch.h"
#include "conformer_storage.h"
#include "constraints.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "geometry/power_scale.h"
#include "lens_rule.h"
#include "pass_driver.h"
#include "provenance.h"
#include "refine_queues.h"
#include "regions.h"
#include "scan.h"

namespace delmesh::detail {

class Conformer : public RunBudget {
 public:
  Conformer(HalfedgeMesh& m, Positions& pos, const MakeDelaunayOptions& opt, MakeDelaunayReport& rep,
            Workers& workers)
      : m_(m),
        pos_(pos),
        opt_(opt),
        rep_(rep),
        workers_(workers),
        storage_(m, pos),
        regions_(m, pos, storage_.resource()),
        constraints_(m, pos, storage_.resource()),
        queues_(storage_.resource()),
        lost_edge_(storage_.resource()) {
    storage_.attach({&regions_.labels(), &constraints_.per_edge(), &queues_.stamps(),
                     &constraints_.input_min_edge(), &lost_edge_, &constraints_.segments()});
  }
  void run(const FaceCheck& check_face);

  // The mode interface of run_passes.
  SurfaceStats first_scan();
  [[nodiscard]] bool idle() const { return queues_.empty(); }
  ScanResult check_all();
  void queue_scan(const std::vector<std::uint32_t>& nld) {
    for (std::uint32_t e : nld) queue(Edge(e));
  }
  PassCounts pass();
  [[nodiscard]] bool needs_work(Edge e) const {
    return detail::needs_work(m_, pos_, e, check_boundary());
  }

 private:
  [[nodiscard]] bool check_boundary() const { return opt_.boundary == BoundaryMode::split; }
  std::uint32_t label(Halfedge h) { return regions_.label(h); }
  // Swaps that move the surface: by a feature threshold, or within a tolerance.
  [[nodiscard]] bool surface_swap_mode() const {
    return tolerance_ > 0 || (!opt_.preserve_geometry && opt_.feature_threshold <= 1.0);
  }
  [[nodiscard]] bool surface_swaps_allowed() const {
    return surface_swap_mode() && rep_.surface_swaps < max_surface_swaps_;
  }
  // Regions::error of e's faces after swapping it, rounded up; infinity
  // where that certainly passes the tolerance.
  [[nodiscard]] double error_after_swap(Edge e) const;
  [[nodiscard]] bool planar_flip(Edge e) { return !is_fixed(e) && regions_.planar_flip(e); }
  // A piece of a fixed edge: its segment is one of the first fixed_segments_
  // (made before the run; the pieces of a split keep their segment).
  [[nodiscard]] bool is_fixed(Edge e) const {
    return fixed_segments_ != 0 && constraints_.of(e) < fixed_segments_;
  }
  void fix_edges();
  [[nodiscard]] bool surface_flip(Edge e) const;
  void record_input_edges(Vertex v) { constraints_.record_input_edges(v); }
  void grow();
  // Pruning looks only at added vertices that lost an edge (a flip or split
  // of an edge at them) since they were made: without that, the edge they
  // split still sees the apexes that made it NLD, or ones at larger angles.
  void mark_lost_edge(Vertex v) {
    if (v.idx() < lost_edge_.size()) lost_edge_[v.idx()] = 1;  // empty unless pruning
  }
  void consider(Edge e) {
    if (needs_work(e)) {
      queue(e);
    } else {
      certified(e);
    }
  }
  // check_all's certificate (certificate.h): every flip, split and unsplit
  // marks the edges whose faces it changes.
  void changed(Edge e) { certificate_.changed(e, m_.num_edges()); }
  void certified(Edge e) { certificate_.certified(e); }
  // The quad of e: e and the four sides of its faces.
  void changed_quad(Edge e);
  // The edges at v and those opposite v in its faces.
  void changed_around(Vertex v);
  void queue(Edge e);  // e known to need work
  void flip(Edge e, bool surface);
  void consider_quad(Edge e);
  void drain();
  void drain_planar();

  // Splits (conformer_split.cpp). False when the split was deferred
  // (may_force false and every candidate point of the lens rule leaves a
  // neighbour not locally Delaunay): nothing changed.
  bool split(Edge e, bool may_force);
  bool split_constraint(Edge e, bool may_force);
  // The one place a vertex is added (the run stops instead where no double
  // lies at x or the growth bound would be passed).
  void split_at(Edge e, const Vec3& x);
  void split_planar(Edge e);
  // pos_[v] - origin in the current split's frame: times 2^-frame_ (exact),
  // so that a subedge a few subnormals long, or one near 1e200, keeps its
  // squares and products in range; lengths and distances along the subedge
  // are in the same unit, and cotangents and fractions do not depend on it.
  [[nodiscard]] Vec3 rel(Vertex v, const Vec3& origin) const {
    // A product with a power of two rounds like std::ldexp, and is faster
    // (docs/design.md, "Lens rule arithmetic").
    if (frame_scale_ != 0.0) return frame_scale_ * (pos_[v] - origin);
    return scaled(pos_[v] - origin, -frame_);
  }
  void set_frame(int e) {
    frame_ = e;
    frame_scale_ = (e > -1000 && e < 1000) ? std::ldexp(1.0, -e) : 0.0;
  }
  [[nodiscard]] Neighbour neighbour_info(Halfedge side) const;
  [[nodiscard]] SideGeom side_geom(Halfedge h, Vertex pv, const Vec3& p, const Vec3& u) const;
  [[nodiscard]] SideGeom across_face(Halfedge fh, Vertex pv, Vertex qv, bool at_p) const;
  [[nodiscard]] LensProblem lens_problem(Edge e, const Segment& s, double len,
                                         bool may_force) const;

  // Pruning (pruning.cpp): removes added vertices whose removal leaves
  // every edge locally Delaunay.
  void prune();
  bool prune_vertex(Vertex v);
  bool flatten_fans(Vertex v, Vertex pv, Vertex qv);
  void take_live_splits(std::vector<std::uint32_t>& live);
  void unsplit(Halfedge into, std::vector<std::uint32_t>& follow);

  [[gnu::always_inline]] void prefetch_edge(std::uint32_t e) const {
    if (e >= queues_.stamps().size()) return;  // a stale entry
    detail::prefetch(queues_.stamps().data() + e);
    detail::prefetch(constraints_.per_edge().data() + e);
    detail::prefetch(m_, HalfedgeMesh::halfedge(Edge(e), 0));
  }
  [[gnu::always_inline]] void prefetch_edge_points(std::uint32_t e) const {
    if (e >= queues_.stamps().size()) return;
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e), 0), t = HalfedgeMesh::twin(h);
    detail::prefetch(&pos_[m_.tail(h)]);
    detail::prefetch(&pos_[m_.tip(h)]);
    detail::prefetch(m_, m_.next(h));
    detail::prefetch(m_, m_.next(t));
  }

  HalfedgeMesh& m_;
  Positions& pos_;
  const MakeDelaunayOptions& opt_;
  MakeDelaunayReport& rep_;
  Workers& workers_;  // for the scans
  // First: the arrays of the parts below are allocated from it.
  ConformerStorage storage_;
  Regions regions_;
  Constraints constraints_;
  RefineQueues queues_;
  std::pmr::vector<std::uint8_t> lost_edge_;  // per vertex (see mark_lost_edge)
  const FaceCheck* check_face_ = nullptr;     // for the first scan
  ProgressClock clock_;
  // Where each added vertex lies (MakeDelaunayOptions::record_provenance).
  std::unique_ptr<Provenance> prov_ = Provenance::make(m_, opt_, true);
  double area_change_ = 0.0;  // of the surface-moving swaps
  std::size_t pass_swaps0_ = 0, pass_splits0_ = 0;  // counts when the pass began
  bool prune_wanted_ = false, prune_pending_ = false;
  int frame_ = 0;             // exponent of the current split's unit (rel())
  double frame_scale_ = 1.0;  // 2^-frame_ when that is a double, else 0
  std::size_t max_surface_swaps_ = 0;
  std::uint32_t fixed_segments_ = 0;  // see is_fixed
  // With a tolerance: in absolute units (0: none).
  double tolerance_ = 0.0;
  double diagonal_ = 0.0;  // of the input's bounding box (vertices in use)
  std::vector<std::uint32_t> around_;
  EdgeCertificate certificate_;
  std::vector<std::uint32_t> prune_edges_, prune_live_;
  double t_flip_ = 0.0, t_split_ = 0.0;
};

}  // namespace delmesh::detail
