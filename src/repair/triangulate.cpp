// Polygons to triangles (repair): ear clipping on the coordinate plane
// nearest the polygon's best-fit plane (the Newell normal's dominant axis
// dropped, so the projected coordinates are the input's own and the
// orientation tests are exact). A simple polygon gets a triangulation with no
// overlap, hence no fold; a self-overlapping one still gets n - 2 triangles.
//
// After Eberly ("Triangulation by Ear Clipping"): the corners left are a
// linked ring; a clip changes only its two neighbours' status, so candidates
// wait in a queue; and only corners that do not turn left can lie in an ear
// of a simple polygon, so an ear is tested against those alone, found by
// one coordinate in a sorted list. The queue takes the candidate of
// narrowest extent in it first: in loop order each clip's neighbour is the next
// candidate, and the ears fan out from one corner over the whole polygon,
// each tested against most of it. A vector scanned in full per test took
// 71 s on a 10^5-corner polygon.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <tuple>
#include <vector>

#include "delmesh/geometry/predicates.h"
#include "geometry/power_scale.h"
#include "repair/soup.h"

namespace delmesh::repair_detail {

std::vector<std::array<std::uint32_t, 3>> ear_clip(std::span<const Vec3> loop) {
  const auto n = static_cast<std::uint32_t>(loop.size());
  // The Newell normal from the corners scaled by a power of two that brings
  // the largest near 1: its products underflowed to 0 near 1e-300 (every
  // corner then projected onto one line) and overflowed to inf - inf near
  // 1e160. It only picks the plane and the sense; the turns are decided on
  // the corners' own coordinates.
  const int shift = -detail::points_exponent(loop);
  const auto scaled = [&](std::size_t i) { return detail::scaled(loop[i % n], shift); };
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) normal += scaled(i).cross(scaled(i + 1));
  int axis = 2;
  if (std::abs(normal.x()) >= std::abs(normal.y()) &&
      std::abs(normal.x()) >= std::abs(normal.z())) {
    axis = 0;
  } else if (std::abs(normal.y()) >= std::abs(normal.z())) {
    axis = 1;
  }
  // (u, v) in cyclic order after the dropped axis: counter-clockwise when the
  // normal's component there is positive.
  const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
  const int sense = normal[axis] < 0 ? -1 : 1;
  auto turn = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return sense * static_cast<int>(orient2d(loop[a][iu], loop[a][iv], loop[b][iu], loop[b][iv],
                                             loop[c][iu], loop[c][iv]));
  };
  // The sort key: the projected coordinate of the larger spread.
  const auto spread = [&](int axis_of) {
    const auto [lo, hi] =
        std::minmax_element(loop.begin(), loop.end(),
                            [&](const Vec3& a, const Vec3& b) { return a[axis_of] < b[axis_of]; });
    return (*hi)[axis_of] - (*lo)[axis_of];
  };
  const int is = spread(iu) >= spread(iv) ? iu : iv;
  std::vector<std::uint32_t> prev(n), next(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  std::vector<std::uint8_t> alive(n, 1), blocking(n, 0);
  // The corners that may block an ear, by that coordinate. A corner that turns left after
  // its neighbour's clip stops blocking; the lists drop such corners when
  // they are half of them. One that starts to turn right (a self-overlapping
  // polygon) is added to `late`, which is scanned whole.
  std::vector<std::uint32_t> by_u, late;
  for (std::uint32_t i = 0; i < n; ++i)
    if (turn(prev[i], i, next[i]) <= 0) {
      blocking[i] = 1;
      by_u.push_back(i);
    }
  std::sort(by_u.begin(), by_u.end(), [&](std::uint32_t a, std::uint32_t b) {
    return loop[a][is] < loop[b][is] || (loop[a][is] == loop[b][is] && a < b);
  });
  auto is_ear = [&](std::uint32_t b) {
    const std::uint32_t a = prev[b], c = next[b];
    if (turn(a, b, c) <= 0) return false;
    // A corner on or inside the candidate would be cut off.
    const auto blocks = [&](std::uint32_t p) {
      return blocking[p] && p != a && p != b && p != c && turn(a, b, p) >= 0 &&
             turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
    };
    const double lo = std::min({loop[a][is], loop[b][is], loop[c][is]});
    const double hi = std::max({loop[a][is], loop[b][is], loop[c][is]});
    auto it = std::lower_bound(by_u.begin(), by_u.end(), lo,
                               [&](std::uint32_t p, double u) { return loop[p][is] < u; });
    for (; it != by_u.end() && loop[*it][is] <= hi; ++it)
      if (blocks(*it)) return false;
    return std::none_of(late.begin(), late.end(), blocks);
  };
  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(n - 2);
  // Candidates by their triangle's extent in it, then index; an entry whose
  // stamp is not its corner's any more is stale (a neighbour was clipped).
  using Candidate = std::tuple<double, std::uint32_t, std::uint32_t>;  // extent, corner, stamp
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  std::vector<std::uint32_t> stamp(n, 0);
  const auto enqueue = [&](std::uint32_t b) {
    const double u0 = loop[prev[b]][is], u1 = loop[b][is], u2 = loop[next[b]][is];
    queue.emplace(std::max({u0, u1, u2}) - std::min({u0, u1, u2}), b, ++stamp[b]);
  };
  for (std::uint32_t i = 0; i < n; ++i) enqueue(i);
  std::uint32_t left = n, start = 0;
  std::size_t stale = 0;  // corners listed that no longer block
  // The corners that turn left (listed once, kept while they may still):
  // the only candidates the fallback below searches.
  std::vector<std::uint32_t> convex;
  std::vector<std::uint8_t> listed(n, 0);
  const auto list_convex = [&](std::uint32_t v) {
    if (!listed[v]) {
      listed[v] = 1;
      convex.push_back(v);
    }
  };
  for (std::uint32_t i = 0; i < n; ++i)
    if (!blocking[i]) list_convex(i);
  const auto clip = [&](std::uint32_t b) {
    const std::uint32_t a = prev[b], c = next[b];
    out.push_back({a, b, c});
    alive[b] = 0;
    if (blocking[b]) {  // a corner the fallback clipped
      blocking[b] = 0;
      ++stale;
    }
    next[a] = c;
    prev[c] = a;
    --left;
    start = c;
    for (const std::uint32_t v : {a, c}) {
      const bool reflex = turn(prev[v], v, next[v]) <= 0;
      if (!blocking[v] && reflex) {
        blocking[v] = 1;
        late.push_back(v);
      } else if (blocking[v] && !reflex) {
        blocking[v] = 0;
        ++stale;
      }
      if (!reflex) list_convex(v);
      enqueue(v);
    }
    if (2 * stale > by_u.size() + late.size()) {
      const auto gone = [&](std::uint32_t v) { return blocking[v] == 0; };
      by_u.erase(std::remove_if(by_u.begin(), by_u.end(), gone), by_u.end());
      late.erase(std::remove_if(late.begin(), late.end(), gone), late.end());
      stale = 0;
    }
  };
  while (left > 3) {
    if (!queue.empty()) {
      const auto [extent, b, at] = queue.top();
      queue.pop();
      if (alive[b] && at == stamp[b] && is_ear(b)) clip(b);
      continue;
    }
    // The queue is empty: an ear left only by a polygon that is not simple
    // (a clip far away unblocked it: a hole's bridge, a corner the polygon
    // touches twice), searched among the corners that turn left; or none (a
    // degenerate or self-overlapping polygon): then clip a corner that does
    // not turn the wrong way if there is one, else any. A line of 10^5
    // corners has no corner that turns left, so no search.
    std::uint32_t found = n;
    std::erase_if(convex, [&](std::uint32_t v) {
      const bool keep = alive[v] && turn(prev[v], v, next[v]) > 0;
      if (!keep) listed[v] = 0;
      return !keep;
    });
    for (const std::uint32_t v : convex)
      if (is_ear(v)) {
        found = v;
        break;
      }
    for (std::uint32_t v = start, k = 0; k < left && found == n; v = next[v], ++k)
      if (turn(prev[v], v, next[v]) >= 0) found = v;
    clip(found == n ? start : found);
  }
  out.push_back({prev[start], start, next[start]});
  return out;
}

}  // namespace delmesh::repair_detail
