// Welding duplicate vertices (repair step 1): bit-for-bit equal positions,
// or within a tolerance of the bounding-box diagonal. Every cluster welds
// into its lowest index, so a vertex that stays keeps its index.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "delmesh/core/errors.h"
#include "geometry/power_scale.h"
#include "repair/soup.h"

namespace delmesh::repair_detail {
namespace {

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Union by lowest index: the root of a cluster is its smallest vertex.
void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    return static_cast<std::size_t>(c[0] * 73856093 ^ c[1] * 19349663 ^ c[2] * 83492791);
  }
};

}  // namespace

std::vector<std::uint32_t> weld_vertices(const IndexedMesh& mesh, double tolerance) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  if (tolerance < 0) return parent;
  if (!std::isfinite(tolerance))
    throw InputError(fmt::format("weld tolerance {} is not a finite number", tolerance));
  std::vector<bool> used(n, false);
  for (const Triangle& t : mesh.triangles)
    for (const std::uint32_t v : t) used[v] = true;
  std::vector<std::uint32_t> verts;
  for (std::uint32_t v = 0; v < n; ++v)
    if (used[v]) verts.push_back(v);
  // Exact duplicates: equal coordinates (so -0 and +0 are one point).
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3 &p = mesh.positions[a], &q = mesh.positions[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(verts.begin(), verts.end(), less);
  for (std::size_t i = 1; i < verts.size(); ++i)
    if (mesh.positions[verts[i]] == mesh.positions[verts[i - 1]])
      unite(parent, verts[i - 1], verts[i]);
  if (tolerance > 0 && !verts.empty()) {
    // Measured on the coordinates scaled by a power of two that brings the
    // largest near 1: near the ends of the double range the diagonal
    // overflowed (1e154) or r * r underflowed (1e-300), and nothing welded.
    const int k = -detail::points_exponent(mesh.positions, verts);
    std::vector<Vec3> scaled;
    if (k != 0) {
      scaled.resize(n);
      for (const std::uint32_t v : verts) scaled[v] = detail::scaled(mesh.positions[v], k);
    }
    const std::vector<Vec3>& pos = k != 0 ? scaled : mesh.positions;
    Vec3 lo = pos[verts[0]], hi = lo;
    for (const std::uint32_t v : verts) {
      lo = lo.cwiseMin(pos[v]);
      hi = hi.cwiseMax(pos[v]);
    }
    const double r = tolerance * (hi - lo).norm();
    // Cells of side r: a pair closer than r is in neighbouring cells. A
    // radius too small for the grid (or zero) welds nothing more.
    if (r > 0 && std::isfinite(r) && (hi - lo).maxCoeff() / r < 1e15) {
      std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> grid;
      auto cell = [&](const Vec3& p) {
        const Vec3 c = ((p - lo) / r).array().floor();
        return std::array<std::int64_t, 3>{static_cast<std::int64_t>(c.x()),
                                           static_cast<std::int64_t>(c.y()),
                                           static_cast<std::int64_t>(c.z())};
      };
      std::sort(verts.begin(), verts.end());
      for (const std::uint32_t v : verts) {
        const Vec3& p = pos[v];
        const auto c = cell(p);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          for (std::int64_t dy = -1; dy <= 1; ++dy)
            for (std::int64_t dz = -1; dz <= 1; ++dz) {
              const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
              if (it == grid.end()) continue;
              for (const std::uint32_t u : it->second)
                if ((pos[u] - p).squaredNorm() <= r * r) unite(parent, u, v);
            }
        grid[c].push_back(v);
      }
    }
  }
  for (std::uint32_t v = 0; v < n; ++v) parent[v] = find(parent, v);
  return parent;
}

}  // namespace delmesh::repair_detail
