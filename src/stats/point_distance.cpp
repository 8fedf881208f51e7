#include "delmesh/stats/point_distance.h"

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
using CgalTriangle = Kernel::Triangle_3;
using Primitive =
    CGAL::AABB_triangle_primitive<Kernel, std::vector<CgalTriangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::vector<double> distances_to_surface(std::span<const Vec3> points, std::span<const Vec3> pos,
                                         std::span<const Triangle> tri,
                                         std::span<const Vec3> hints) {
  std::vector<double> out(points.size(), 0.0);
  if (!hints.empty() && hints.size() != points.size())
    throw InputError(fmt::format("{} hints for {} points", hints.size(), points.size()));
  if (points.empty()) return out;
  std::vector<CgalTriangle> triangles;
  triangles.reserve(tri.size());
  for (std::size_t f = 0; f < tri.size(); ++f) {
    for (const std::uint32_t v : tri[f])
      if (v >= pos.size())
        throw InputError(fmt::format("triangle {} refers to vertex {} of {}", f, v, pos.size()));
    const CgalTriangle t(to_point(pos[tri[f][0]]), to_point(pos[tri[f][1]]),
                         to_point(pos[tri[f][2]]));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  if (triangles.empty()) throw InputError("no triangle with three non-collinear corners");
  Tree tree(triangles.begin(), triangles.end());
  // Without hints CGAL builds a point tree to find where each search starts;
  // hints near the answer make it unnecessary and the searches shorter
  // (docs/design.md, "The report page": 0.26 s against 0.94 s).
  if (hints.empty()) tree.accelerate_distance_queries();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Point q = to_point(points[i]);
      out[i] = std::sqrt(hints.empty() ? tree.squared_distance(q)
                                       : tree.squared_distance(q, to_point(hints[i])));
    }
  });
  return out;
}

}  // namespace delmesh
