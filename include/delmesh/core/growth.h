#pragma once
/// \file
/// Growth policy for the per-element arrays that refinement appends to.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace delmesh::detail {

/// Makes room for `extra` more elements of `v`. Grows the capacity by 1/8
/// instead of std::vector's doubling: a refinement usually adds a few percent
/// of the mesh, and doubling every mesh array on the first split would add
/// most of the mesh's size to the peak memory.
/// Amortized cost stays O(1) per element (at most 8 copies per element).
template <class T>
void reserve_more(std::vector<T>& v, std::size_t extra = 1) {
  const std::size_t need = v.size() + extra;
  if (need <= v.capacity()) return;
  v.reserve(std::max(need, v.capacity() + v.capacity() / 8 + 256));
}

/// resize() with the same growth policy.
template <class T>
void grow_to(std::vector<T>& v, std::size_t n, const T& value) {
  if (n <= v.size()) return;
  reserve_more(v, n - v.size());
  v.resize(n, value);
}

}  // namespace delmesh::detail
