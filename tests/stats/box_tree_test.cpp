#include "stats/box_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace delmesh::detail {
namespace {

// Boxes of three kinds: small cubes in a cluster, long thin slivers that
// overlap many others, and points (empty extent); some repeated.
std::vector<Box> adversary_boxes(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < n; ++i) {
    Box b;
    const std::array<double, 3> c = {u(rng), u(rng) * 0.01, u(rng)};
    std::array<double, 3> half = {0.01, 0.01, 0.01};
    if (i % 3 == 1) half = {0.9, 1e-6, 1e-6};
    if (i % 3 == 2) half = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = c[k] - half[k];
      b.hi[k] = c[k] + half[k];
    }
    boxes.push_back(b);
    if (i % 17 == 0) boxes.push_back(b);
  }
  return boxes;
}

// With a bound that never shrinks, every box closer than it is visited,
// each item at most once (the others visited are in the same leaves); with
// a shrinking bound, the nearest box is found (the bound ends at the
// brute-force minimum).
TEST(BoxTree, VisitsEveryBoxCloserThanTheBoundOnce) {
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{5}, std::size_t{1000}, std::size_t{30001}}) {
    SCOPED_TRACE(n);
    const std::vector<Box> boxes = adversary_boxes(n, 11);
    const BoxTree tree(boxes.size(), [&](std::uint32_t i) { return boxes[i]; });
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (int query = 0; query < 200; ++query) {
      const std::array<double, 3> q = {u(rng), u(rng) * 0.02, u(rng)};
      const double bound = query % 2 == 0 ? 1e-4 : 0.05;
      std::multiset<std::uint32_t> visited;
      tree.nearest(q, bound, [&](std::uint32_t item) {
        visited.insert(item);
        return bound;
      });
      std::multiset<std::uint32_t> closer;
      double nearest = std::numeric_limits<double>::infinity();
      for (std::uint32_t i = 0; i < boxes.size(); ++i) {
        const double d = BoxTree::squared_distance(q, boxes[i]);
        if (d < bound) closer.insert(i);
        nearest = std::min(nearest, d);
      }
      EXPECT_TRUE(std::includes(visited.begin(), visited.end(), closer.begin(), closer.end()))
          << query;
      for (const std::uint32_t item : visited) EXPECT_EQ(visited.count(item), 1u) << item;
      double found = std::numeric_limits<double>::infinity();
      tree.nearest(q, found, [&](std::uint32_t item) {
        found = std::min(found, BoxTree::squared_distance(q, boxes[item]));
        return found;
      });
      EXPECT_EQ(found, nearest) << query;
    }
  }
}

// A bound of 0 visits nothing, and the search ends as soon as a visit
// brings the bound to 0.
TEST(BoxTree, StopsAtZero) {
  const std::vector<Box> boxes = adversary_boxes(2000, 3);
  const BoxTree tree(boxes.size(), [&](std::uint32_t i) { return boxes[i]; });
  int visits = 0;
  tree.nearest({0, 0, 0}, 0.0, [&](std::uint32_t) { return ++visits, 1.0; });
  EXPECT_EQ(visits, 0);
  tree.nearest({0, 0, 0}, std::numeric_limits<double>::infinity(),
               [&](std::uint32_t) { return ++visits, 0.0; });
  EXPECT_EQ(visits, 1);
  const BoxTree empty(0, [](std::uint32_t) { return Box{}; });
  empty.nearest({0, 0, 0}, 1.0, [&](std::uint32_t) { return ++visits, 0.0; });
  EXPECT_EQ(visits, 1);
}

// Outward rounding: the float box holds the double box, for values across
// the whole double range (subnormals, +-0, beyond the floats' range,
// infinities of an empty box).
TEST(FloatBoxAdversarial, HoldsItsDoubleBox) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> exponent(-1074, 1023);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::vector<double> xs = {0.0,
                            -0.0,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            double{std::numeric_limits<float>::max()},
                            std::nextafter(double{std::numeric_limits<float>::max()}, 1e300),
                            -std::nextafter(double{std::numeric_limits<float>::max()}, 1e300),
                            double{std::numeric_limits<float>::denorm_min()} / 2,
                            -double{std::numeric_limits<float>::denorm_min()} / 2,
                            double{std::numeric_limits<float>::denorm_min()} * 1.5,
                            std::ldexp(1.0, -150),
                            std::ldexp(1.0, -149) * 0.75};
  for (int i = 0; i < 100000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng));
    xs.push_back(i % 2 ? x : -x);
  }
  for (const double x : xs) {
    Box b;
    b.lo = {x, x, x};
    b.hi = {x, x, x};
    const FloatBox f(b);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(double{f.lo[k]}, x) << x;
      EXPECT_GE(double{f.hi[k]}, x) << x;
    }
  }
  const FloatBox empty{Box{}};
  EXPECT_EQ(BoxTree::squared_distance({0.0, 0.0, 0.0}, empty),
            std::numeric_limits<double>::infinity());
}

// overlapping() against brute force, for boxes at scales beyond the floats'.
TEST(BoxTreeAdversarial, OverlappingFindsEveryMeetingBoxOnce) {
  for (const int e : {-1070, -140, 0, 100, 200, 1000}) {
    SCOPED_TRACE(e);
    std::mt19937_64 rng(static_cast<std::uint64_t>(e + 2000));
    std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 0.05);
    std::vector<Box> boxes(3000);
    for (Box& b : boxes)
      for (int k = 0; k < 3; ++k) {
        const double c = u(rng), r = w(rng);
        b.lo[k] = std::ldexp(c - r, e);
        b.hi[k] = std::ldexp(c + r, e);
      }
    const BoxTree tree(boxes.size(), [&](std::uint32_t i) { return boxes[i]; });
    for (int q = 0; q < 200; ++q) {
      Box b;
      for (int k = 0; k < 3; ++k) {
        const double c = u(rng), r = w(rng);
        b.lo[k] = std::ldexp(c - r, e);
        b.hi[k] = std::ldexp(c + r, e);
      }
      std::multiset<std::uint32_t> found;
      tree.overlapping(b, [&](std::uint32_t i) { found.insert(i); });
      for (std::uint32_t i = 0; i < boxes.size(); ++i) {
        bool meets = true;
        for (int k = 0; k < 3; ++k)
          meets = meets && boxes[i].lo[k] <= b.hi[k] && b.lo[k] <= boxes[i].hi[k];
        if (meets) {
          EXPECT_EQ(found.count(i), 1u) << i;
        } else {
          EXPECT_LE(found.count(i), 1u) << i;
        }
      }
      // nearest(): every box closer than a bound is visited.
      const std::array<double, 3> at = {b.lo[0], b.lo[1], b.lo[2]};
      const double bound = std::ldexp(0.01, 2 * e);
      std::multiset<std::uint32_t> near;
      tree.nearest(at, bound, [&](std::uint32_t i) {
        near.insert(i);
        return bound;
      });
      for (std::uint32_t i = 0; i < boxes.size(); ++i)
        if (BoxTree::squared_distance(at, boxes[i]) < bound) {
          EXPECT_EQ(near.count(i), 1u) << i;
        }
    }
  }
}

}  // namespace
}  // namespace delmesh::detail
