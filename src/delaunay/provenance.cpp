// Where each added vertex lies. A split point is located by what the split
// edge is: a piece of an input edge (boundary edges, and creases, are never
// swapped in the preserving runner; boundary edges in none), an edge inside
// a region (the point is in the region's plane: a walk on the input's faces
// of that region finds the face), or an edge off the input (the current edge).

#include "provenance.h"

#include <algorithm>
#include <cmath>

#include "delmesh/core/assert.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {

const char* to_string(SplitKind kind) {
  switch (kind) {
    case SplitKind::tetrefine: return "tetrefine";
    case SplitKind::boundary: return "boundary";
    case SplitKind::feature: return "feature";
    case SplitKind::preserve: return "preserve";
  }
  return "unknown";
}

namespace detail {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kRecordRef = 0x80000000u;
// Steps of the walk before the search falls back to visiting the region's
// faces nearest first (the walk can cycle in a triangulation that is not
// Delaunay, and can stop at a notch of a region that is not convex).
constexpr int kWalkSteps = 4096;

// The parameter of x's projection on [a, b], in [0, 1].
double edge_parameter(const Vec3& a, const Vec3& b, const Vec3& x) {
  const Vec3 d = b - a;
  const double t = (x - a).dot(d) / d.squaredNorm();
  return std::clamp(std::isfinite(t) ? t : 0.5, 0.0, 1.0);
}

// Barycentric coordinates of x's projection on the plane of (a, b, c), for x
// that the exact tests put inside: each >= 0 (a rounded one below is 0), sum 1.
std::array<double, 3> barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  const Vec3 n = (b - a).cross(c - a);
  std::array<double, 3> w{std::max(0.0, n.dot((b - x).cross(c - x))),
                          std::max(0.0, n.dot((c - x).cross(a - x))),
                          std::max(0.0, n.dot((a - x).cross(b - x)))};
  const double sum = w[0] + w[1] + w[2];
  if (!(sum > 0) || !std::isfinite(sum)) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

std::unique_ptr<Provenance> Provenance::make(const HalfedgeMesh& input,
                                             const MakeDelaunayOptions& options, bool conforming) {
  if (!options.record_provenance) return nullptr;
  return std::make_unique<Provenance>(input, conforming);
}

Provenance::Provenance(const HalfedgeMesh& input, bool conforming)
    : num_input_(static_cast<std::uint32_t>(input.num_vertices())), conforming_(conforming) {
  if (!conforming) return;
  input_ = input;
  hint_.resize(input.num_faces());
  for (std::uint32_t f = 0; f < hint_.size(); ++f) hint_[f] = f;  // every face is an input face
}

std::uint32_t Provenance::ref(Vertex v) {
  if (v.idx() < num_input_) return v.idx();
  const std::uint32_t r = record_[v.idx() - num_input_];
  records_[r].referenced = true;
  return kRecordRef | r;
}

const SurfacePoint* Provenance::record_of(Vertex v) const {
  if (v.idx() < num_input_) return nullptr;
  return &records_[record_[v.idx() - num_input_]].point;
}

bool Provenance::input_edge(Vertex a, Vertex b) const {
  if (!a.is_valid() || !b.is_valid() || a.idx() >= num_input_ || b.idx() >= num_input_)
    return false;
  return !conforming_ || input_.find_halfedge(a, b).is_valid();
}

// The input edge of h joins two faces of one region: the preserving runner's
// rule (coplanar, not folded) on the input.
bool Provenance::joins(const Positions& pos, Halfedge h) const {
  const Halfedge t = HalfedgeMesh::twin(h);
  if (input_.is_boundary(h) || input_.is_boundary(t)) return false;
  const Vec3& p = pos[input_.tail(h)];
  const Vec3& q = pos[input_.tip(h)];
  const Vec3& u = pos[input_.tip(input_.next(h))];
  const Vec3& v = pos[input_.tip(input_.next(t))];
  if (orient3d(p, q, u, v) != Sign::zero) return false;
  const Vec3 r = p + (q - p).cross(u - p);
  const Sign s = orient3d(p, q, u, r);
  return s != Sign::zero && orient3d(q, p, v, r) == s;
}

Face Provenance::locate(const Positions& pos, Face start, const Vec3& x) {
  const auto sv = input_.face_vertices(start);
  // Above the region's plane: every face of it turns the same way seen from r.
  const Vec3& a0 = pos[sv[0]];
  const Vec3 r = a0 + (pos[sv[1]] - a0).cross(pos[sv[2]] - a0);
  const Sign s = orient3d(a0, pos[sv[1]], pos[sv[2]], r);
  if (s == Sign::zero) return {};
  const Sign out = s == Sign::positive ? Sign::negative : Sign::positive;
  // x inside f, or the halfedge of f that x is beyond (invalid if inside);
  // `blocked`: x is beyond only sides that leave the region.
  auto step = [&](Face f, bool& blocked) {
    const Halfedge h0 = input_.halfedge(f);
    const std::array<Halfedge, 3> hs{h0, input_.next(h0), input_.next(input_.next(h0))};
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 7;
    rng_ ^= rng_ << 17;
    const int k0 = static_cast<int>(rng_ % 3);
    blocked = false;
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = hs[(k0 + i) % 3];
      if (orient3d(pos[input_.tail(h)], pos[input_.tip(h)], x, r) != out) continue;
      if (joins(pos, h)) return h;
      blocked = true;
    }
    return Halfedge();
  };
  Face f = start;
  bool blocked = false;
  for (int i = 0; i < kWalkSteps; ++i) {
    const Halfedge h = step(f, blocked);
    if (!h.is_valid()) {
      if (!blocked) return f;
      break;
    }
    f = input_.face(HalfedgeMesh::twin(h));
  }
  // The region's faces in order of distance from `start` (in steps).
  ++fallbacks;
  if (seen_.empty()) seen_.assign(input_.num_faces(), 0);
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  stack_.assign(1, start.idx());
  seen_[start.idx()] = stamp_;
  for (std::size_t i = 0; i < stack_.size(); ++i) {
    const Face g(stack_[i]);
    Halfedge h = input_.halfedge(g);
    bool inside = true;
    for (int k = 0; k < 3; ++k, h = input_.next(h)) {
      inside = inside && orient3d(pos[input_.tail(h)], pos[input_.tip(h)], x, r) != out;
      const Halfedge t = HalfedgeMesh::twin(h);
      if (input_.is_boundary(t) || seen_[input_.face(t).idx()] == stamp_ || !joins(pos, h))
        continue;
      seen_[input_.face(t).idx()] = stamp_;
      stack_.push_back(input_.face(t).idx());
    }
    if (inside) return g;
  }
  ++not_found;
  return {};
}

void Provenance::on_split(const HalfedgeMesh& m, const Positions& pos, Halfedge into,
                          std::array<Vertex, 2> segment) {
  const Vertex v = m.tip(into), a = m.tail(into);
  const Halfedge t = HalfedgeMesh::twin(into);
  const bool side0 = !m.is_boundary(into), side1 = !m.is_boundary(t);
  // b: across the new vertex from a (split() in halfedge_mesh.cpp).
  const Vertex b = side0 ? m.tip(m.next(HalfedgeMesh::twin(m.next(into)))) : m.tip(m.next(into));
  const Vec3& x = pos[v];
  const bool boundary = !side0 || !side1;
  Record rec;
  SurfacePoint& p = rec.point;
  p.vertex = v;
  auto on_edge = [&](Vertex ea, Vertex eb) {
    p.on = SurfacePointOn::input_edge;
    const double tp = edge_parameter(pos[ea], pos[eb], x);
    p.from = {ea, eb, Vertex()};
    p.weights = {1 - tp, tp, 0.0};
  };
  Face found;
  if (!conforming_ && boundary) {
    // Boundary edges are never swapped: [a, b] is an input edge, or a piece
    // of the one an added end lies on.
    p.kind = SplitKind::boundary;
    const SurfacePoint* end = record_of(a);
    if (end == nullptr) end = record_of(b);
    if (end != nullptr && end->on == SurfacePointOn::input_edge) {
      on_edge(end->from[0], end->from[1]);
    } else {
      on_edge(a, b);
    }
  } else if (conforming_) {
    p.kind = boundary ? SplitKind::boundary : SplitKind::preserve;
    const Face f0 = side0 ? m.face(into) : Face(), f1 = side1 ? m.face(t) : Face();
    if (input_edge(segment[0], segment[1])) {
      on_edge(segment[0], segment[1]);
    } else if (input_edge(a, b)) {
      on_edge(a, b);
    } else {
      for (const Face f : {f0, f1}) {
        if (found.is_valid() || !f.is_valid() || hint_[f.idx()] == kNone) continue;
        found = locate(pos, Face(hint_[f.idx()]), x);
      }
      if (found.is_valid()) {
        const auto fv = input_.face_vertices(found);
        p.on = SurfacePointOn::input_face;
        p.face = found;
        p.from = fv;
        p.weights = barycentric(pos[fv[0]], pos[fv[1]], pos[fv[2]], x);
      } else if (!boundary) {
        p.kind = SplitKind::feature;
      }
    }
    // The new faces: each beside the old face of its side, in its region.
    hint_.resize(m.num_faces(), kNone);
    if (side0) {
      const std::uint32_t h = found.is_valid() && hint_[f0.idx()] != kNone ? found.idx()
                                                                         : hint_[f0.idx()];
      hint_[f0.idx()] = hint_[m.face(HalfedgeMesh::twin(m.next(into))).idx()] = h;
    }
    if (side1) {
      const std::uint32_t h = found.is_valid() && hint_[f1.idx()] != kNone ? found.idx()
                                                                         : hint_[f1.idx()];
      hint_[f1.idx()] = hint_[m.face(HalfedgeMesh::twin(m.next(m.next(t)))).idx()] = h;
    }
  } else {
    p.kind = SplitKind::tetrefine;
  }
  if (p.from[0] == Vertex()) {  // not located on the input: the current edge
    p.on = SurfacePointOn::current_edge;
    const double tp = edge_parameter(pos[a], pos[b], x);
    p.from = {Vertex(ref(a)), Vertex(ref(b)), Vertex()};
    p.weights = {1 - tp, tp, 0.0};
  }
  DELMESH_ASSERT(v.idx() == num_input_ + record_.size());
  record_.push_back(static_cast<std::uint32_t>(records_.size()));
  records_.push_back(rec);
}

void Provenance::on_surface_swap(Face f0, Face f1) {
  hint_[f0.idx()] = kNone;
  hint_[f1.idx()] = kNone;
}

void Provenance::on_unsplit(const HalfedgeMesh::Moves& moves, const HalfedgeMesh& m) {
  // The removed vertex's index is taken by the last one, if it was not last.
  const std::uint32_t removed =
      moves.num_vertex_moves ? moves.vertices[0].to : static_cast<std::uint32_t>(m.num_vertices());
  DELMESH_ASSERT(removed >= num_input_);
  records_[record_[removed - num_input_]].removed = true;
  for (std::size_t i = 0; i < moves.num_vertex_moves; ++i) {
    const std::uint32_t r = record_[moves.vertices[i].from - num_input_];
    record_[moves.vertices[i].to - num_input_] = r;
    records_[r].point.vertex = Vertex(moves.vertices[i].to);
  }
  record_.resize(m.num_vertices() - num_input_);
  apply_moves(hint_, moves.faces, moves.num_face_moves, m.num_faces());
}

void Provenance::finish(MakeDelaunayReport& report) {
  const std::size_t nv = num_input_ + record_.size();
  std::vector<std::uint32_t> index(records_.size(), kNone);
  std::size_t scratch = 0;
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const Record& r = records_[i];
    if (!r.removed) {
      index[i] = r.point.vertex.idx();
    } else if (r.referenced) {
      index[i] = static_cast<std::uint32_t>(nv + scratch++);
    }
  }
  std::vector<SurfacePoint>& out = report.provenance;
  out.clear();
  out.reserve(records_.size());
  for (std::size_t i = 0; i < records_.size(); ++i) {
    if (index[i] == kNone) continue;
    SurfacePoint p = records_[i].point;
    p.vertex = Vertex(index[i]);
    if (p.on == SurfacePointOn::current_edge)
      for (int k = 0; k < 2; ++k)
        if (p.from[k].idx() & kRecordRef) p.from[k] = Vertex(index[p.from[k].idx() & ~kRecordRef]);
    out.push_back(p);
  }
  report.provenance_scratch = scratch;
}

}  // namespace detail
}  // namespace delmesh
