#pragma once
// Internal: the per-face accumulation behind surface_stats, for passes that
// visit the faces anyway (the exact scans of make_delaunay) and for ranges of
// faces on several threads.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "delmesh/stats/angle_stats.h"
#include "geometry/compensated_sum.h"
#include "geometry/filter.h"
#include "geometry/power_scale.h"

namespace delmesh::detail {

/// Faces per accumulator, merged in order: by make_delaunay's scans (a chunk
/// per worker task) and by surface_stats alike, so that both sum the areas
/// in the same order and agree bit for bit.
inline constexpr std::size_t kFaceChunk = 4096;

class FaceStatsAccumulator {
 public:
  /// Bits of add()'s result: the corners certainly acute, and kSurelyProper.
  static constexpr unsigned kAcuteCorners = 0b111u, kSurelyProper = 0b1000u;

  /// Face with halfedges h0, h1, h2 (h0 runs a -> b, h1 b -> c). Returns a
  /// mask of the corners that are certainly acute by the exact sign of their
  /// cosine (bit k: the corner opposite hk), for the scan that decides which
  /// edges cannot be NLD: an edge is NLD only beside a corner that is not;
  /// and kSurelyProper when the three points are certainly distinct and not
  /// on a line.
  /// add()'s result without the statistics: the classification alone, for
  /// scans whose caller did not ask for them.
  static unsigned classify(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    const double lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
    if (!(std::min(lab, std::min(lbc, lca)) >= kTiny && std::max(lab, std::max(lbc, lca)) <= kHuge))
      return 0;  // nothing certified: every corner goes to the exact tests
    const double ds[3] = {-ca.dot(bc), -ab.dot(ca), -bc.dot(ab)};
    const double ls[3] = {lca * lbc, lab * lca, lbc * lab};
    unsigned acute = 0, straight = 0;
    for (int k = 0; k < 3; ++k) {
      const double dd = ds[k] * std::abs(ds[k]);
      acute |= static_cast<unsigned>(dot_certainly_positive(dd, ls[k])) << k;
      straight |= static_cast<unsigned>(!cosine_surely_below_one(dd, ls[k])) << k;
    }
    return acute | ((straight & ~acute) == 0 ? kSurelyProper : 0u);
  }

  unsigned add(Halfedge h0, Halfedge h1, Halfedge h2, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Corners are classified by their signed squared cosine d |d| / (l1 l2),
    // which orders like the cosine; it is compared with each bound as
    // d |d| against bound * l1 l2, so the division runs only when a corner
    // becomes the extreme one, and only the extreme corners get an accurate
    // atan2 angle at the end.
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    const double lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
    // Corner opposite halfedge h: at c for h0 (between ca and -bc), etc.
    const double ds[3] = {-ca.dot(bc), -ab.dot(ca), -bc.dot(ab)};
    const double ls[3] = {lca * lbc, lab * lca, lbc * lab};
    const Halfedge hs[3] = {h0, h1, h2};
    // The filter's precondition, and the range where the products below
    // neither overflow nor lose a factor to underflow.
    const bool in_filter_range =
        std::min(lab, std::min(lbc, lca)) >= kTiny && std::max(lab, std::max(lbc, lca)) <= kHuge;
    unsigned acute = 0, straight = 0;
    if (!in_filter_range) {  // rare: nothing certified, keys from scaled sides
      add_corners_scaled(ab, bc, ca, hs);
    } else {
      for (int k = 0; k < 3; ++k) {
        const double d = ds[k], l = ls[k], dd = d * std::abs(d);
        acute |= static_cast<unsigned>(dot_certainly_positive(dd, l)) << k;
        straight |= static_cast<unsigned>(!cosine_surely_below_one(dd, l)) << k;
        if (dd > max_key_ * l) {
          max_key_ = dd / l;
          min_corner_ = hs[k];
        }
        if (dd < min_key_ * l) {
          min_key_ = dd / l;
          max_corner_ = hs[k];
        }
        below_ += dd > kCos30Sq * l;
        above_ += dd < -kCos120Sq * l;
      }
    }
    const double sq = ab.cross(bc).squaredNorm();
    area_.add((sq > 1e-290 && sq < 1e290) ? 0.5 * std::sqrt(sq) : triangle_area(a, b, c));
    ++faces_;
    // Sides in range are not zero, so the points are distinct; three points
    // on a line have a straight corner, which is not certainly acute: a face
    // whose other corners all have |cos| < 1 for sure is proper.
    const bool proper = in_filter_range && (straight & ~acute) == 0;
    return acute | (proper ? kSurelyProper : 0u);
  }

  /// Adds the faces of `o` (another range of the same mesh).
  void merge(const FaceStatsAccumulator& o) {
    if (o.max_key_ > max_key_) {
      max_key_ = o.max_key_;
      min_corner_ = o.min_corner_;
    }
    if (o.min_key_ < min_key_) {
      min_key_ = o.min_key_;
      max_corner_ = o.max_corner_;
    }
    below_ += o.below_;
    above_ += o.above_;
    area_.add(o.area_);
    faces_ += o.faces_;
  }

  /// The statistics of the faces added (atan2 angles of the extreme corners).
  [[nodiscard]] SurfaceStats finish(const HalfedgeMesh& mesh, const Positions& pos) const {
    SurfaceStats s;
    if (faces_ == 0) return s;
    constexpr double kToDeg = 180.0 / std::numbers::pi;
    s.angles.corners = 3 * faces_;
    s.angles.min_deg = opposite_angle(mesh, pos, min_corner_) * kToDeg;
    s.angles.max_deg = opposite_angle(mesh, pos, max_corner_) * kToDeg;
    const auto corners = static_cast<double>(s.angles.corners);
    s.angles.pct_below_30 = 100.0 * static_cast<double>(below_) / corners;
    s.angles.pct_above_120 = 100.0 * static_cast<double>(above_) / corners;
    s.area = area_.sum;
    return s;
  }

 private:
  static constexpr double kCos30Sq = 0.75, kCos120Sq = 0.25;

  // The keys are scale-free: each side divided by a power of two of its own
  // (scaled to a largest coordinate in [1/2, 1)), so that sides whose squares
  // under- or overflow (beyond about 1e-145 and 1e145), or whose ratio is
  // beyond 1e150, still get their angles; a zero side gives angle 0.
  void add_corners_scaled(const Vec3& ab, const Vec3& bc, const Vec3& ca, const Halfedge* hs) {
    const Vec3 u = unit_scaled(ab), v = unit_scaled(bc), w = unit_scaled(ca);
    const double lu = u.squaredNorm(), lv = v.squaredNorm(), lw = w.squaredNorm();
    const double ds[3] = {-w.dot(v), -u.dot(w), -v.dot(u)};
    const double ls[3] = {lw * lv, lu * lw, lv * lu};
    for (int k = 0; k < 3; ++k) {
      const double l = ls[k];
      add_corner_key((l > 0 && std::isfinite(l)) ? ds[k] * std::abs(ds[k]) / l : 1.0, hs[k]);
    }
  }
  void add_corner_key(double key, Halfedge h) {
    if (key > max_key_) {
      max_key_ = key;
      min_corner_ = h;
    }
    if (key < min_key_) {
      min_key_ = key;
      max_corner_ = h;
    }
    below_ += key > kCos30Sq;
    above_ += key < -kCos120Sq;
  }

  double max_key_ = -2.0, min_key_ = 2.0;
  Halfedge min_corner_, max_corner_;
  std::size_t below_ = 0, above_ = 0, faces_ = 0;
  CompensatedSum area_;
};

}  // namespace delmesh::detail
