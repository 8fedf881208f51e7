#pragma once
// Internal: the priority queue of the swap phase (Section 4.2.1: the largest
// excess first). A scan hands over all its NLD edges at once, and on
// swap-heavy meshes nearly every swap pops one of those: popping them from a
// binary heap cost a cache miss per level (a third of the swap phase on a
// torus-knot mesh). So a bulk fill is sorted once into a run, later pushes go
// to a heap, and a pop takes the larger of the two fronts.

#include <algorithm>
#include <cstdint>
#include <queue>
#include <vector>

namespace delmesh::detail {

struct QueueEntry {
  double key;  ///< excess_key: orders like the angle sum minus pi
  std::uint32_t edge;
  std::uint32_t stamp;  ///< the edge's stamp when queued; stale if it changed
  bool operator<(const QueueEntry& o) const { return key < o.key; }
};

class SwapQueue {
public:
  [[nodiscard]] bool empty() const { return head_ == run_.size() && heap_.empty(); }
  [[nodiscard]] std::size_t size() const { return run_.size() - head_ + heap_.size(); }

  void push(const QueueEntry& e) { heap_.push(e); }

  /// Adds many entries at once: the largest key first, equal keys by
  /// increasing edge index. The run must be used up (it is whenever a scan
  /// fills the queue, since scans run on an empty queue); otherwise the
  /// entries are pushed one by one.
  void bulk(std::vector<QueueEntry>&& entries) {
    if (head_ != run_.size()) {
      for (const QueueEntry& e : entries) heap_.push(e);
      return;
    }
    std::sort(entries.begin(), entries.end(), [](const QueueEntry& a, const QueueEntry& b) {
      return a.key > b.key || (a.key == b.key && a.edge < b.edge);
    });
    run_ = std::move(entries);
    head_ = 0;
  }

  /// Precondition: !empty(). On equal keys the run's entry comes first.
  QueueEntry pop() {
    if (head_ != run_.size() && (heap_.empty() || !(run_[head_].key < heap_.top().key)))
      return run_[head_++];
    const QueueEntry top = heap_.top();
    heap_.pop();
    return top;
  }

private:
  std::vector<QueueEntry> run_;  // sorted, largest first; run_[head_] is next
  std::size_t head_ = 0;
  std::priority_queue<QueueEntry> heap_;
};

}  // namespace delmesh::detail
