// Algorithm 1 (Section 4.2.1): passes of prioritized Delaunay swaps followed by
// refinement of what could not be swapped, until a full exact scan finds no
// NLD edge. The loop itself is run_passes (pass_driver.h); Runner is the swap
// mode: the queue, stamps and work lists, the swap phase and TetRefine.

#include "delmesh/delaunay/make_delaunay.h"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <span>
#include <string>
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
#include "swap_runner.h"
#include "delmesh/core/errors.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/core/growth.h"
#include "geometry/power_scale.h"

namespace delmesh {
namespace {
using detail::Blocked;
using detail::Clock;
using detail::Runner;
using detail::seconds_since;
}  // namespace

namespace detail {

Blocked Runner::blocked_reason(Edge e) const {
  if (m_.is_boundary(e)) return Blocked::boundary;
  if (!m_.can_flip(e)) return Blocked::unswappable;  // the opposing edge exists (Section 4.2.4)
  // Nor is a swap into a face of zero area made (a fold of a flat mesh):
  // refine_tet splits such an edge as a 2-exposed one.
  if (swap_makes_zero_area_face(m_, pos_, e)) return Blocked::unswappable;
  return Blocked::none;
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
  // face on [u, v] a face of the tet too? Without an edge [u, v], e is
  // unswappable because its swap would make a zero-area face
  // (blocked_reason): the tet shares only e's faces with the mesh, as a
  // 2-exposed one, and the split below makes four proper faces.
  const Halfedge uv = m_.find_halfedge(u, v);
  DELMESH_ASSERT(uv.is_valid() || swap_makes_zero_area_face(m_, pos_, e));
  auto third = [&](Halfedge g) {
    return m_.is_boundary(g) ? Vertex() : m_.tip(m_.next(g));
  };
  const Vertex w1 = uv.is_valid() ? third(uv) : Vertex();
  const Vertex w2 = uv.is_valid() ? third(HalfedgeMesh::twin(uv)) : Vertex();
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
  ScanResult scan = scan_mesh(m_, pos_, {check_boundary(), *check_face_, mult, &workers_,
                                         first_scan_statistics(opt_)});
  rep_.nld_edges_before = scan.nld.size();
  certificate_.start(m_.num_edges(), scan.nld, stamp_.capacity());
  if (mult != 0 && scan.nld.size() >= kPartsMinNld) {
    prepare_parts(mult, scan.mixed);
    first_nld_ = std::move(scan.nld);
  } else {
    queue_all(scan.nld);
  }
  rep_.seconds_verify += seconds_since(t0);
  return scan.stats;
}

ScanResult Runner::check_all() {
  // With statistics, a full scan computes them alongside; otherwise only the
  // edges not certified since the first scan are tested (changed()).
  if (opt_.statistics) return scan_mesh(m_, pos_, {check_boundary(), {}, 0, &workers_});
  ScanResult r;
  r.nld = certificate_.check(m_.num_edges(), [this](Edge e) { return needs_work(e); });
  return r;
}

detail::PassCounts Runner::pass() {
  auto t0 = Clock::now();
  const std::size_t swaps = swap_phase();
  rep_.swaps += swaps;
  rep_.seconds_swap += seconds_since(t0);
  t0 = Clock::now();
  const std::size_t refinements = refine_phase(swaps);
  rep_.seconds_refine += seconds_since(t0);
  return {swaps, refinements, queue_.size(),
          opt_.progress_area ? area_change_ : std::numeric_limits<double>::quiet_NaN()};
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

}  // namespace detail

namespace {
double largest_coordinate(const Positions& positions) {
  double largest = 0;
  for (const Vec3& p : positions.raw()) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  return largest;
}

// The exact check of every edge on the output's own coordinates, for a run
// whose split points rounded when scaled back (RunScale::exact_back): an
// edge they made NLD stops the run as split_not_representable, the points
// being beyond what the output's doubles hold.
void verify_rounded_output(const HalfedgeMesh& mesh, const Positions& positions,
                           const MakeDelaunayOptions& options, MakeDelaunayReport& rep) {
  try {
    validate_input(mesh, positions);
  } catch (const InputError& e) {
    throw InputError(fmt::format(
        "split points rounded onto the mesh when scaled back to its coordinates (below the "
        "doubles' full precision there): {}; scale the mesh up by a power of two",
        e.what()));
  }
  const CheckReport check = check_delaunay(mesh, positions, options.boundary);
  const std::size_t left =
      check.nld_interior_edges +
      (options.boundary == BoundaryMode::split ? check.obtuse_boundary_edges : 0);
  rep.nld_edges_remaining = left;
  // A run that already stopped at an edge keeps that edge and its reason.
  if (left == 0 || rep.status == MakeDelaunayStatus::split_not_representable) return;
  rep.status = MakeDelaunayStatus::split_not_representable;
  rep.unsplittable = {mesh.tail(HalfedgeMesh::halfedge(check.worst_edge)),
                      mesh.tip(HalfedgeMesh::halfedge(check.worst_edge))};
  rep.unsplittable_reason = UnsplittableReason::rounded_output;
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

const char* to_string(UnsplittableReason reason) {
  switch (reason) {
    case UnsplittableReason::none: return "none";
    case UnsplittableReason::not_finite: return "not_finite";
    case UnsplittableReason::on_endpoint: return "on_endpoint";
    case UnsplittableReason::zero_area_face: return "zero_area_face";
    case UnsplittableReason::rule_rounded: return "rule_rounded";
    case UnsplittableReason::rounded_output: return "rounded_output";
  }
  return "unknown";
}

MakeDelaunayReport make_delaunay(HalfedgeMesh& mesh, Positions& positions,
                                 const MakeDelaunayOptions& options) {
  const auto t_start = Clock::now();
  const bool conforming = options.preserve_geometry || !options.fixed_edges.empty() ||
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
  // The geometry-preserving refinement builds points from cross products and
  // squared lengths: where a power of two cannot bring the coordinates near 1
  // without losing bits (RunScale), they overflow (found by the soak: NaN
  // into the exact predicates, broken constraints). Algorithm 1 has no such
  // constructions; the refinement refuses before anything is changed.
  if (conforming && detail::positions_scale({positions.raw()}, false) != 0 &&
      detail::positions_scale({positions.raw()}) == 0)
    throw InputError(fmt::format(
        "the coordinates reach {:g}, beside ones too small to scale with them by a power of two "
        "without losing bits: the geometry-preserving refinement (preserve_geometry, a feature "
        "threshold, fixed edges or attribute seams) works only where a power of two brings every "
        "coordinate within 2^-64 .. 2^64 exactly; translate or scale the mesh, or use Algorithm 1 "
        "alone",
        largest_coordinate(positions)));
  for (const Edge e : options.fixed_edges)
    if (!e.is_valid() || e.idx() >= mesh.num_edges())
      throw InputError(fmt::format("fixed edge {} is out of range (the mesh has {} edges)",
                                   e.is_valid() ? std::to_string(e.idx()) : "(invalid)",
                                   mesh.num_edges()));
  const detail::FaceCheck faces = [&](Face f, bool surely_proper) {
    if (!surely_proper) validate_face(mesh, positions, f);
  };
  MakeDelaunayReport rep;
  const std::size_t input_vertices = positions.size();
  bool rounded_back = false;
  {
    const detail::RunScale scale(positions);
    // Below the normal doubles (scaled up by 2^1022 or more) every split
    // point loses bits in the output's coordinates (a review: points rounded
    // onto vertices at 2^-1072), so no run could keep its verdict there. The
    // scale undoes itself as this throws: the input is unchanged.
    if (scale.exponent() >= 1022)
      throw InputError(fmt::format(
          "every coordinate is subnormal (the largest is {:g}, below 2^-1022): split points "
          "cannot be placed exactly in such doubles; scale the mesh up by a power of two (that "
          "changes no decision)",
          std::ldexp(largest_coordinate(positions), -scale.exponent())));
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
    rounded_back = scale.active() && !scale.exact_back(input_vertices);
  }
  // Split points that round on the way back (subnormal coordinates) may
  // undo the run's last verdict: the output's own coordinates decide it.
  if (rounded_back) verify_rounded_output(mesh, positions, options, rep);
  rep.seconds_total = seconds_since(t_start);
  return rep;
}

}  // namespace delmesh
