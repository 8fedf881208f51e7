#include "core/page_toucher.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>
#include <vector>

namespace delmesh::detail {
namespace {

constexpr std::size_t kPage = PageToucher::kPage;

// Whole pages from the first boundary at or after `begin` up to `end`.
std::size_t pages_in(const std::byte* begin, const std::byte* end) {
  const auto b = reinterpret_cast<std::uintptr_t>(begin), e = reinterpret_cast<std::uintptr_t>(end);
  const std::uintptr_t first = (b + kPage - 1) / kPage * kPage;
  return first < e ? (e - first + kPage - 1) / kPage : 0;
}

TEST(PageToucher, EmptyAndTinyRangesAreNotTaken) {
  PageToucher t;
  std::vector<std::byte> v(16);
  EXPECT_EQ(t.add(nullptr, nullptr), -1);
  EXPECT_EQ(t.add(v.data(), v.data()), -1);
  EXPECT_TRUE(t.ready(-1, v.data() + 16));
}

TEST(PageToucher, ReadyOnlyBelowWhatRunHasDone) {
  std::vector<std::uint32_t> v;
  v.reserve(50000);
  v.assign(1000, 7u);
  auto* used = reinterpret_cast<std::byte*>(v.data() + v.size());
  auto* cap = reinterpret_cast<std::byte*>(v.data() + v.capacity());
  PageToucher t;
  const int r = t.add(used, cap);
  ASSERT_GE(r, 0);
  // Before run(): only the bytes that share a page with the ones in use.
  const auto u = reinterpret_cast<std::uintptr_t>(used);
  auto* boundary = used + (kPage - u % kPage) % kPage;
  EXPECT_TRUE(t.ready(r, boundary));
  EXPECT_FALSE(t.ready(r, boundary + 1));
  t.run();
  EXPECT_EQ(t.pages_touched(), pages_in(used, cap));
  EXPECT_TRUE(t.ready(r, cap));
  EXPECT_FALSE(t.ready(r, cap + 1));  // past the range: the vector would reallocate
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(v[i], 7u);  // the used bytes are left alone
}

TEST(PageToucher, WriterAppendingBehindTheToucherKeepsItsValues) {
  // Two arrays appended to while another thread touches them: every value
  // written must survive (a touch of a byte the writer owns would zero it).
  std::vector<std::uint64_t> a;
  std::vector<std::uint32_t> b;
  a.reserve(300000);
  b.reserve(200000);
  a.push_back(1);
  b.push_back(1);
  PageToucher t;
  const int ra = t.add(a.data() + a.size(), a.data() + a.capacity());
  const int rb = t.add(b.data() + b.size(), b.data() + b.capacity());
  std::thread helper([&] { t.run(); });
  bool stopped = false;
  for (std::uint64_t i = 1; i < 250000; ++i) {
    const bool ok = t.ready(ra, a.data() + a.size() + 1) && t.ready(rb, b.data() + b.size() + 1);
    if (!ok && !stopped) {  // caught up: the writer takes the rest itself
      t.stop();
      helper.join();
      stopped = true;
    }
    a.push_back(3 * i);
    if (i < 150000) b.push_back(static_cast<std::uint32_t>(5 * i));
  }
  if (!stopped) helper.join();
  for (std::size_t i = 1; i < a.size(); ++i) ASSERT_EQ(a[i], 3 * i);
  for (std::size_t i = 1; i < b.size(); ++i) ASSERT_EQ(b[i], 5 * i);
}

TEST(PageToucher, StopBeforeRunTouchesNothing) {
  std::vector<std::byte> v;
  v.reserve(10 * kPage);
  PageToucher t;
  ASSERT_GE(t.add(v.data(), v.data() + v.capacity()), 0);
  t.stop();
  t.run();
  EXPECT_EQ(t.pages_touched(), 0u);
}

}  // namespace
}  // namespace delmesh::detail
