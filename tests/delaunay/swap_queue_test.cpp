// The swap phase's queue (src/delaunay/swap_queue.h): a sorted run from bulk
// fills merged with a heap of single pushes must pop exactly what one
// priority queue over all entries would, largest key first.

#include "delaunay/swap_queue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <iterator>
#include <random>
#include <span>
#include <vector>

namespace delmesh::detail {
namespace {

TEST(SwapQueue, PopsLargestKeyFirstAcrossRunAndHeap) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small_key(0, 40);  // many equal keys
  // Below and above the size where the run is radix-sorted.
  for (const std::uint32_t n : {200u, 600u}) {
    for (int trial = 0; trial < 25; ++trial) {
      SwapQueue q;
      std::vector<QueueEntry> bulk;
      for (std::uint32_t i = 0; i < n; ++i) bulk.push_back({double(small_key(rng)), i, 1});
      std::vector<QueueEntry> live = bulk;  // entries still in the queue
      q.bulk(std::move(bulk));
      std::uint32_t next_edge = 10000;
      while (!q.empty()) {
        ASSERT_EQ(q.size(), live.size());
        const QueueEntry top = q.pop();
        // The largest key; among equal keys the run's (edges below 10000) by
        // increasing edge, before the heap's.
        const auto it =
            std::min_element(live.begin(), live.end(), [](const auto& a, const auto& b) {
              if (a.key != b.key) return a.key > b.key;
              const bool ra = a.edge < 10000, rb = b.edge < 10000;
              if (ra != rb) return ra;
              return ra && a.edge < b.edge;
            });
        ASSERT_EQ(top.key, it->key) << "n " << n << " trial " << trial;
        if (it->edge < 10000) {
          ASSERT_EQ(top.edge, it->edge) << "n " << n << " trial " << trial;
        }
        live.erase(std::find_if(live.begin(), live.end(),
                                [&](const QueueEntry& e) { return e.edge == top.edge; }));
        // Swaps re-queue neighbours with keys above and below the current one.
        if (rng() % 3 == 0 && next_edge < 10000 + n) {
          const QueueEntry e{double(small_key(rng)), next_edge++, 1};
          q.push(e);
          live.push_back(e);
        }
      }
      EXPECT_TRUE(live.empty());
    }
  }
}

TEST(SwapQueue, HeapGrowsPastItsFirstStorageAndKeepsOrder) {
  // Many more pushes than the heap's first 1024 slots, so that it regrows
  // several times while entries are popped in between.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> key(-1.0, 1.0);
  SwapQueue q;
  std::vector<double> keys;
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const double k = key(rng);
    q.push({k, i, 1});
    keys.push_back(k);
    if (i % 5 == 4) {  // pop the largest now and then
      const auto it = std::max_element(keys.begin(), keys.end());
      ASSERT_EQ(q.pop().key, *it);
      keys.erase(it);
    }
  }
  ASSERT_EQ(q.size(), keys.size());
  std::sort(keys.begin(), keys.end(), std::greater<>());
  for (const double k : keys) ASSERT_EQ(q.pop().key, k);
  EXPECT_TRUE(q.empty());
}

TEST(SwapQueue, BulkTiesInTheOrderGivenAndBeforeTheHeap) {
  SwapQueue q;
  q.bulk({{1.0, 9, 1}, {2.0, 4, 1}, {1.0, 3, 1}, {2.0, 8, 1}});
  q.push({2.0, 1, 1});
  const std::uint32_t expected[] = {4, 8, 1, 9, 3};
  for (const std::uint32_t e : expected) {
    ASSERT_FALSE(q.empty());
    EXPECT_EQ(q.pop().edge, e);
  }
  EXPECT_TRUE(q.empty());
}

TEST(SwapQueue, BulkIntoAPartlyUsedRunKeepsEveryEntry) {
  SwapQueue q;
  q.bulk({{3.0, 0, 1}, {1.0, 1, 1}});
  EXPECT_EQ(q.pop().edge, 0u);
  q.bulk({{2.0, 2, 1}, {0.5, 3, 1}});  // the run still holds edge 1
  const std::uint32_t expected[] = {2, 1, 3};
  for (const std::uint32_t e : expected) EXPECT_EQ(q.pop().edge, e);
  EXPECT_TRUE(q.empty());
}

// The radix sort against a stable comparison sort, on runs above its cutoff
// with many equal keys, both zeros, negative keys and extreme magnitudes.
TEST(SwapQueue, RunSortMatchesAStableSortByDecreasingKey) {
  std::mt19937 rng(11);
  const double specials[] = {0.0,
                             -0.0,
                             1e300,
                             -1e300,
                             1e-300,
                             -1e-300,
                             5e-324,
                             -5e-324,
                             1.0,
                             -1.0,
                             std::nextafter(1.0, 2.0),
                             std::nextafter(-1.0, -2.0)};
  for (const std::size_t n :
       {std::size_t{255}, std::size_t{256}, std::size_t{3000}, std::size_t{70000}}) {
    // Mixed keys; all equal; small integers; keys that differ only in their
    // low bits, below the ones the radix passes look at (one large run, then
    // many short ones of either sign).
    for (int kind = 0; kind < 5; ++kind) {
      std::vector<QueueEntry> v;
      for (std::uint32_t i = 0; i < n; ++i) {
        double key = 0;
        if (kind == 3) {
          key = 1.0 + double(rng() % 1000) * 0x1p-52;
        } else if (kind == 4) {
          key = std::ldexp(double(int(rng() % 2001) - 1000), -10) + double(rng() % 8) * 0x1p-40;
        }
        switch (kind >= 3 ? 100 : kind == 1 ? 99 : kind == 2 ? 1 : rng() % 4) {
          case 100:
            break;
          case 99:
            key = 0.375;
            break;  // every digit the same: each pass skipped
          case 0:
            key = specials[rng() % std::size(specials)];
            break;
          case 1:
            key = double(int(rng() % 21) - 10);
            break;  // ties
          case 2:
            key = std::ldexp(double(rng()) - 2147483648.0, int(rng() % 200) - 100);
            break;
          default:
            key = std::uniform_real_distribution<double>(-3, 3)(rng);
            break;
        }
        v.push_back({key, i, i ^ 5u});
      }
      std::vector<QueueEntry> expected = v;
      std::stable_sort(expected.begin(), expected.end(),
                       [](const QueueEntry& a, const QueueEntry& b) { return a.key > b.key; });
      // In place with a caller's buffer too (an odd number of passes ends in
      // the buffer and is copied back): the same order.
      std::vector<QueueEntry> w = v, buffer(n);
      SwapQueue::sort_run(v);
      SwapQueue::sort_run(std::span<QueueEntry>(w), std::span<QueueEntry>(buffer));
      ASSERT_EQ(v.size(), expected.size());
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(v[i].edge, expected[i].edge) << "n " << n << " position " << i;
        ASSERT_EQ(v[i].stamp, expected[i].stamp);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(v[i].key),
                  std::bit_cast<std::uint64_t>(expected[i].key));
        ASSERT_EQ(w[i].edge, expected[i].edge) << "span sort, n " << n << " position " << i;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(w[i].key),
                  std::bit_cast<std::uint64_t>(expected[i].key));
      }
    }
  }
}

// A run sorted elsewhere and handed over as a view pops like a bulk fill,
// merged with the heap's pushes.
TEST(SwapQueue, BulkSortedViewPopsLikeABulkFill) {
  std::mt19937 rng(3);
  std::vector<QueueEntry> entries, buffer(5000);
  for (std::uint32_t i = 0; i < 5000; ++i) entries.push_back({double(rng() % 300), i, 1});
  std::vector<QueueEntry> copy = entries;
  SwapQueue::sort_run(std::span<QueueEntry>(entries), std::span<QueueEntry>(buffer));
  SwapQueue viewed, filled;
  viewed.bulk_sorted(entries);
  filled.bulk(std::move(copy));
  for (std::uint32_t i = 0; i < 300; ++i) {
    const QueueEntry pushed{double(rng() % 300) + 0.5, 10000 + i, 2};
    viewed.push(pushed);
    filled.push(pushed);
  }
  ASSERT_EQ(viewed.size(), filled.size());
  while (!filled.empty()) {
    ASSERT_FALSE(viewed.empty());
    const QueueEntry a = viewed.pop(), b = filled.pop();
    ASSERT_EQ(a.edge, b.edge);
    ASSERT_EQ(a.key, b.key);
  }
  EXPECT_TRUE(viewed.empty());
}

}  // namespace
}  // namespace delmesh::detail
