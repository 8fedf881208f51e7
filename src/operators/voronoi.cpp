#include "delmesh/operators/voronoi.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "delmesh/core/assert.h"
#include "geometry/power_scale.h"

namespace delmesh {

namespace {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

// One face laid out in the plane: h[k] its halfedges in order, p[k] the planar
// position of tail(h[k]); counter-clockwise. Side k runs from p[k] to p[k+1].
struct Layout {
  std::array<Halfedge, 3> h;
  std::array<Vec2, 3> p;
};

// Position of the apex at distances a from `from` and b from `to`, on the
// left of from -> to (left = true) or on its right.
Vec2 place_apex(Vec2 from, Vec2 to, double a, double b, bool left) {
  const Vec2 d = to - from;
  const double len = norm(d);
  if (len == 0.0) return from;
  const Vec2 u = (1.0 / len) * d;
  const Vec2 n{-u.y, u.x};
  const double x = (a * a - b * b + len * len) / (2.0 * len);
  const double y = std::sqrt(std::max(0.0, a * a - x * x));
  return from + x * u + (left ? y : -y) * n;
}

class Tracer {
 public:
  Tracer(const HalfedgeMesh& mesh, const Positions& pos, std::size_t max_steps, std::size_t budget)
      : mesh_(mesh), pos_(pos), max_steps_(max_steps), budget_(budget) {}

  // The walks' budget is saved up: `steps` more for the walks from now on
  // (saturating: a caller's "no budget" may be SIZE_MAX).
  void grant(std::size_t steps) {
    budget_ += std::min(steps, std::numeric_limits<std::size_t>::max() - budget_);
  }
  [[nodiscard]] std::size_t steps() const { return steps_; }

  [[nodiscard]] const Vec3& at(Vertex v) const { return pos_[v]; }
  [[nodiscard]] double dist(Vertex a, Vertex b) const { return (at(a) - at(b)).norm(); }

  // Face of h laid out with h first, tail(h) at the origin, h along +x.
  [[nodiscard]] Layout layout(Halfedge h) const {
    Layout l;
    l.h = {h, mesh_.next(h), mesh_.next(mesh_.next(h))};
    const Vertex a = mesh_.tail(l.h[0]), b = mesh_.tail(l.h[1]), c = mesh_.tail(l.h[2]);
    l.p[0] = {0.0, 0.0};
    l.p[1] = {dist(a, b), 0.0};
    l.p[2] = place_apex(l.p[0], l.p[1], dist(a, c), dist(b, c), true);
    return l;
  }

  // The face across side k of `l` (interior side), unfolded into l's plane;
  // its side 0 is the shared edge.
  [[nodiscard]] Layout unfold(const Layout& l, int k) const {
    const Halfedge t = HalfedgeMesh::twin(l.h[static_cast<std::size_t>(k)]);
    Layout n;
    n.h = {t, mesh_.next(t), mesh_.next(mesh_.next(t))};
    const Vec2 from = l.p[static_cast<std::size_t>(k)];
    const Vec2 to = l.p[static_cast<std::size_t>((k + 1) % 3)];
    n.p[0] = to;    // tail(t) = tip(h)
    n.p[1] = from;  // tail(next(t)) = tail(h)
    const Vertex w = mesh_.tail(n.h[2]);
    n.p[2] = place_apex(from, to, dist(mesh_.tail(n.h[1]), w), dist(mesh_.tail(n.h[0]), w),
                        false);
    return n;
  }

  // The point of the plane of `l` mapped onto its face (barycentric, clamped).
  [[nodiscard]] Vec3 to_surface(const Layout& l, Vec2 y) const {
    std::array<double, 3> b{};
    double sum = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      b[k] = std::max(0.0, cross(l.p[(k + 2) % 3] - l.p[(k + 1) % 3], y - l.p[(k + 1) % 3]));
      sum += b[k];
    }
    if (!(sum > 0.0)) return at(mesh_.tail(l.h[0]));
    Vec3 out = Vec3::Zero();
    for (std::size_t k = 0; k < 3; ++k) out += (b[k] / sum) * at(mesh_.tail(l.h[k]));
    return out;
  }

  // A point of the plane on side k of `l`, mapped onto that mesh edge.
  [[nodiscard]] Vec3 on_side(const Layout& l, int k, Vec2 y) const {
    const std::size_t i = static_cast<std::size_t>(k), j = (i + 1) % 3;
    const Vec2 d = l.p[j] - l.p[i];
    const double dd = dot(d, d);
    const double u = dd > 0.0 ? std::clamp(dot(y - l.p[i], d) / dd, 0.0, 1.0) : 0.0;
    return (1.0 - u) * at(mesh_.tail(l.h[i])) + u * at(mesh_.tail(l.h[j]));
  }

  struct Point {
    double t = 0.0;  // parameter on origin -> target
    Vec3 x;
  };
  struct Walk {
    std::vector<Point> points;  // edge crossings, then the end point
    Layout last;                // the face the walk ended in
    bool clamped = false;
    bool truncated = false;
  };

  // Straight walk from `origin` (in or on the face of `start`) to `target`, in
  // the plane of `start`, unfolding each face it enters. `entry` is a side of
  // `start` the walk must not leave through first (-1: none). Each face entered
  // is one step of the walk and one of the budget.
  Walk walk(const Layout& start, Vec2 origin, Vec2 target, int entry) {
    Walk w;
    Layout l = start;
    const Vec2 dir = target - origin;
    double t_now = 0.0;
    for (std::size_t step = 0;; ++step) {
      int exit = -1;
      double t_exit = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        if (k == entry) continue;
        const std::size_t i = static_cast<std::size_t>(k), j = (i + 1) % 3;
        const Vec2 e = l.p[j] - l.p[i];
        const double slope = cross(e, dir);
        if (!(slope < 0.0)) continue;
        const double t = -cross(e, origin - l.p[i]) / slope;
        if (t < t_exit) {
          t_exit = t;
          exit = k;
        }
      }
      if (exit < 0 || t_exit >= 1.0) {
        w.points.push_back({1.0, to_surface(l, target)});
        w.last = l;
        return w;
      }
      t_exit = std::max(t_exit, t_now);
      t_now = t_exit;
      const Vec2 y = origin + t_exit * dir;
      w.points.push_back({t_exit, on_side(l, exit, y)});
      const Halfedge h = l.h[static_cast<std::size_t>(exit)];
      if (mesh_.is_boundary(HalfedgeMesh::twin(h))) {
        w.clamped = true;
        w.last = l;
        return w;
      }
      if (step >= max_steps_ || budget_ == 0) {
        w.truncated = true;
        w.last = l;
        return w;
      }
      --budget_;
      ++steps_;
      l = unfold(l, exit);
      entry = 0;
    }
  }

 private:
  const HalfedgeMesh& mesh_;
  const Positions& pos_;
  std::size_t max_steps_;
  std::size_t budget_;     // steps the walks may still take
  std::size_t steps_ = 0;  // faces entered by all walks so far
};

// Planar circumcentre of a laid-out triangle, by barycentric weights.
Vec2 circumcentre(const Layout& l) {
  std::array<double, 3> sq{};  // sq[k]: squared side opposite vertex k
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2 d = l.p[(k + 2) % 3] - l.p[(k + 1) % 3];
    sq[k] = dot(d, d);
  }
  std::array<double, 3> w{};
  double sum = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    w[k] = sq[k] * (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]);
    sum += w[k];
  }
  if (!(std::abs(sum) > 0.0)) return (1.0 / 3.0) * (l.p[0] + l.p[1] + l.p[2]);
  Vec2 c;
  for (std::size_t k = 0; k < 3; ++k) c = c + (w[k] / sum) * l.p[k];
  return c;
}

// cot of the angle of face(h) opposite h, from positions.
double cot_opposite(const HalfedgeMesh& mesh, const Positions& pos, Halfedge h) {
  const Vec3& a = pos[mesh.tail(h)];
  const Vec3& b = pos[mesh.tip(h)];
  const Vec3& c = pos[mesh.tip(mesh.next(h))];
  const Vec3 u = a - c, v = b - c;
  const double s = u.cross(v).norm();
  return s > 0.0 ? u.dot(v) / s : 0.0;
}

void append_dedup(std::vector<Vec3>& line, const Vec3& x) {
  if (line.empty() || line.back() != x) line.push_back(x);
}

// The Voronoi vertices and edges: every walk of the diagram.
void walk_diagram(const HalfedgeMesh& mesh, const Positions& positions,
                  const VoronoiOptions& options, Tracer& tracer, VoronoiDiagram& d) {
  // Voronoi vertices.
  d.face_points = FaceData<Vec3>(mesh.num_faces(), Vec3::Zero());
  for (std::uint32_t fi = 0; fi < mesh.num_faces(); ++fi) {
    const Face f(fi);
    tracer.grant(options.budget_per_face);
    // Circumcentre inside (or on) its face: barycentric weights from the 3D
    // squared sides directly, more accurate than through the planar layout.
    {
      const auto v = mesh.face_vertices(f);
      std::array<double, 3> sq{};
      for (std::size_t k = 0; k < 3; ++k) {
        sq[k] = (positions[v[(k + 1) % 3]] - positions[v[(k + 2) % 3]]).squaredNorm();
      }
      std::array<double, 3> w{};
      for (std::size_t k = 0; k < 3; ++k) w[k] = sq[k] * (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]);
      const double sum = w[0] + w[1] + w[2];
      if (w[0] >= 0.0 && w[1] >= 0.0 && w[2] >= 0.0 && sum > 0.0) {
        d.face_points[f] = (w[0] * positions[v[0]] + w[1] * positions[v[1]] + w[2] * positions[v[2]]) / sum;
        continue;
      }
    }
    const Layout l = tracer.layout(mesh.halfedge(f));
    const Vec2 centroid = (1.0 / 3.0) * (l.p[0] + l.p[1] + l.p[2]);
    const Tracer::Walk w = tracer.walk(l, centroid, circumcentre(l), -1);
    d.face_points[f] = w.points.back().x;
    d.clamped_to_boundary += w.clamped ? 1 : 0;
    d.truncated_walks += w.truncated ? 1 : 0;
  }

  // Voronoi edges: walks from the midpoint of e along its perpendicular
  // bisector to each circumcentre, in the plane of the faces unfolded across e;
  // the Voronoi edge is the part of the bisector between the two.
  d.edge_polylines.resize(mesh.num_edges());
  for (std::uint32_t ei = 0; ei < mesh.num_edges(); ++ei) {
    const Edge e(ei);
    tracer.grant(options.budget_per_edge);
    std::vector<Vec3>& line = d.edge_polylines[ei];
    Halfedge h0 = HalfedgeMesh::halfedge(e, 0);
    if (mesh.is_boundary(h0)) h0 = HalfedgeMesh::twin(h0);
    const Layout l0 = tracer.layout(h0);  // side 0 is e, p[0] -> p[1]
    const Vec2 mid = 0.5 * (l0.p[0] + l0.p[1]);
    const Vec3 mid3 = 0.5 * (positions[mesh.tail(h0)] + positions[mesh.tip(h0)]);
    const Vec2 c0 = circumcentre(l0);
    if (mesh.is_boundary(HalfedgeMesh::twin(h0))) {
      const Tracer::Walk w = tracer.walk(l0, mid, c0, -1);
      d.clamped_to_boundary += w.clamped ? 1 : 0;
      d.truncated_walks += w.truncated ? 1 : 0;
      for (auto it = w.points.rbegin(); it != w.points.rend(); ++it) append_dedup(line, it->x);
      append_dedup(line, mid3);
    } else {
      const Layout l1 = tracer.unfold(l0, 0);
      const Vec2 c1 = circumcentre(l1);
      // Signed positions along the bisector direction n (into the face of h0).
      const Vec2 along = l0.p[1] - l0.p[0];
      const Vec2 n = (1.0 / std::max(norm(along), std::numeric_limits<double>::min())) *
                     Vec2{-along.y, along.x};
      const double s0 = dot(c0 - mid, n), s1 = dot(c1 - mid, n);
      // Each walk goes from mid to the farther of (its circumcentre, mid) on
      // its side; the points with s between s1 and s0 form the Voronoi edge.
      std::vector<std::pair<double, Vec3>> pts;
      pts.emplace_back(0.0, mid3);
      const auto collect = [&](const Layout& start, double s_target) {
        if (s_target == 0.0) return;
        const Tracer::Walk w = tracer.walk(start, mid, mid + s_target * n, -1);
        d.clamped_to_boundary += w.clamped ? 1 : 0;
        d.truncated_walks += w.truncated ? 1 : 0;
        for (const Tracer::Point& p : w.points) pts.emplace_back(p.t * s_target, p.x);
      };
      const double hi = std::max({s0, s1, 0.0}), lo = std::min({s0, s1, 0.0});
      collect(l0, hi);
      collect(l0, lo);
      std::stable_sort(pts.begin(), pts.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      // From c0 (s0) to c1 (s1): keep the points in between, inclusive ends.
      const double from = s0, to = s1;
      const bool descending = from >= to;
      std::vector<Vec3> kept;
      for (const auto& [s, x] : pts) {
        if (descending ? (s <= from && s >= to) : (s >= from && s <= to)) kept.push_back(x);
      }
      if (!descending) std::reverse(kept.begin(), kept.end());
      // The ends: the walk points at s0 and s1 (present unless clamped or
      // truncated before; then the nearest kept point stands in).
      for (const Vec3& x : kept) append_dedup(line, x);
      if (line.empty()) line.push_back(mid3);
    }
    if (line.size() < 2) line.push_back(line.front());
    d.polyline_points += line.size();
  }
}

// Cell areas, edge by edge, from the cotangents (no walk), and their sums.
void add_cell_areas(const HalfedgeMesh& mesh, const Positions& positions, VoronoiDiagram& d) {
  d.cell_areas = VertexData<double>(mesh.num_vertices(), 0.0);
  for (std::uint32_t ei = 0; ei < mesh.num_edges(); ++ei) {
    const Edge e(ei);
    double cot_sum = 0.0;
    for (int i = 0; i < 2; ++i) {
      const Halfedge h = HalfedgeMesh::halfedge(e, i);
      if (!mesh.is_boundary(h)) cot_sum += cot_opposite(mesh, positions, h);
    }
    if (cot_sum < 0.0) ++d.negative_weight_edges;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    const double sq = (positions[mesh.tail(h)] - positions[mesh.tip(h)]).squaredNorm();
    const double share = cot_sum * sq / 8.0;
    d.cell_areas[mesh.tail(h)] += share;
    d.cell_areas[mesh.tip(h)] += share;
  }
  double min_area = std::numeric_limits<double>::infinity();
  for (std::uint32_t vi = 0; vi < mesh.num_vertices(); ++vi) {
    d.cell_area_sum += d.cell_areas[Vertex(vi)];
    if (!mesh.is_isolated(Vertex(vi))) min_area = std::min(min_area, d.cell_areas[Vertex(vi)]);
  }
  d.min_cell_area = std::isfinite(min_area) ? min_area : 0.0;
  d.surface_area = surface_area(mesh, positions);
}

VoronoiDiagram unscaled_voronoi_diagram(const HalfedgeMesh& mesh, const Positions& positions,
                                        const VoronoiOptions& options) {
  DELMESH_ASSERT(positions.size() == mesh.num_vertices());
  const std::size_t max_steps =
      options.max_walk_steps > 0 ? options.max_walk_steps : mesh.num_faces() + 16;
  // On a mesh that is not Delaunay a circumcentre can lie many faces away, and
  // a walk may wind round a vertex or between the two sides of a thin part
  // for as long as its own bound: unbudgeted, the walks took O(F^2) steps and
  // points. Each face and edge adds its share to the budget before its walks,
  // so that a long walk spends what the walks before it saved and not the
  // share of those after it (docs/design.md, "The Voronoi walks' budget").
  Tracer tracer(mesh, positions, max_steps, options.budget_start);
  VoronoiDiagram d;
  if (!options.areas_only) walk_diagram(mesh, positions, options, tracer, d);
  add_cell_areas(mesh, positions, d);
  d.walk_steps = tracer.steps();
  return d;
}

}  // namespace

VoronoiDiagram voronoi_diagram(const HalfedgeMesh& mesh, const Positions& positions,
                               const VoronoiOptions& options) {
  validate_position_count(mesh, positions);
  // Coordinates near 1e200 or 1e-200 overflow or underflow the squared sides
  // and the layouts: the diagram is built on the positions scaled by a power
  // of two (exact) and scaled back (docs/design.md, "Scale").
  const int k = detail::positions_scale({positions.raw()});
  if (k == 0) return unscaled_voronoi_diagram(mesh, positions, options);
  Positions scaled = positions;
  detail::scale_positions(scaled.raw(), k);
  VoronoiDiagram d = unscaled_voronoi_diagram(mesh, scaled, options);
  detail::scale_positions(d.face_points.raw(), -k);
  for (std::vector<Vec3>& line : d.edge_polylines) detail::scale_positions(line, -k);
  for (double& a : d.cell_areas.raw()) {
    const double back = std::ldexp(a, -2 * k);
    if (a != 0.0 && (back == 0.0 || std::isinf(back))) ++d.areas_out_of_range;
    a = back;
  }
  d.cell_area_sum = std::ldexp(d.cell_area_sum, -2 * k);
  d.min_cell_area = std::ldexp(d.min_cell_area, -2 * k);
  d.surface_area = std::ldexp(d.surface_area, -2 * k);
  return d;
}

}  // namespace delmesh
