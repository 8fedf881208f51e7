// The huge-page advice (delmesh/core/growth.h) must never change what the arrays hold, on
// ranges below and above the size where it applies, aligned or not.

#include "delmesh/core/growth.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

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

}  // namespace
}  // namespace delmesh::detail
