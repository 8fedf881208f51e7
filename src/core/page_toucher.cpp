#include "page_toucher.h"

#include <cstdint>

namespace delmesh::detail {

int PageToucher::add(void* begin, void* end) {
  if (count_ == kMaxRanges || begin == nullptr || !(begin < end)) return -1;
  const auto b = reinterpret_cast<std::uintptr_t>(begin);
  auto* first = static_cast<std::byte*>(begin) + ((kPage - b % kPage) % kPage);
  auto* last = static_cast<std::byte*>(end);
  if (!(first < last)) return -1;
  Range& r = ranges_[count_];
  r.next = r.safe = first;
  r.end = last;
  r.done.store(first, std::memory_order_relaxed);
  return count_++;
}

void PageToucher::run() noexcept {
  bool any = true;
  while (any) {
    any = false;
    for (int i = 0; i < count_; ++i) {
      if (stop_.load(std::memory_order_relaxed)) return;
      Range& r = ranges_[i];
      if (!(r.next < r.end)) continue;
      // A volatile write, so that it is made: the byte is storage nobody
      // reads before the writer writes it.
      *reinterpret_cast<volatile unsigned char*>(r.next) = 0;
      ++touched_;
      const std::size_t left = static_cast<std::size_t>(r.end - r.next);
      r.next += left < kPage ? left : kPage;
      r.done.store(r.next, std::memory_order_release);
      any = true;
    }
  }
}

}  // namespace delmesh::detail
