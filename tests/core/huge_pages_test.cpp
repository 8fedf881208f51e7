// The huge-page advice (delmesh/core/growth.h) must never change what the arrays hold, on
// ranges below and above the size where it applies, aligned or not; the arena
// (core/huge_arena.h) hands out its block in order and the heap past it.

#include "delmesh/core/growth.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory_resource>
#include <numeric>
#include <vector>

#include "core/huge_arena.h"

namespace delmesh::detail {
namespace {

TEST(HugePages, ReserveKeepsContentsAndCapacity) {
  for (const std::size_t n : {std::size_t{1000}, kHugeAdviceMin / 4 + 12345, 3 * kHugeAdviceMin}) {
    std::vector<std::uint32_t> v(n / 2);
    std::iota(v.begin(), v.end(), 7u);
    reserve_huge(v, n);
    ASSERT_GE(v.capacity(), n);
    ASSERT_EQ(v.size(), n / 2);
    for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], 7u + i);
    v.resize(n, 3u);  // writes the advised part
    for (std::size_t i = n / 2; i < n; ++i) ASSERT_EQ(v[i], 3u);
  }
}

TEST(HugePages, HugeVectorHoldsNCopies) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{5}, kHugeAdviceMin}) {
    const std::vector<std::uint64_t> v = huge_vector<std::uint64_t>(n, 0x0123456789abcdefULL);
    ASSERT_EQ(v.size(), n);
    for (const std::uint64_t x : v) ASSERT_EQ(x, 0x0123456789abcdefULL);
  }
}

TEST(HugePages, AdviceOnOddRangesIsHarmless) {
  std::vector<char> buf(3 * kHugeAdviceMin, 'x');
  advise_huge_pages(nullptr, kHugeAdviceMin);
  advise_huge_pages(buf.data() + 1, buf.size() - 3);  // unaligned both ends
  advise_huge_pages(buf.data(), 0);
  for (const char c : buf) ASSERT_EQ(c, 'x');
}

TEST(HugeArena, ArraysThatFitShareTheBlockInOrder) {
  // Three arrays of 1.2 MiB in all, as the preserving runner's are: the
  // block is 2 MiB aligned, and each array starts where the last one's
  // footprint ends.
  const std::size_t n32 = 150000, n64 = 80000;
  HugeArena arena;
  arena.reserve(HugeArena::footprint(n32 * 4) + HugeArena::footprint(n64 * 8) +
                HugeArena::footprint(7));
  std::pmr::vector<std::uint32_t> a(&arena);
  std::pmr::vector<double> b(&arena);
  std::pmr::vector<std::uint8_t> c(&arena);
  a.reserve(n32);
  b.reserve(n64);
  c.reserve(7);
  const auto* pa = reinterpret_cast<const char*>(a.data());
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pa) % (std::uintptr_t{2} << 20), 0u);
  EXPECT_EQ(reinterpret_cast<const char*>(b.data()), pa + HugeArena::footprint(n32 * 4));
  EXPECT_EQ(reinterpret_cast<const char*>(c.data()),
            pa + HugeArena::footprint(n32 * 4) + HugeArena::footprint(n64 * 8));
  a.assign(n32, 0xabcdef01u);
  b.assign(n64, -0.5);
  c.assign(7, std::uint8_t{9});
  for (const std::uint32_t x : a) ASSERT_EQ(x, 0xabcdef01u);
  for (const double x : b) ASSERT_EQ(x, -0.5);
  for (const std::uint8_t x : c) ASSERT_EQ(x, 9);
}

TEST(HugeArena, BlocksFromOneMebibyteOnAreWholeHugePages) {
  // Asked for 1.2 MiB, the block is 2 MiB: a second array of 0.75 MiB still
  // comes from it, right after the first.
  const std::size_t first = 1200 * 1024, second = 768 * 1024;
  ASSERT_GT(first + second, HugeArena::footprint(first));
  ASSERT_LE(first + second, kHugePage);
  HugeArena arena;
  arena.reserve(HugeArena::footprint(first));
  std::pmr::vector<char> a(&arena), b(&arena);
  a.reserve(first);
  b.reserve(second);
  EXPECT_EQ(b.data(), a.data() + HugeArena::footprint(first));
  // Past the whole page, the heap.
  std::pmr::vector<char> c(&arena);
  c.reserve(kHugePage - HugeArena::footprint(first) - HugeArena::footprint(second) + 64);
  EXPECT_TRUE(c.data() < a.data() || c.data() >= a.data() + kHugePage);
}

TEST(HugeArena, GrowthPastTheBlockGoesToTheHeapAndKeepsContents) {
  HugeArena arena;
  arena.reserve(HugeArena::footprint(1000 * 4));
  std::pmr::vector<std::uint32_t> v(&arena);
  v.reserve(1000);
  const std::uint32_t* first = v.data();
  for (std::uint32_t i = 0; i < 1000; ++i) v.push_back(3 * i);
  EXPECT_EQ(v.data(), first);  // still the block
  for (std::uint32_t i = 1000; i < 300000; ++i) grow_to(v, i + 1, 3 * i);
  EXPECT_NE(v.data(), first);
  for (std::uint32_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], 3 * i);
  // A second array finds the block used up; an over-aligned request too.
  std::pmr::vector<std::uint64_t> w(500, 11u, &arena);
  for (const std::uint64_t x : w) ASSERT_EQ(x, 11u);
  void* p = arena.allocate(256, 256);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 256, 0u);
  arena.deallocate(p, 256, 256);
}

TEST(HugeArena, EmptyArenaUsesTheHeap) {
  HugeArena arena;
  arena.reserve(0);
  std::pmr::vector<int> v(1000, 5, &arena);
  for (const int x : v) ASSERT_EQ(x, 5);
}

}  // namespace
}  // namespace delmesh::detail
