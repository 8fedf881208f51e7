#include "delmesh/stats/point_distance.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "box_tree.h"
#include "delmesh/core/errors.h"
#include "delmesh/core/growth.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh {

namespace {

// The squared distance from p to the segment [u, v]; 0 exactly on it.
double squared_distance_to_segment(const Vec3& p, const Vec3& u, const Vec3& v) {
  const Vec3 e = v - u, w = p - u;
  const double t = w.dot(e);
  if (t <= 0) return w.squaredNorm();
  const double ee = e.squaredNorm();
  if (t >= ee) return (p - v).squaredNorm();
  if (collinear(u, v, p)) return 0.0;
  return (w - (t / ee) * e).squaredNorm();
}

// The squared distance from p to the triangle abc (not collinear). Whether
// the foot of p in the triangle's plane is inside is decided by the exact
// predicates: the region tests of the usual closed form (Ericson, 5.1.5)
// lose every digit on slivers and needles, and then give a side's distance
// for a point above the inside (13x too far on a 1e-12-wide sliver) or the
// plane's for a point beside it (10^7x too near on a needle). Outside, the
// nearest of the three sides; inside, the plane's distance
// (squared_distance_to_plane: exact where no corner gives the normal in
// floating point); a point in the triangle or on a side is at 0 exactly.
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // normals_dot_sign(u, v, w, p) > 0: p is beyond the line uv from w. The
  // nearest point is then on a side p is beyond (the triangle is the meet of
  // the three half-planes).
  const bool beyond_ab = normals_dot_sign(a, b, c, p) == Sign::positive;
  const bool beyond_bc = normals_dot_sign(b, c, a, p) == Sign::positive;
  const bool beyond_ca = normals_dot_sign(c, a, b, p) == Sign::positive;
  if (beyond_ab || beyond_bc || beyond_ca) {
    double d = std::numeric_limits<double>::infinity();
    if (beyond_ab) d = std::min(d, squared_distance_to_segment(p, a, b));
    if (beyond_bc) d = std::min(d, squared_distance_to_segment(p, b, c));
    if (beyond_ca) d = std::min(d, squared_distance_to_segment(p, c, a));
    return d;
  }
  if (orient3d(a, b, c, p) == Sign::zero) return 0.0;
  return squared_distance_to_plane(a, b, c, p);
}

}  // namespace

struct SurfaceDistance::Impl {
  std::span<const Vec3> raw;  // the caller's
  std::span<const Vec3> pos;  // `raw`, or `scaled`
  // The distances' products reach the sixth power of the coordinates
  // (squared distance to the plane): far from 1 (beyond 2^-64 or 2^64) the
  // coordinates are scaled by a power of two, which is exact, and so are
  // the queries and the results.
  std::vector<Vec3> scaled;
  int scale = 0;  // the power of two, as an exponent: 2^1030 is no double

  [[nodiscard]] Vec3 to_frame(const Vec3& p) const {
    return scale == 0
               ? p
               : Vec3(std::ldexp(p.x(), scale), std::ldexp(p.y(), scale), std::ldexp(p.z(), scale));
  }
  [[nodiscard]] double from_frame(double d) const { return scale == 0 ? d : std::ldexp(d, -scale); }
  std::span<const Triangle> tri;
  std::vector<std::uint32_t> kept;           // the triangles searched: indices into `tri`
  std::vector<std::uint32_t> first, around;  // the kept triangles at each vertex (rows)
  detail::BoxTree tree;                      // over the kept triangles

  [[nodiscard]] detail::Box box(std::uint32_t k) const {
    detail::Box b;
    for (const std::uint32_t v : tri[kept[k]]) {
      for (int i = 0; i < 3; ++i) {
        b.lo[i] = std::min(b.lo[i], pos[v][i]);
        b.hi[i] = std::max(b.hi[i], pos[v][i]);
      }
    }
    return b;
  }

  [[nodiscard]] double squared_distance(const Vec3& q, std::uint32_t k) const {
    const Triangle& t = tri[kept[k]];
    return squared_distance_to_triangle(q, pos[t[0]], pos[t[1]], pos[t[2]]);
  }

  // The distance from q to the surface, given the squared distance d to a
  // point of it: the tree looks only inside the sphere that d leaves, and
  // stops when the query is on the surface. (A distance that overflows to
  // NaN never counts as closer.) The triangles at vertex `measured`, whose
  // distances d already takes in (start()), are passed over: the sphere
  // holds most of them, and each cost an exact distance again.
  [[nodiscard]] double search(const Vec3& q, double d, std::uint32_t measured = kNoHint) const {
    const std::array<double, 3> at = {q.x(), q.y(), q.z()};
    tree.nearest(at, d, [&](std::uint32_t k) {
      const Triangle& t = tri[kept[k]];
      if (t[0] == measured || t[1] == measured || t[2] == measured) return d;
      if (const double e = squared_distance(q, k); e < d) d = e;
      return d;
    });
    return std::sqrt(d);
  }

  // Where each of `q` (the points `live` of the query) is closest, in one
  // pass over the triangles: d holds the squared distances the points start
  // from, and gets the distances. Each point is measured to every triangle
  // whose box is closer than its start (fixed, so that which are measured
  // does not depend on the threads' order), found through a tree over the
  // points' boxes. Gives up, returning false, past kScanPairs (point,
  // triangle) pairs a triangle plus kScanPairsPerPoint a point: points whose
  // starts reach across the surface (a face between far corners) would make
  // the pass quadratic, where the tree's bound shrinks as it goes. Whether
  // it gives up depends only on the pairs, not on the threads.
  static constexpr std::size_t kScanPairs = 16, kScanPairsPerPoint = 64;
  [[nodiscard]] bool scan(std::span<const Vec3> q, std::span<const std::uint32_t> live,
                          std::span<double> d) const {
    if (live.empty()) return true;
    std::vector<detail::Box> reach(live.size());
    for (std::size_t j = 0; j < live.size(); ++j) {
      const double r =
          std::nextafter(std::sqrt(d[live[j]]), std::numeric_limits<double>::infinity());
      for (int k = 0; k < 3; ++k) {
        reach[j].lo[k] =
            std::nextafter(q[live[j]][k] - r, -std::numeric_limits<double>::infinity());
        reach[j].hi[k] = std::nextafter(q[live[j]][k] + r, std::numeric_limits<double>::infinity());
      }
    }
    const detail::BoxTree points(live.size(), [&](std::uint32_t j) { return reach[j]; });
    const std::vector<double> start(d.begin(), d.end());
    const std::size_t budget = kScanPairs * kept.size() + kScanPairsPerPoint * live.size();
    std::atomic<std::size_t> pairs{0};
    tbb::parallel_for(
        tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(kept.size()), 4096),
        [&](const auto& r) {
          std::size_t mine = 0;
          for (std::uint32_t k = r.begin(); k != r.end(); ++k) {
            if (mine >= 1024) {  // counted in batches: one atomic add per 1024
              if (pairs.fetch_add(mine, std::memory_order_relaxed) + mine > budget) return;
              mine = 0;
            }
            const detail::Box b = box(k);
            points.overlapping(b, [&](std::uint32_t j) {
              ++mine;
              const std::uint32_t i = live[j];
              const std::array<double, 3> at = {q[i].x(), q[i].y(), q[i].z()};
              if (!(detail::BoxTree::squared_distance(at, b) < start[i])) return;
              const double e = squared_distance(q[i], k);
              std::atomic_ref<double> best(d[i]);
              double now = best.load(std::memory_order_relaxed);
              while (e < now && !best.compare_exchange_weak(now, e, std::memory_order_relaxed)) {
              }
            });
          }
          pairs.fetch_add(mine, std::memory_order_relaxed);
        });
    if (pairs.load() <= budget) return true;
    std::copy(start.begin(), start.end(), d.begin());
    return false;
  }

  // The start of a search from hint vertex v, as a squared distance: to v
  // (0 for a query on it) or to the closest of the triangles at v. From a
  // start that close the tree looks into a few boxes only, and on a flat
  // mesh it is often 0 at once.
  [[nodiscard]] double start(const Vec3& q, std::uint32_t v) const {
    double d = (q - pos[v]).squaredNorm();
    for (std::uint32_t k = first[v]; k < first[v + 1]; ++k)
      d = std::min(d, squared_distance(q, around[k]));
    return d;
  }
};

SurfaceDistance::SurfaceDistance(std::span<const Vec3> pos, std::span<const Triangle> tri,
                                 Tree tree)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.raw = m.pos = pos;
  double largest = 0.0;
  for (const Vec3& p : pos) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  if (largest > 0 && std::isfinite(largest) && std::abs(std::ilogb(largest)) > 64) {
    m.scale = -std::ilogb(largest);
    m.scaled.reserve(pos.size());
    for (const Vec3& p : pos) m.scaled.push_back(m.to_frame(p));
    m.pos = m.scaled;
  }
  m.tri = tri;
  for (std::size_t f = 0; f < tri.size(); ++f)
    for (const std::uint32_t v : tri[f])
      if (v >= pos.size())
        throw InputError(fmt::format("triangle {} refers to vertex {} of {}", f, v, pos.size()));
  std::vector<std::uint8_t> flat(tri.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tri.size(), 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f)
      flat[f] = collinear(m.pos[tri[f][0]], m.pos[tri[f][1]], m.pos[tri[f][2]]) ? 1 : 0;
  });
  detail::reserve_huge(m.kept, tri.size());
  for (std::size_t f = 0; f < tri.size(); ++f)
    if (flat[f] == 0) m.kept.push_back(static_cast<std::uint32_t>(f));
  if (m.kept.empty()) throw InputError("no triangle with three non-collinear corners");
  m.first.assign(pos.size() + 1, 0);
  for (const std::uint32_t f : m.kept)
    for (const std::uint32_t v : tri[f]) ++m.first[v + 1];
  for (std::size_t v = 0; v < pos.size(); ++v) m.first[v + 1] += m.first[v];
  m.around = detail::huge_vector<std::uint32_t>(m.first.back());
  std::vector<std::uint32_t> fill(m.first.begin(), m.first.end() - 1);
  for (std::uint32_t k = 0; k < m.kept.size(); ++k)
    for (const std::uint32_t v : tri[m.kept[k]]) m.around[fill[v]++] = k;
  if (tree == Tree::now) build_tree();
}

void SurfaceDistance::build_tree(const std::atomic<bool>* stop) {
  Impl& m = *impl_;
  if (m.tree.empty())
    m.tree = detail::BoxTree(
        m.kept.size(), [&m](std::uint32_t k) { return m.box(k); }, stop);
}

bool SurfaceDistance::has_tree() const {
  return !impl_->tree.empty();
}

bool SurfaceDistance::scans(std::size_t points, std::span<const std::uint32_t> hints) const {
  const Impl& m = *impl_;
  if (points == 0 || hints.size() != points || points > m.kept.size() / 16) return false;
  return std::all_of(hints.begin(), hints.end(), [&](std::uint32_t v) {
    return v < m.pos.size() && m.first[v] != m.first[v + 1];
  });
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
  std::vector<double> out = detail::huge_vector<double>(points.size(), 0.0);
  const auto hinted = [&](std::size_t i) {
    return !hints.empty() && hints[i] != kNoHint && m.first[hints[i]] != m.first[hints[i] + 1];
  };
  // Without a hint the search starts from a corner of the surface, and the
  // tree finds the rest.
  const Vec3& anywhere = m.pos[m.tri[m.kept[0]][0]];
  // The surface is within 2^65 of the origin here; from beyond 2^200 every
  // point of it is at the same distance to double precision (relative
  // 2^-134), which stableNorm() gives without squaring: the squares would
  // overflow.
  const double far = std::ldexp(1.0, 200);
  const bool scan = scans(points.size(), hints);
  if (!scan) build_tree();
  std::vector<Vec3> scaled;
  std::vector<double> d;           // the scan's squared distances
  std::vector<std::uint8_t> near;  // the scan's points not too far to search
  if (scan) {
    scaled = detail::huge_vector<Vec3>(points.size(), Vec3::Zero());
    d = detail::huge_vector<double>(points.size());
    near = detail::huge_vector<std::uint8_t>(points.size());
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3 q = m.to_frame(points[i]);
      // (A NaN coordinate goes here too: Eigen's maxCoeff may pass it over,
      // and the exact predicates cannot take it.)
      if (!q.allFinite() || !(q.cwiseAbs().maxCoeff() <= far)) {
        // In the caller's frame: in ours the point may be beyond the doubles.
        out[i] = (points[i] - m.raw[m.tri[m.kept[0]][0]]).stableNorm();
        continue;
      }
      const bool hint = hinted(i);
      const double start = hint ? m.start(q, hints[i]) : (q - anywhere).squaredNorm();
      if (scan) {
        scaled[i] = q;
        d[i] = start;
        near[i] = 1;
      } else {
        out[i] = m.from_frame(m.search(q, start, hint ? hints[i] : kNoHint));
      }
    }
  });
  if (scan) {
    std::vector<std::uint32_t> live;  // near, and not yet at 0
    for (std::size_t i = 0; i < points.size(); ++i)
      if (near[i] && d[i] > 0) live.push_back(static_cast<std::uint32_t>(i));
    if (m.scan(scaled, live, d)) {
      for (std::size_t i = 0; i < points.size(); ++i)
        if (near[i]) out[i] = m.from_frame(std::sqrt(d[i]));
    } else {  // the starts reach too far: the tree after all
      build_tree();
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024),
                        [&](const auto& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            if (near[i]) out[i] = m.from_frame(m.search(scaled[i], d[i]));
                        });
    }
  }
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
