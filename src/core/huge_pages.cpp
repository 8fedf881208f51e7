#include "delmesh/core/growth.h"

#include <cstdint>
#include <new>

#include "delmesh/core/assert.h"
#include "huge_arena.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace delmesh::detail {

namespace {

void advise_whole_huge_pages(const void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (p == nullptr) return;
  // Only whole huge pages can be huge: advising the rest would just split
  // the mapping into more pieces.
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (first + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (first + bytes) & ~(kHugePage - 1);
  // A failure (no THP support, EINVAL on an old kernel) changes nothing.
  if (begin < end) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace

void advise_huge_pages(const void* p, std::size_t bytes) noexcept {
  if (bytes >= kHugeAdviceMin) advise_whole_huge_pages(p, bytes);
}

HugeArena::~HugeArena() {
  if (block_ != nullptr) ::operator delete (block_, std::align_val_t{kHugePage});
}

void HugeArena::reserve(std::size_t bytes) {
  DELMESH_ASSERT(block_ == nullptr);
  if (bytes == 0) return;
  // Above half a huge page the block is rounded up to whole ones, so that
  // what outgrows the arrays' first sizes is in huge pages too; a huge page
  // never touched costs nothing.
  if (bytes >= kHugePage / 2) bytes = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  size_ = bytes;
  block_ = static_cast<std::byte*>(::operator new (size_, std::align_val_t{kHugePage}));
  // The arrays are filled right away, so the block's whole pages are used;
  // below one huge page nothing is advised.
  advise_whole_huge_pages(block_, size_);
}

bool HugeArena::owns(const void* p) const noexcept {
  const auto* b = static_cast<const std::byte*>(p);
  return block_ != nullptr && b >= block_ && b < block_ + size_;
}

void* HugeArena::do_allocate(std::size_t bytes, std::size_t alignment) {
  const std::size_t take = footprint(bytes);
  if (alignment <= kAlign && take <= size_ - used_) {
    void* p = block_ + used_;
    used_ += take;
    return p;
  }
  return ::operator new (bytes, std::align_val_t{alignment});
}

void HugeArena::do_deallocate(void* p, std::size_t /*bytes*/, std::size_t alignment) {
  if (!owns(p)) ::operator delete (p, std::align_val_t{alignment});
}

}  // namespace delmesh::detail
