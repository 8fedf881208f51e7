#pragma once
// Internal: the threads a run may use (MakeDelaunayOptions::threads), as one
// named part. With one thread everything runs on the caller's thread and TBB
// is never touched; with more, a TBB task arena of that size, which the
// caller's thread joins. Work is handed out as numbered items whose results
// the caller merges by number, so that no result depends on which thread took
// which item, or on how many there were.

#include <cstddef>
#include <functional>
#include <memory>
#include <thread>

namespace delmesh::detail {

class Workers {
 public:
  /// `threads` as in MakeDelaunayOptions: 0 = as many as the caller's TBB
  /// arena allows (all the process's CPUs unless the caller limited them),
  /// 1 = the calling thread only, n = n, but no more than TBB's
  /// max_allowed_parallelism (a tbb::global_control of the caller's may raise
  /// it above the CPU count).
  explicit Workers(int threads);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  /// The number of threads items may run on (>= 1).
  [[nodiscard]] int count() const { return count_; }

  /// Runs item(i) for every i in [0, n), each once, and returns when all are
  /// done. Items run in increasing order on the calling thread when count()
  /// is 1; otherwise in any order and at once. If items throw, one of their
  /// exceptions is rethrown once all have stopped.
  void for_each(std::size_t n, const std::function<void(std::size_t)>& item);

  /// True on the thread that made this object (the caller's): the one that
  /// may call the user's progress callback.
  [[nodiscard]] bool on_caller() const { return std::this_thread::get_id() == caller_; }

 private:
  struct Arena;
  int count_ = 1;
  std::unique_ptr<Arena> arena_;
  std::thread::id caller_ = std::this_thread::get_id();
};

}  // namespace delmesh::detail
