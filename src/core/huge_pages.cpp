#include "delmesh/core/growth.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace delmesh::detail {

void advise_huge_pages(const void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (p == nullptr || bytes < kHugeAdviceMin) return;
  // Only whole huge pages can be huge: advising the rest would just split
  // the mapping into more pieces.
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (first + bytes) & ~(kHuge - 1);
  // A failure (no THP support, EINVAL on an old kernel) changes nothing.
  if (begin < end) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace delmesh::detail
