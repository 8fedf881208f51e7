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
#include <atomic>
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

/// A box in single precision, rounded outward from a Box: it holds the
/// double box, so a distance to it is never above the distance to that.
struct FloatBox {
  std::array<float, 3> lo, hi;
  FloatBox() = default;
  explicit FloatBox(const Box& b);
};

class BoxTree {
 public:
  static constexpr std::size_t kLeaf = 4;

  BoxTree() = default;
  /// Over items 0 to n - 1, `box(item)` giving each one's box (called once
  /// per item, from several threads); runs on the caller's TBB arena. Once
  /// `*stop` is true (set from another thread) the build gives up: the tree
  /// is then empty.
  BoxTree(std::size_t n, const std::function<Box(std::uint32_t)>& box,
          const std::atomic<bool>* stop = nullptr);

  [[nodiscard]] bool empty() const { return leaves_ == 0; }

  /// Visits every item whose box meets `b` (closed boxes), each once.
  template <class Visit>
  void overlapping(const Box& b, Visit&& visit) const {
    if (leaves_ == 0) return;
    const auto meets = [&b](const FloatBox& c) {
      return double{c.lo[0]} <= b.hi[0] && b.lo[0] <= double{c.hi[0]} &&
             double{c.lo[1]} <= b.hi[1] && b.lo[1] <= double{c.hi[1]} &&
             double{c.lo[2]} <= b.hi[2] && b.lo[2] <= double{c.hi[2]};
    };
    std::array<std::size_t, 64> stack;
    std::size_t top = 0;
    if (meets(nodes_[1])) stack[top++] = 1;
    while (top > 0) {
      const std::size_t node = stack[--top];
      if (node >= leaves_) {
        const std::size_t first = (node - leaves_) * kLeaf;
        const std::size_t last = std::min(first + kLeaf, items_.size());
        for (std::size_t i = first; i < last; ++i)
          if (meets(items_[i].box)) visit(items_[i].id);
      } else {
        for (const std::size_t child : {2 * node + 1, 2 * node})
          if (meets(nodes_[child])) stack[top++] = child;
      }
    }
  }

  /// Squared distance from q to b (0 inside; +inf for an empty box).
  template <class B>
  [[nodiscard]] static double squared_distance(const std::array<double, 3>& q, const B& b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
      // At most one of the two is positive (both +inf for an empty box);
      // maxima rather than branches, which mispredict here.
      const double below = double{b.lo[k]} - q[k], above = q[k] - double{b.hi[k]};
      const double e = std::max(std::max(below, above), 0.0);
      d += e * e;
    }
    return d;
  }

  // Between boxes at the same distance (both holding q, as on a flat mesh
  // of slivers), the one whose centre is nearer goes first.
  [[nodiscard]] double tie(const std::array<double, 3>& q, std::size_t node) const {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = double{nodes_[node].lo[k]} / 2 + double{nodes_[node].hi[k]} / 2 - q[k];
      d += e * e;
    }
    return d;
  }

  /// Visits every item whose box is closer to q than `bound` (a squared
  /// distance), each once, nearer boxes first (and perhaps an item a little
  /// farther: the boxes are kept in single precision, rounded outward);
  /// `visit(item)` returns the new bound, which may only shrink. Ends at
  /// once when the bound reaches 0.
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
        const std::size_t last = std::min(first + kLeaf, items_.size());
        for (std::size_t i = first; i < last && bound > 0; ++i)
          if (squared_distance(q, items_[i].box) < bound) bound = visit(items_[i].id);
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
  struct Item {
    FloatBox box;
    std::uint32_t id;
  };
  std::vector<Item> items_;      // in leaf order, with their boxes (read in order)
  std::vector<FloatBox> nodes_;  // heap order: 1 the root, leaves at [leaves_, 2 leaves_)
  std::size_t leaves_ = 0;       // a power of two
};

}  // namespace delmesh::detail
