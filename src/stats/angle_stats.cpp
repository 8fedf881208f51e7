#include "delmesh/stats/angle_stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace delmesh {

AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  AngleStats s;
  if (mesh.num_faces() == 0) return s;
  constexpr double to_deg = 180.0 / std::numbers::pi;
  double lo = 1e300, hi = -1e300;
  std::size_t below = 0, above = 0;
  for (std::size_t i = 0; i < mesh.num_faces(); ++i) {
    Halfedge h = mesh.halfedge(Face(static_cast<std::uint32_t>(i)));
    for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
      const double a = opposite_angle(mesh, pos, h) * to_deg;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
      below += a < 30.0;
      above += a > 120.0;
    }
  }
  s.corners = 3 * mesh.num_faces();
  s.min_deg = lo;
  s.max_deg = hi;
  s.pct_below_30 = 100.0 * static_cast<double>(below) / static_cast<double>(s.corners);
  s.pct_above_120 = 100.0 * static_cast<double>(above) / static_cast<double>(s.corners);
  return s;
}

}  // namespace delmesh
