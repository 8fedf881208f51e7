#pragma once
// Internal: the priority queue of the swap phase (Section 4.2.1: the largest
// excess first). A scan hands over all its NLD edges at once, and on
// swap-heavy meshes nearly every swap pops one of those: popping them from a
// binary heap cost a cache miss per level (a third of the swap phase on a
// torus-knot mesh). So a bulk fill is sorted once into a run, later pushes go
// to a heap, and a pop takes the larger of the two fronts.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "delmesh/core/assert.h"
#include "delmesh/core/growth.h"
#include "queue_entry.h"

namespace delmesh::detail {

class SwapQueue {
public:
  [[nodiscard]] bool empty() const { return head_ == run_.size() && heap_.empty(); }
  [[nodiscard]] std::size_t size() const { return run_.size() - head_ + heap_.size(); }
  SwapQueue() = default;
  SwapQueue(const SwapQueue&) = delete;  // run_ may point into own_
  SwapQueue& operator=(const SwapQueue&) = delete;

  void push(const QueueEntry& e) {
    if (heap_.size() == heap_.capacity()) grow_heap();
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end());
  }

  /// Adds many entries at once: the largest key first, equal keys in the
  /// order given (a scan's: by increasing edge index). The run must be used
  /// up (it is whenever a scan fills the queue, since scans run on an empty
  /// queue); otherwise the entries are pushed one by one.
  void bulk(std::vector<QueueEntry>&& entries) {
    if (head_ != run_.size()) {
      for (const QueueEntry& e : entries) push(e);
      return;
    }
    sort_run(entries);
    own_ = std::move(entries);
    run_ = own_;
    head_ = 0;
  }

  /// Like bulk, for entries already sorted by sort_run that stay where they
  /// are (they must outlive the queue's use of them). Precondition: the run
  /// is used up.
  void bulk_sorted(std::span<const QueueEntry> sorted) {
    DELMESH_ASSERT(head_ == run_.size());
    own_ = {};
    run_ = sorted;
    head_ = 0;
  }

  /// The run's entry k places behind its front (to prefetch for), or nullptr
  /// past its end.
  [[nodiscard]] const QueueEntry* run_ahead(std::size_t k) const {
    return head_ + k < run_.size() ? &run_[head_ + k] : nullptr;
  }

  /// Precondition: !empty(). On equal keys the run's entry comes first.
  QueueEntry pop() {
    if (head_ != run_.size() && (heap_.empty() || !(run_[head_].key < heap_.front().key)))
      return run_[head_++];
    std::pop_heap(heap_.begin(), heap_.end());
    const QueueEntry top = heap_.back();
    heap_.pop_back();
    return top;
  }

  /// Sorts by decreasing key; equal keys (-0 equals +0) keep their order.
  /// A radix sort on the keys' bits (docs/design.md, "Speed"): three passes on
  /// the top 33 bits (sign, exponent, 21 bits of mantissa), stable, then each
  /// run of entries whose top bits agree, still in the order given, sorted
  /// stably by the whole key. Such runs are rare and short unless keys tie,
  /// and the result is that of a stable sort on the whole key.
  static void sort_run(std::vector<QueueEntry>& v) {
    if (v.size() < 256) {
      sort_run(std::span<QueueEntry>(v), {});
      return;
    }
    std::vector<QueueEntry> tmp = huge_vector<QueueEntry>(v.size());
    sort_run(std::span<QueueEntry>(v), std::span<QueueEntry>(tmp));
  }

  /// The same in place, with `tmp` (as long as `v`; unused below 256
  /// entries) as the scatter buffer.
  static void sort_run(std::span<QueueEntry> v, std::span<QueueEntry> tmp) {
    // Larger key, smaller image: a negative double's bits grow with its
    // magnitude, so they stay; a positive one's are flipped below the sign
    // (NaN cannot occur: excess_key is finite).
    auto image = [](double key) {
      const std::uint64_t b = std::bit_cast<std::uint64_t>(key + 0.0);  // -0 -> +0
      return (b >> 63) ? b : (~b & ~(std::uint64_t{1} << 63));
    };
    auto by_image = [&](const QueueEntry& a, const QueueEntry& b) {
      return image(a.key) < image(b.key);
    };
    if (v.size() < 256) {
      std::stable_sort(v.begin(), v.end(), by_image);
      return;
    }
    constexpr int kBits = 11, kPasses = 3, kLow = 64 - kBits * kPasses;
    constexpr std::size_t kBuckets = std::size_t{1} << kBits;
    auto digit = [&](const QueueEntry& e, int p) {
      return (image(e.key) >> (kLow + p * kBits)) & (kBuckets - 1);
    };
    DELMESH_ASSERT(tmp.size() >= v.size());
    std::vector<std::uint32_t> count(kPasses * kBuckets, 0);
    for (const QueueEntry& e : v)
      for (int p = 0; p < kPasses; ++p) ++count[p * kBuckets + digit(e, p)];
    QueueEntry* from = v.data();
    QueueEntry* to = tmp.data();
    for (int p = 0; p < kPasses; ++p) {
      std::uint32_t* c = count.data() + p * kBuckets;
      if (*std::max_element(c, c + kBuckets) == v.size()) continue;  // one digit for all
      std::uint32_t sum = 0;
      for (std::size_t i = 0; i < kBuckets; ++i) sum += std::exchange(c[i], sum);
      for (std::size_t i = 0; i < v.size(); ++i) to[c[digit(from[i], p)]++] = from[i];
      std::swap(from, to);
    }
    if (from != v.data()) std::copy(from, from + v.size(), v.data());
    for (std::size_t i = 0; i < v.size();) {
      const std::uint64_t top = image(v[i].key) >> kLow;
      std::size_t j = i + 1;
      while (j < v.size() && image(v[j].key) >> kLow == top) ++j;
      if (j - i > 16) {
        std::stable_sort(v.begin() + i, v.begin() + j, by_image);
      } else {  // insertion sort, stable: most such runs are pairs
        for (std::size_t k = i + 1; k < j; ++k)
          for (std::size_t l = k; l > i && by_image(v[l], v[l - 1]); --l) std::swap(v[l], v[l - 1]);
      }
      i = j;
    }
  }

private:
  // Doubles the heap's storage, advised for huge pages once it is large (the
  // heap of planar-random-1M grows to 2.2 M entries, 36 MB).
  void grow_heap() {
    heap_ = huge_copy(heap_, std::max<std::size_t>(1024, 2 * heap_.capacity()));
  }

  std::vector<QueueEntry> own_;      // the run's storage, unless bulk_sorted's
  std::span<const QueueEntry> run_;  // sorted, largest first; run_[head_] is next
  std::size_t head_ = 0;
  std::vector<QueueEntry> heap_;  // a max-heap (std::push_heap, std::pop_heap)
};

}  // namespace delmesh::detail
