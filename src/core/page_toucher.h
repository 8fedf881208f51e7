#pragma once
// Internal: page faults taken ahead of the writer, on another thread
// (docs/design.md, "Page faults on the helper").

#include <array>
#include <atomic>
#include <cstddef>

namespace delmesh::detail {

/// Writes one byte of every 4 KiB page in up to kMaxRanges ranges of storage
/// that is allocated but not written yet (the room a vector reserved), so that
/// the thread that appends there later does not take the page faults. On the
/// 2-vCPU guest of docs/benchmarks.md a first write to a page cost 10-13 us
/// and a later write from another thread nothing, while MADV_POPULATE_WRITE
/// still left 4.6 us for the first write.
///
/// One thread (the writer) appends to the ranges; another runs run(). The
/// writer may write below `end` in range i only once ready(i, end) has said
/// so, or after stop() and the end of run() (the caller joins). Until then
/// the storage must stay allocated: a vector that would outgrow its capacity
/// fails ready() first, since no range goes past it.
class PageToucher {
 public:
  static constexpr std::size_t kPage = 4096;
  static constexpr int kMaxRanges = 8;

  /// Before run(): the whole pages of [begin, end) from the first page
  /// boundary at or after `begin` on. The bytes before that boundary share a
  /// page with written ones (or are left to the writer). Returns the range's
  /// number, or -1 if there is no room for one (the writer then takes its
  /// own faults; ready() is always true for -1).
  int add(void* begin, void* end);

  /// On the touching thread: the pages of all ranges in order, one page of
  /// each range in turn, until all are done or stop() is called.
  void run() noexcept;

  /// Asks run() to return after the page it is on.
  void stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  /// On the writer: true if the bytes of range i below `end` may be written
  /// (run() is past them and will not come back).
  [[nodiscard]] bool ready(int i, const void* end) noexcept {
    if (i < 0) return true;
    Range& r = ranges_[i];
    const auto* e = static_cast<const std::byte*>(end);
    if (e <= r.safe) return true;
    r.safe = r.done.load(std::memory_order_acquire);
    return e <= r.safe;
  }

  /// Pages touched so far, for tests and reports (read after run()).
  [[nodiscard]] std::size_t pages_touched() const noexcept { return touched_; }

 private:
  struct Range {
    std::byte* next = nullptr;  // run()'s cursor
    std::byte* end = nullptr;
    std::atomic<std::byte*> done{nullptr};  // everything below it is touched
    std::byte* safe = nullptr;              // the writer's last look at done
  };
  std::array<Range, kMaxRanges> ranges_;
  int count_ = 0;
  std::atomic<bool> stop_{false};
  std::size_t touched_ = 0;
};

}  // namespace delmesh::detail
