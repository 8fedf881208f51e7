// planar-random: random points in the unit square plus its corners, with a
// deliberately bad triangulation.
//
// Coordinates are integers in [0, 2^24] scaled by 2^-24, so the orientation
// determinant (at most 2^50 in magnitude) is exact in 64-bit integers: every
// triangle is built strictly counter-clockwise, with no collinear triple.
// The triangulation is a sweep in x order (each new point is joined to every
// hull edge it sees, which makes long slivers), followed by random flips of
// strictly convex quads. Sorting dominates: O(n log n).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "delmesh/core/assert.h"
#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultPoints = 200;
constexpr std::int64_t kScale = std::int64_t{1} << 24;

struct IP {
  std::int64_t x, y;
  friend bool operator==(const IP&, const IP&) = default;
};
bool lex_less(const IP& a, const IP& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

std::int64_t orient(const IP& a, const IP& b, const IP& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Triangles in a corner table: half-edge 3t + i runs from corner i to corner
// i + 1 of triangle t; twin[h] is the opposite half-edge or -1 on the hull.
struct CornerTable {
  std::vector<std::uint32_t> corner;
  std::vector<std::int64_t> twin;

  std::int64_t add(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const auto t = static_cast<std::int64_t>(corner.size() / 3);
    corner.insert(corner.end(), {a, b, c});
    twin.insert(twin.end(), {-1, -1, -1});
    return t;
  }
  void link(std::int64_t h, std::int64_t g) {
    twin[static_cast<std::size_t>(h)] = g;
    twin[static_cast<std::size_t>(g)] = h;
  }
  static std::int64_t next(std::int64_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static std::int64_t prev(std::int64_t h) { return h - h % 3 + (h % 3 + 2) % 3; }
  std::uint32_t tail(std::int64_t h) const { return corner[static_cast<std::size_t>(h)]; }
};

// Sweep triangulation of points sorted lexicographically, the first two being
// (0, 0) and (0, 1) and no other point on x = 0.
CornerTable sweep(const std::vector<IP>& pts) {
  const std::size_t n = pts.size();
  CornerTable ct;
  ct.corner.reserve(3 * (2 * n));
  ct.twin.reserve(3 * (2 * n));
  std::vector<std::uint32_t> hull_next(n), hull_prev(n);
  std::vector<std::int64_t> hull_edge(n);  // inner half-edge along v -> hull_next[v]
  DELMESH_ASSERT(orient(pts[0], pts[1], pts[2]) < 0);
  ct.add(0, 2, 1);
  hull_next[0] = 2, hull_next[2] = 1, hull_next[1] = 0;
  hull_prev[2] = 0, hull_prev[1] = 2, hull_prev[0] = 1;
  hull_edge[0] = 0, hull_edge[2] = 1, hull_edge[1] = 2;
  auto visible = [&](std::uint32_t u, std::uint32_t w, std::uint32_t p) {
    return orient(pts[u], pts[w], pts[p]) < 0;
  };
  for (std::uint32_t p = 3; p < n; ++p) {
    // The previous point is on the hull and sees p (it is the lexicographic
    // maximum so far), so the visible chain contains it.
    std::uint32_t left = p - 1, right = p - 1;
    while (visible(hull_prev[left], left, p)) left = hull_prev[left];
    while (visible(right, hull_next[right], p)) right = hull_next[right];
    DELMESH_ASSERT(left != right);
    std::int64_t previous_spoke = -1;  // half-edge p -> v of the last triangle
    std::int64_t first_spoke = -1;
    for (std::uint32_t v = left; v != right; v = hull_next[v]) {
      const std::uint32_t w = hull_next[v];
      const std::int64_t t = ct.add(w, v, p);
      ct.link(3 * t, hull_edge[v]);
      if (previous_spoke >= 0) ct.link(3 * t + 1, previous_spoke);
      if (first_spoke < 0) first_spoke = 3 * t + 1;
      previous_spoke = 3 * t + 2;
    }
    hull_next[left] = p, hull_prev[p] = left;
    hull_next[p] = right, hull_prev[right] = p;
    hull_edge[left] = first_spoke;
    hull_edge[p] = previous_spoke;
  }
  return ct;
}

// Flips half-edge h's edge if its quad is strictly convex.
bool try_flip(CornerTable& ct, const std::vector<IP>& pts, std::int64_t h) {
  const std::int64_t g = ct.twin[static_cast<std::size_t>(h)];
  if (g < 0) return false;
  const std::uint32_t a = ct.tail(h), b = ct.tail(g);
  const std::uint32_t c = ct.tail(CornerTable::prev(h)), d = ct.tail(CornerTable::prev(g));
  // Triangles (a, b, c) and (b, a, d) become (a, d, c) and (d, b, c).
  if (orient(pts[a], pts[d], pts[c]) <= 0 || orient(pts[d], pts[b], pts[c]) <= 0) return false;
  const std::int64_t t0 = h - h % 3, t1 = g - g % 3;
  const std::int64_t bc = ct.twin[static_cast<std::size_t>(CornerTable::next(h))];
  const std::int64_t ca = ct.twin[static_cast<std::size_t>(CornerTable::prev(h))];
  const std::int64_t ad = ct.twin[static_cast<std::size_t>(CornerTable::next(g))];
  const std::int64_t db = ct.twin[static_cast<std::size_t>(CornerTable::prev(g))];
  auto set = [&](std::int64_t t, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    ct.corner[static_cast<std::size_t>(t)] = x;
    ct.corner[static_cast<std::size_t>(t + 1)] = y;
    ct.corner[static_cast<std::size_t>(t + 2)] = z;
  };
  set(t0, a, d, c);
  set(t1, d, b, c);
  auto relink = [&](std::int64_t slot, std::int64_t outer) {
    ct.twin[static_cast<std::size_t>(slot)] = outer;
    if (outer >= 0) ct.twin[static_cast<std::size_t>(outer)] = slot;
  };
  relink(t0, ad);
  relink(t0 + 2, ca);
  relink(t1, db);
  relink(t1 + 1, bc);
  ct.link(t0 + 1, t1 + 2);
  return true;
}

// -sin(alpha + beta) for the angles opposite half-edge h's interior edge: > 0
// when the edge is not locally Delaunay, and a lower bound of the excess
// alpha + beta - pi.
double nld_margin(const CornerTable& ct, const std::vector<IP>& pts, std::int64_t h) {
  const std::int64_t g = ct.twin[static_cast<std::size_t>(h)];
  auto angle = [&](std::uint32_t apex, std::uint32_t u, std::uint32_t w, double& s, double& c) {
    const double ux = static_cast<double>(pts[u].x - pts[apex].x),
                 uy = static_cast<double>(pts[u].y - pts[apex].y);
    const double wx = static_cast<double>(pts[w].x - pts[apex].x),
                 wy = static_cast<double>(pts[w].y - pts[apex].y);
    const double len = std::sqrt(ux * ux + uy * uy) * std::sqrt(wx * wx + wy * wy);
    c = (ux * wx + uy * wy) / len;
    s = std::abs(ux * wy - uy * wx) / len;
  };
  const std::uint32_t a = ct.tail(h), b = ct.tail(g);
  double s1, c1, s2, c2;
  angle(ct.tail(CornerTable::prev(h)), a, b, s1, c1);
  angle(ct.tail(CornerTable::prev(g)), a, b, s2, c2);
  return -(s1 * c2 + c1 * s2);
}

}  // namespace

IndexedMesh planar_random(const GenerateOptions& options, Rng& rng) {
  int count = or_default(options.resolution, kDefaultPoints);
  if (options.target_faces > 0) {  // F = 2 n + 2 for n interior points and 4 corners
    count = std::max(
        3, static_cast<int>(
               (options.target_faces - std::min<std::size_t>(options.target_faces, 2)) / 2));
  }
  const std::size_t n = static_cast<std::size_t>(count);
  for (;;) {
    std::vector<IP> pts(n + 4);
    auto draw = [&] {
      const auto x = static_cast<std::int64_t>(rng.below(kScale - 1)) + 1;
      const auto y = static_cast<std::int64_t>(rng.below(kScale - 1)) + 1;
      return IP{x, y};
    };
    pts[0] = {0, 0}, pts[1] = {kScale, 0}, pts[2] = {kScale, kScale}, pts[3] = {0, kScale};
    for (std::size_t i = 4; i < pts.size(); ++i) pts[i] = draw();
    // Redraw duplicates until all points differ (the order of equal values is
    // irrelevant, so this is deterministic).
    for (;;) {
      std::sort(pts.begin(), pts.end(), lex_less);
      bool duplicate = false;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (pts[i] == pts[i - 1]) {
          pts[i] = draw();
          duplicate = true;
        }
      }
      if (!duplicate) break;
    }
    CornerTable ct = sweep(pts);
    // Random flips, each half-edge visited once in random order.
    std::vector<std::int64_t> order(ct.corner.size());
    std::iota(order.begin(), order.end(), std::int64_t{0});
    for (std::size_t i = order.size(); i > 1; --i) {
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.below(i))]);
    }
    for (const std::int64_t h : order) {
      if (rng.below(2) == 0) try_flip(ct, pts, h);
    }
    // Make sure some edge is clearly NLD: else flip a Delaunay edge into one.
    constexpr double kMargin = 1e-6;
    bool has_nld = false;
    for (std::int64_t h = 0; h < static_cast<std::int64_t>(ct.corner.size()) && !has_nld; ++h) {
      has_nld = ct.twin[static_cast<std::size_t>(h)] >= 0 && nld_margin(ct, pts, h) > kMargin;
    }
    for (std::int64_t h = 0; h < static_cast<std::int64_t>(ct.corner.size()) && !has_nld; ++h) {
      if (ct.twin[static_cast<std::size_t>(h)] < 0 || nld_margin(ct, pts, h) > -kMargin) continue;
      const std::int64_t t = h - h % 3;
      if (try_flip(ct, pts, h)) has_nld = nld_margin(ct, pts, t + 1) > kMargin;  // the new edge d-c
    }
    if (!has_nld) continue;  // (practically never) draw a new point set

    MeshBuilder mesh;
    mesh.reserve(pts.size(), ct.corner.size() / 3);
    constexpr double kInv = 1.0 / static_cast<double>(kScale);
    for (const IP& p : pts)
      mesh.add_vertex({static_cast<double>(p.x) * kInv, static_cast<double>(p.y) * kInv, 0.0});
    for (std::size_t t = 0; t < ct.corner.size(); t += 3) {
      mesh.add_triangle(ct.corner[t], ct.corner[t + 1], ct.corner[t + 2]);
    }
    return mesh.finish();
  }
}

}  // namespace delmesh::gen
