#include "delmesh/stats/angle_stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace delmesh {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;
const double kCos30 = std::cos(std::numbers::pi / 6);
const double kCos120 = std::cos(2 * std::numbers::pi / 3);

}  // namespace

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  SurfaceStats s;
  const std::size_t nf = mesh.num_faces();
  if (nf == 0) return s;
  // Corners are classified by their cosine (one sqrt and one division each,
  // no atan2); only the extreme corners get an accurate atan2 angle at the end.
  double max_cos = -2.0, min_cos = 2.0;
  Halfedge min_corner, max_corner;
  std::size_t below = 0, above = 0;
  double area = 0.0, comp = 0.0;  // Kahan summation
  for (std::size_t i = 0; i < nf; ++i) {
    const Halfedge h0 = mesh.halfedge(Face(static_cast<std::uint32_t>(i)));
    const Halfedge h1 = mesh.next(h0), h2 = mesh.next(h1);
    const Vec3& a = pos[mesh.tail(h0)];
    const Vec3& b = pos[mesh.tip(h0)];
    const Vec3& c = pos[mesh.tip(h1)];
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    const double lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
    // Corner opposite halfedge h: at c for h0 (between ca and -bc), etc.
    const double cos_c = -ca.dot(bc) / std::sqrt(lca * lbc);
    const double cos_a = -ab.dot(ca) / std::sqrt(lab * lca);
    const double cos_b = -bc.dot(ab) / std::sqrt(lbc * lab);
    const double cs[3] = {cos_c, cos_a, cos_b};
    const Halfedge hs[3] = {h0, h1, h2};
    for (int k = 0; k < 3; ++k) {
      const double x = std::isfinite(cs[k]) ? cs[k] : 1.0;  // a zero-length side: angle 0
      if (x > max_cos) {
        max_cos = x;
        min_corner = hs[k];
      }
      if (x < min_cos) {
        min_cos = x;
        max_corner = hs[k];
      }
      below += x > kCos30;
      above += x < kCos120;
    }
    const double y = 0.5 * ab.cross(bc).norm() - comp;
    const double t = area + y;
    comp = (t - area) - y;
    area = t;
  }
  s.angles.corners = 3 * nf;
  s.angles.min_deg = opposite_angle(mesh, pos, min_corner) * kToDeg;
  s.angles.max_deg = opposite_angle(mesh, pos, max_corner) * kToDeg;
  s.angles.pct_below_30 = 100.0 * static_cast<double>(below) / static_cast<double>(s.angles.corners);
  s.angles.pct_above_120 = 100.0 * static_cast<double>(above) / static_cast<double>(s.angles.corners);
  s.area = area;
  return s;
}

AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  return surface_stats(mesh, pos).angles;
}

}  // namespace delmesh
