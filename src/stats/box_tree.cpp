#include "box_tree.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>

#include "delmesh/core/growth.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

namespace delmesh::detail {

namespace {

float rounded_down(double x) {
  const auto f = static_cast<float>(x);
  return double{f} > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

float rounded_up(double x) {
  const auto f = static_cast<float>(x);
  return double{f} < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

FloatBox merge(const FloatBox& a, const FloatBox& b) {
  FloatBox m;
  for (int k = 0; k < 3; ++k) {
    m.lo[k] = std::min(a.lo[k], b.lo[k]);
    m.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
  return m;
}

FloatBox empty_box() {
  FloatBox b;
  b.lo.fill(std::numeric_limits<float>::infinity());
  b.hi.fill(-std::numeric_limits<float>::infinity());
  return b;
}

}  // namespace

FloatBox::FloatBox(const Box& b) {
  for (int k = 0; k < 3; ++k) {
    lo[k] = rounded_down(b.lo[k]);
    hi[k] = rounded_up(b.hi[k]);
  }
}

namespace {

// Floats are enough to order the items (SurfaceDistance scales coordinates
// beyond 2^-64 and 2^64), and half the size of doubles. The box rides along
// to the leaf order, where the searches read it.
struct Sorted {
  std::array<float, 3> centre;
  std::uint32_t id;
  FloatBox box;
};

// Items [first, last) under heap node `node` of a tree with `leaves`
// leaves; the children's halves are fixed by the heap layout. Splits at the
// middle along the longest extent of the items' centres, as CGAL's AABB
// tree does, so that boxes stay tight (the centres are kept beside the
// ids: a split reads them in order, not through the ids).
void split(std::span<Sorted> items, std::size_t leaves, std::size_t node, std::size_t first,
           std::size_t last, const std::atomic<bool>* stop) {
  if (node >= leaves || last - first <= BoxTree::kLeaf) return;
  if (stop && stop->load(std::memory_order_relaxed)) return;
  const std::size_t under = leaves >> (std::bit_width(node) - 1);
  const std::size_t begin_leaf = (node << (std::bit_width(leaves) - std::bit_width(node))) - leaves;
  const std::size_t mid = std::min(last, (begin_leaf + under / 2) * BoxTree::kLeaf);
  if (mid > first && mid < last) {
    // The extent of about a thousand of the centres (all of a small node)
    // picks the axis as well as all of them would.
    const std::size_t stride = std::max<std::size_t>(1, (last - first) / 1024);
    Box c;
    for (std::size_t i = first; i < last; i += stride) {
      for (int k = 0; k < 3; ++k) {
        c.lo[k] = std::min(c.lo[k], double{items[i].centre[k]});
        c.hi[k] = std::max(c.hi[k], double{items[i].centre[k]});
      }
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (c.hi[k] - c.lo[k] > c.hi[axis] - c.lo[axis]) axis = k;
    std::nth_element(items.begin() + first, items.begin() + mid, items.begin() + last,
                     [axis](const Sorted& a, const Sorted& b) {
                       return a.centre[axis] < b.centre[axis] ||
                              (a.centre[axis] == b.centre[axis] && a.id < b.id);
                     });
  }
  const std::size_t cut = std::max(first, mid);
  const auto left = [&] { split(items, leaves, 2 * node, first, cut, stop); };
  const auto right = [&] { split(items, leaves, 2 * node + 1, cut, last, stop); };
  if (last - first > 20000) {
    tbb::parallel_invoke(left, right);
  } else {
    left();
    right();
  }
}

}  // namespace

BoxTree::BoxTree(std::size_t n, const std::function<Box(std::uint32_t)>& box,
                 const std::atomic<bool>* stop) {
  if (n == 0) return;
  leaves_ = std::bit_ceil((n + kLeaf - 1) / kLeaf);
  {
    std::vector<Sorted> items = huge_vector<Sorted>(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const Box b = box(static_cast<std::uint32_t>(i));
        Sorted& item = items[i];
        // Halves keep the sum finite near the largest doubles.
        for (int k = 0; k < 3; ++k) item.centre[k] = static_cast<float>(b.lo[k] / 2 + b.hi[k] / 2);
        item.id = static_cast<std::uint32_t>(i);
        item.box = FloatBox(b);
      }
    });
    split(items, leaves_, 1, 0, n, stop);
    if (stop && stop->load()) {  // perhaps half split: not a tree
      leaves_ = 0;
      return;
    }
    items_ = huge_vector<BoxTree::Item>(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) items_[i] = {items[i].box, items[i].id};
    });
  }
  nodes_ = huge_vector<FloatBox>(2 * leaves_, empty_box());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves_, 1024), [&](const auto& r) {
    for (std::size_t leaf = r.begin(); leaf != r.end(); ++leaf) {
      FloatBox b = empty_box();
      for (std::size_t i = leaf * kLeaf; i < std::min(n, (leaf + 1) * kLeaf); ++i)
        b = merge(b, items_[i].box);
      nodes_[leaves_ + leaf] = b;
    }
  });
  for (std::size_t level = leaves_ / 2; level >= 1; level /= 2) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(level, 2 * level, 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        nodes_[i] = merge(nodes_[2 * i], nodes_[2 * i + 1]);
    });
  }
}

}  // namespace delmesh::detail
