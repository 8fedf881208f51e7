#include "delmesh/stats/angle_stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace delmesh {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;

}  // namespace

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  SurfaceStats s;
  const std::size_t nf = mesh.num_faces();
  if (nf == 0) return s;
  // Corners are classified by their signed squared cosine d |d| / (l1 l2),
  // which orders like the cosine, with one division and no sqrt; only the
  // extreme corners get an accurate atan2 angle at the end.
  constexpr double kCos30Sq = 0.75, kCos120Sq = 0.25;
  double max_key = -2.0, min_key = 2.0;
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
    const double ds[3] = {-ca.dot(bc), -ab.dot(ca), -bc.dot(ab)};
    const double ls[3] = {lca * lbc, lab * lca, lbc * lab};
    const Halfedge hs[3] = {h0, h1, h2};
    for (int k = 0; k < 3; ++k) {
      const double d = ds[k], l = ls[k];
      // A zero-length side: angle 0.
      const double key = (l > 0 && std::isfinite(l)) ? d * std::abs(d) / l : 1.0;
      if (key > max_key) {
        max_key = key;
        min_corner = hs[k];
      }
      if (key < min_key) {
        min_key = key;
        max_corner = hs[k];
      }
      below += key > kCos30Sq;
      above += key < -kCos120Sq;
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
