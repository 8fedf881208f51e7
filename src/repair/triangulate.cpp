// Polygons to triangles (repair): ear clipping on the coordinate plane
// nearest the polygon's best-fit plane (the Newell normal's dominant axis
// dropped, so the projected coordinates are the input's own and the
// orientation tests are exact). A simple polygon gets a triangulation with no
// overlap, hence no fold; a self-overlapping one still gets n - 2 triangles.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "delmesh/geometry/predicates.h"
#include "repair/soup.h"

namespace delmesh::repair_detail {

std::vector<std::array<std::uint32_t, 3>> ear_clip(std::span<const Vec3> loop) {
  const std::size_t n = loop.size();
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) normal += loop[i].cross(loop[(i + 1) % n]);
  int axis = 2;
  if (std::abs(normal.x()) >= std::abs(normal.y()) && std::abs(normal.x()) >= std::abs(normal.z())) {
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
  std::vector<std::uint32_t> left(n);
  for (std::uint32_t i = 0; i < n; ++i) left[i] = i;
  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(n - 2);
  auto is_ear = [&](std::size_t k) {
    const std::size_t m = left.size();
    const std::uint32_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
    if (turn(a, b, c) <= 0) return false;
    for (const std::uint32_t p : left) {
      if (p == a || p == b || p == c) continue;
      // A corner on or inside the candidate would be cut off.
      if (turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0) return false;
    }
    return true;
  };
  std::size_t k = 0;
  while (left.size() > 3) {
    const std::size_t m = left.size();
    std::size_t found = m;
    for (std::size_t step = 0; step < m; ++step) {
      if (is_ear((k + step) % m)) {
        found = (k + step) % m;
        break;
      }
    }
    // No ear (a degenerate or self-overlapping polygon): clip a corner that
    // does not turn the wrong way if there is one, else any.
    if (found == m) {
      found = 0;
      for (std::size_t j = 0; j < m; ++j)
        if (turn(left[(j + m - 1) % m], left[j], left[(j + 1) % m]) >= 0) {
          found = j;
          break;
        }
    }
    out.push_back({left[(found + m - 1) % m], left[found], left[(found + 1) % m]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(found));
    k = found % left.size();
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace delmesh::repair_detail
