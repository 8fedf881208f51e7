#pragma once
// A bounding-box tree for nearest searches over many items (the triangles
// of SurfaceDistance): a complete binary tree in heap order over leaves of
// kLeaf items, split at the middle along the longest extent of the items'
// centres as CGAL's AABB tree is, but with halves built in parallel, the
// node boxes in one array and the items as 4-byte ids. CGAL's build took
// 0.46 s, sequential, for 10^6 triangles, more than make on them
// (docs/design.md, "The report page").

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace delmesh::detail {

struct Box {
  std::array<double, 3> lo{std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
  std::array<double, 3> hi{-std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
};

class BoxTree {
 public:
  static constexpr std::size_t kLeaf = 4;

  BoxTree() = default;
  /// Over items 0 to n - 1, `box(item)` giving each one's box (called twice
  /// per item, from several threads); runs on the caller's TBB arena.
  BoxTree(std::size_t n, const std::function<Box(std::uint32_t)>& box);

  /// Squared distance from q to b (0 inside; +inf for an empty box).
  [[nodiscard]] static double squared_distance(const std::array<double, 3>& q, const Box& b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
      const double below = b.lo[k] - q[k], above = q[k] - b.hi[k];
      const double e = below > 0 ? below : (above > 0 ? above : 0.0);
      d += e * e;
    }
    return d;
  }

  // Between boxes at the same distance (both holding q, as on a flat mesh
  // of slivers), the one whose centre is nearer goes first.
  [[nodiscard]] double tie(const std::array<double, 3>& q, std::size_t node) const {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = nodes_[node].lo[k] / 2 + nodes_[node].hi[k] / 2 - q[k];
      d += e * e;
    }
    return d;
  }

  /// Visits every item whose box is closer to q than `bound` (a squared
  /// distance), with the other items of their leaves, each once, nearer
  /// boxes first; `visit(item)` returns the new bound, which may only
  /// shrink. Ends at once when the bound reaches 0.
  template <class Visit>
  void nearest(const std::array<double, 3>& q, double bound, Visit&& visit) const {
    if (leaves_ == 0 || !(bound > 0)) return;
    struct Pending {
      std::size_t node;
      double d;
    };
    std::array<Pending, 64> stack;  // one deferred sibling per level
    std::size_t top = 0;
    std::size_t node = 1;
    if (!(squared_distance(q, nodes_[1]) < bound)) return;
    for (;;) {
      if (node >= leaves_) {
        const std::size_t first = (node - leaves_) * kLeaf;
        const std::size_t last = std::min(first + kLeaf, order_.size());
        for (std::size_t i = first; i < last && bound > 0; ++i) bound = visit(order_[i]);
        if (!(bound > 0)) return;
      } else {
        std::size_t a = 2 * node, b = a + 1;
        double da = squared_distance(q, nodes_[a]), db = squared_distance(q, nodes_[b]);
        if (db < da || (db == da && tie(q, b) < tie(q, a))) {
          std::swap(a, b);
          std::swap(da, db);
        }
        if (da < bound) {
          if (db < bound) stack[top++] = {b, db};
          node = a;
          continue;
        }
      }
      for (;;) {  // the next deferred box still closer than the bound
        if (top == 0) return;
        const Pending p = stack[--top];
        if (p.d < bound) {
          node = p.node;
          break;
        }
      }
    }
  }

 private:
  std::vector<std::uint32_t> order_;  // the items along the curve
  std::vector<Box> nodes_;            // heap order: 1 the root, leaves at [leaves_, 2 leaves_)
  std::size_t leaves_ = 0;            // a power of two
};

}  // namespace delmesh::detail
