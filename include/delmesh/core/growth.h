#pragma once
/// \file
/// Growth policy for the per-element arrays that refinement appends to, and
/// transparent huge pages for the large arrays (docs/design.md, "Page
/// faults").

#include <algorithm>
#include <cstddef>
#include <vector>

namespace delmesh::detail {

/// The size of a transparent huge page on x86-64 Linux (2 MiB).
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

/// Ranges shorter than this are left alone: a huge page that is touched is
/// resident whole, so on a small mesh the unused room at the end of an array
/// would count towards the peak memory, and a fault per 4 KiB page costs
/// little there.
inline constexpr std::size_t kHugeAdviceMin = 2 * kHugePage;

/// Asks the kernel to back the whole 2 MiB pages inside `[p, p + bytes)` with
/// transparent huge pages when they are first touched (Linux `madvise` with
/// `MADV_HUGEPAGE`; a no-op elsewhere, on failure, and below
/// kHugeAdviceMin). Call it before the memory is written: pages already
/// touched stay as they are.
void advise_huge_pages(const void* p, std::size_t bytes) noexcept;

/// `v.reserve(n)`, then advise_huge_pages on the storage. For an array that
/// is about to be filled.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// A vector of `n` copies of `value`, its storage advised as by reserve_huge.
template <class T>
std::vector<T> huge_vector(std::size_t n, const T& value = T{}) {
  std::vector<T> v;
  reserve_huge(v, n);
  v.assign(n, value);
  return v;
}

/// A copy of `v` in fresh storage of at least `capacity` elements, advised as
/// by reserve_huge.
template <class T>
std::vector<T> huge_copy(const std::vector<T>& v, std::size_t capacity = 0) {
  std::vector<T> copy;
  reserve_huge(copy, std::max(capacity, v.size()));
  copy.assign(v.begin(), v.end());
  return copy;
}

/// Makes room for `extra` more elements of `v`. Grows the capacity by 1/8
/// instead of std::vector's doubling: a refinement usually adds a few percent
/// of the mesh, and doubling every mesh array on the first split would add
/// most of the mesh's size to the peak memory.
/// Amortized cost stays O(1) per element (at most 8 copies per element).
template <class T, class A>
void reserve_more(std::vector<T, A>& v, std::size_t extra = 1) {
  const std::size_t need = v.size() + extra;
  if (need <= v.capacity()) return;
  v.reserve(std::max(need, v.capacity() + v.capacity() / 8 + 256));
}

/// resize() with the same growth policy.
template <class T, class A>
void grow_to(std::vector<T, A>& v, std::size_t n, const T& value) {
  if (n <= v.size()) return;
  reserve_more(v, n - v.size());
  v.resize(n, value);
}

}  // namespace delmesh::detail
