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

std::vector<double> distances_to_surface(std::span<const Vec3> points, std::span<const Vec3> pos,
                                         std::span<const Triangle> tri,
                                         std::span<const std::uint32_t> hints) {
  std::vector<double> out(points.size(), 0.0);
  if (!hints.empty() && hints.size() != points.size())
    throw InputError(fmt::format("{} hints for {} points", hints.size(), points.size()));
  for (const std::uint32_t v : hints)
    if (v >= pos.size()) throw InputError(fmt::format("hint vertex {} of {}", v, pos.size()));
  if (points.empty()) return out;
  std::vector<CgalTriangle> triangles;
  std::vector<std::uint32_t> kept;  // per triangle: its index in `tri`
  triangles.reserve(tri.size());
  for (std::size_t f = 0; f < tri.size(); ++f) {
    for (const std::uint32_t v : tri[f])
      if (v >= pos.size())
        throw InputError(fmt::format("triangle {} refers to vertex {} of {}", f, v, pos.size()));
    const CgalTriangle t(to_point(pos[tri[f][0]]), to_point(pos[tri[f][1]]),
                         to_point(pos[tri[f][2]]));
    if (t.is_degenerate()) continue;
    triangles.push_back(t);
    if (!hints.empty()) kept.push_back(static_cast<std::uint32_t>(f));
  }
  if (triangles.empty()) throw InputError("no triangle with three non-collinear corners");
  // The kept triangles at each vertex (compressed rows), for the hints.
  std::vector<std::uint32_t> first, around;
  if (!hints.empty()) {
    first.assign(pos.size() + 1, 0);
    for (const std::uint32_t f : kept)
      for (const std::uint32_t v : tri[f]) ++first[v + 1];
    for (std::size_t v = 0; v < pos.size(); ++v) first[v + 1] += first[v];
    around.resize(first.back());
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t k = 0; k < kept.size(); ++k)
      for (const std::uint32_t v : tri[kept[k]]) around[fill[v]++] = k;
  }
  Tree tree(triangles.begin(), triangles.end());
  // Without hints CGAL builds a point tree to find where each search starts;
  // starting from the closest point on the triangles at a vertex near the
  // query makes it unnecessary and the searches short, often empty
  // (docs/design.md, "The report page").
  if (hints.empty()) tree.accelerate_distance_queries();
  const Kernel::Construct_projected_point_3 project;
  // The start: the closest point on the triangles at the hint vertex, then
  // on a triangle across a side of the closest so far while that comes
  // closer (each step is strictly closer, so the walk ends; the cap only
  // bounds it). On a flat mesh of long slivers the tree cannot tell the few
  // triangles that hold a point from the many whose boxes do, and the walk
  // finds the one that does (docs/design.md, "The report page").
  const auto walk = [&](const Point& q, std::uint32_t v) {
    constexpr int kSteps = 1 << 16;
    std::uint32_t best = around[first[v]];
    Point start = project(triangles[best], q);
    FT d = CGAL::squared_distance(q, start);
    for (std::uint32_t k = first[v] + 1; k < first[v + 1]; ++k) {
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
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Point q = to_point(points[i]);
      const std::uint32_t v = hints.empty() ? 0 : hints[i];
      if (hints.empty() || first[v] == first[v + 1]) {
        out[i] = search(tree, q, tree.best_hint(q).first);  // CGAL's start
        continue;
      }
      out[i] = search(tree, q, walk(q, v));
    }
  });
  return out;
}

}  // namespace delmesh
