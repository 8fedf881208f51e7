#include "delmesh/stats/point_distance.h"

#include <array>
#include <cmath>
#include <cstddef>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "delmesh/core/errors.h"

namespace delmesh {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using FT = Kernel::FT;
using CgalTriangle = Kernel::Triangle_3;
using Primitive =
    CGAL::AABB_triangle_primitive<Kernel, std::vector<CgalTriangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// CGAL's closest-point search (a traversal traits for AABB_tree::traversal,
// as its own Projection_traits) that stops once the query is found on the
// surface: nothing is closer than 0. CGAL's own search goes on through every
// box that holds the query, and on a flat mesh of long slivers most boxes do.
class ClosestPointSearch {
 public:
  using Traits = Tree::AABB_traits;
  ClosestPointSearch(const Point& query, const Point& start, const Traits& traits)
      : query_(query), closest_(start), traits_(traits) {}
  [[nodiscard]] bool go_further() const { return closest_ != query_; }
  void intersection(const Point& query, const Tree::Primitive& primitive) {
    closest_ = traits_.closest_point_object()(query, primitive, closest_);
  }
  [[nodiscard]] bool do_intersect(const Point& query, const CGAL::AABB_node<Traits>& node) const {
    return traits_.compare_distance_object()(query, node.bbox(), closest_) == CGAL::SMALLER;
  }
  [[nodiscard]] const Point& closest() const { return closest_; }

 private:
  Point query_, closest_;
  const Traits& traits_;
};

double search(const Tree& tree, const Point& query, const Point& start) {
  ClosestPointSearch s(query, start, tree.traits());
  if (s.go_further()) tree.traversal(query, s);
  return std::sqrt(CGAL::squared_distance(query, s.closest()));
}

}  // namespace

struct SurfaceDistance::Impl {
  std::span<const Vec3> pos;
  std::span<const Triangle> tri;
  std::vector<CgalTriangle> triangles;
  std::vector<std::uint32_t> kept;          // per triangle: its index in `tri`
  std::vector<std::uint32_t> first, around;  // the triangles at each vertex (rows)
  Tree tree;
  bool point_tree = false;

  // The start of a search from hint vertex v: the closest point on the
  // triangles at v, then on a triangle across a side of the closest so far
  // while that comes closer (each step is strictly closer, so the walk ends;
  // the cap only bounds it). On a flat mesh of long slivers the tree cannot
  // tell the few triangles that hold a point from the many whose boxes do,
  // and the walk finds the one that does (docs/design.md, "The report page").
  [[nodiscard]] Point walk(const Point& q, std::uint32_t v) const {
    constexpr int kSteps = 1 << 16;
    const Kernel::Construct_projected_point_3 project;
    // The vertex itself first: exact, and a query on it is done. A
    // projection that overflows (NaN) never counts as closer.
    std::uint32_t best = around[first[v]];
    Point start = to_point(pos[v]);
    FT d = CGAL::squared_distance(q, start);
    for (std::uint32_t k = first[v]; k < first[v + 1]; ++k) {
      const Point p = project(triangles[around[k]], q);
      if (const FT e = CGAL::squared_distance(q, p); e < d) {
        d = e;
        start = p;
        best = around[k];
      }
    }
    for (int step = 0; step < kSteps && d > 0; ++step) {
      const std::uint32_t from = best;
      const Triangle& t = tri[kept[from]];
      for (int side = 0; side < 3; ++side) {
        const std::uint32_t a = t[side], b = t[(side + 1) % 3];
        for (std::uint32_t k = first[a]; k < first[a + 1]; ++k) {
          const std::uint32_t g = around[k];
          const Triangle& u = tri[kept[g]];
          if (g == from || (u[0] != b && u[1] != b && u[2] != b)) continue;
          const Point p = project(triangles[g], q);
          if (const FT e = CGAL::squared_distance(q, p); e < d) {
            d = e;
            start = p;
            best = g;
          }
        }
      }
      if (best == from) break;
    }
    return start;
  }
};

SurfaceDistance::SurfaceDistance(std::span<const Vec3> pos, std::span<const Triangle> tri)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.pos = pos;
  m.tri = tri;
  m.triangles.reserve(tri.size());
  m.kept.reserve(tri.size());
  for (std::size_t f = 0; f < tri.size(); ++f) {
    for (const std::uint32_t v : tri[f])
      if (v >= pos.size())
        throw InputError(fmt::format("triangle {} refers to vertex {} of {}", f, v, pos.size()));
    const CgalTriangle t(to_point(pos[tri[f][0]]), to_point(pos[tri[f][1]]),
                         to_point(pos[tri[f][2]]));
    if (t.is_degenerate()) continue;
    m.triangles.push_back(t);
    m.kept.push_back(static_cast<std::uint32_t>(f));
  }
  if (m.triangles.empty()) throw InputError("no triangle with three non-collinear corners");
  m.first.assign(pos.size() + 1, 0);
  for (const std::uint32_t f : m.kept)
    for (const std::uint32_t v : tri[f]) ++m.first[v + 1];
  for (std::size_t v = 0; v < pos.size(); ++v) m.first[v + 1] += m.first[v];
  m.around.resize(m.first.back());
  std::vector<std::uint32_t> fill(m.first.begin(), m.first.end() - 1);
  for (std::uint32_t k = 0; k < m.kept.size(); ++k)
    for (const std::uint32_t v : tri[m.kept[k]]) m.around[fill[v]++] = k;
  m.tree.insert(m.triangles.begin(), m.triangles.end());
  m.tree.build();
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

std::vector<double> SurfaceDistance::operator()(std::span<const Vec3> points,
                                                std::span<const std::uint32_t> hints) {
  Impl& m = *impl_;
  if (!hints.empty() && hints.size() != points.size())
    throw InputError(fmt::format("{} hints for {} points", hints.size(), points.size()));
  for (const std::uint32_t v : hints)
    if (v >= m.pos.size() && v != kNoHint)
      throw InputError(fmt::format("hint vertex {} of {}", v, m.pos.size()));
  std::vector<double> out(points.size(), 0.0);
  const auto hinted = [&](std::size_t i) {
    return !hints.empty() && hints[i] != kNoHint && m.first[hints[i]] != m.first[hints[i] + 1];
  };
  // Without hints CGAL builds a point tree to find where each search starts;
  // a walk from a vertex near the query makes it unnecessary and the
  // searches short, often empty (docs/design.md, "The report page").
  bool any_unhinted = false;
  for (std::size_t i = 0; i < points.size() && !any_unhinted; ++i) any_unhinted = !hinted(i);
  if (any_unhinted && !points.empty() && !m.point_tree) {
    m.tree.accelerate_distance_queries();
    m.point_tree = true;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Point q = to_point(points[i]);
      out[i] = search(m.tree, q, hinted(i) ? m.walk(q, hints[i]) : m.tree.best_hint(q).first);
    }
  });
  return out;
}

std::vector<double> distances_to_surface(std::span<const Vec3> points, std::span<const Vec3> pos,
                                         std::span<const Triangle> tri,
                                         std::span<const std::uint32_t> hints) {
  if (!hints.empty() && hints.size() != points.size())
    throw InputError(fmt::format("{} hints for {} points", hints.size(), points.size()));
  if (points.empty()) return {};
  return SurfaceDistance(pos, tri)(points, hints);
}

}  // namespace delmesh
