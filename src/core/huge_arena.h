#pragma once
// One block for several per-element arrays that are filled as soon as they
// are made, so that whole 2 MiB pages of it can be transparent huge pages
// (docs/design.md, "Page faults"): arrays under kHugeAdviceMin each, but
// larger together.

#include <cstddef>
#include <memory_resource>

namespace delmesh::detail {

/// Hands out the block's bytes in order; a request that does not fit (an
/// array outgrowing its first capacity) goes to the heap, and only such
/// blocks are freed before the arena is.
class HugeArena final : public std::pmr::memory_resource {
 public:
  HugeArena() = default;
  HugeArena(const HugeArena&) = delete;
  HugeArena& operator=(const HugeArena&) = delete;
  ~HugeArena() override;

  /// Room for `bytes` (allocations are rounded to kAlign each), aligned to
  /// 2 MiB, its whole huge pages advised; from half a huge page on, rounded
  /// up to whole huge pages. Call once, before any allocation.
  void reserve(std::size_t bytes);
  /// What an allocation of `bytes` takes from the block.
  static constexpr std::size_t footprint(std::size_t bytes) {
    return (bytes + kAlign - 1) / kAlign * kAlign;
  }

 private:
  static constexpr std::size_t kAlign = 64;
  void* do_allocate(std::size_t bytes, std::size_t alignment) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override;
  [[nodiscard]] bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override {
    return this == &other;
  }
  [[nodiscard]] bool owns(const void* p) const noexcept;

  std::byte* block_ = nullptr;
  std::size_t size_ = 0, used_ = 0;
};

}  // namespace delmesh::detail
