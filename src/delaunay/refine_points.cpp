// The split points of the swap mode's refinement (refine_points.h).

#include "refine_points.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/power_scale.h"

namespace delmesh::detail {

std::array<Vec3, 3> exposed3_split_points(const Vec3& w, const std::array<Vec3, 3>& ends) {
  // Lengths in units where the longest difference is in [1/2, 1) (exact; the
  // ratios do not change), so that a valence-three vertex a few subnormals
  // from its neighbours still gets its split points.
  std::array<Vec3, 3> dirs;
  for (int i = 0; i < 3; ++i) dirs[i] = ends[i] - w;
  const int k = scale_exponent({dirs[0].x(), dirs[0].y(), dirs[0].z(), dirs[1].x(), dirs[1].y(),
                                dirs[1].z(), dirs[2].x(), dirs[2].y(), dirs[2].z()});
  std::array<double, 3> norms{};
  for (int i = 0; i < 3; ++i) norms[i] = scaled(dirs[i], -k).norm();
  const double s = 0.5 * std::min({norms[0], norms[1], norms[2]});
  std::array<Vec3, 3> points;
  for (int i = 0; i < 3; ++i) points[i] = w + (s / norms[i]) * dirs[i];
  return points;
}

// Definition 4: boundary edge [a, b] (h = a -> b, interior side) sees an
// obtuse angle C at its apex c. The split point x is chosen by the angle
// phi = angle(a, c, x). Both new boundary edges stay non-obtuse for phi in
// [C - 90, 90]; a neighbouring side that is itself a boundary edge must not
// become obtuse either: [a, c] needs phi >= 90 - A (the angle at x in
// (a, x, c) is 180 - A - phi), [c, b] needs phi <= 90 - A. We take the middle
// of the allowed interval: with no boundary neighbour that is C / 2, the
// paper's bisector; beside one boundary neighbour it keeps a margin, so no
// cascade of splits runs into a sharp corner; for an ear (both neighbours on
// the boundary) it is the foot of the perpendicular from c. docs/design.md.
Vec3 boundary_split_point(const Vec3& a, const Vec3& b, const Vec3& c, bool ca_boundary,
                          bool bc_boundary, BoundarySplit rule) {
  // The sides in units where the largest is in [1/2, 1) (exact; angles and
  // the parameter below do not change), so that a corner a few subnormals
  // wide, or one near 1e200, still gets its split point.
  Vec3 ba = b - a, ca = c - a, ac = a - c, bc = b - c;
  const int k =
      scale_exponent({ba.x(), ba.y(), ba.z(), ca.x(), ca.y(), ca.z(), bc.x(), bc.y(), bc.z()});
  for (Vec3* w : {&ba, &ca, &ac, &bc}) *w = scaled(*w, -k);
  if (rule == BoundarySplit::bisector)
    return a + (ac.norm() / (ac.norm() + bc.norm())) * (b - a);
  const double angle_a = std::atan2(ba.cross(ca).norm(), ba.dot(ca));
  const double angle_c = std::atan2(ac.cross(bc).norm(), ac.dot(bc));
  const double right = std::numbers::pi / 2;
  double lo = angle_c - right, hi = right;
  if (ca_boundary) lo = std::max(lo, right - angle_a);
  if (bc_boundary) hi = std::min(hi, right - angle_a);
  const double phi = lo <= hi ? 0.5 * (lo + hi) : 0.5 * angle_c;
  // Law of sines in (a, x, c): |ax| = |ac| sin(phi) / sin(A + phi).
  const double ax = ca.norm() * std::sin(phi) / std::sin(angle_a + phi);
  double t = ax / ba.norm();
  if (!(t > 0.0 && t < 1.0)) t = ac.norm() / (ac.norm() + bc.norm());  // bisector
  return a + t * (b - a);
}

}  // namespace delmesh::detail
