#include "core/workers.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace delmesh::detail {

struct Workers::Arena {
  tbb::task_arena arena;
};

Workers::Workers(int threads) {
  // At most what TBB allows the process (its global_control limit, by
  // default the CPUs it may use): a larger arena would run on fewer threads
  // anyway, and TBB warns on stderr about it. The result is the same either way.
  const auto limit = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  count_ = threads <= 0 ? tbb::this_task_arena::max_concurrency() : std::min(threads, limit);
  if (count_ < 1) count_ = 1;
  if (count_ > 1) arena_ = std::make_unique<Arena>(Arena{tbb::task_arena(count_)});
}

Workers::~Workers() = default;

void Workers::for_each(std::size_t n, const std::function<void(std::size_t)>& item) {
  if (!arena_ || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) item(i);
    return;
  }
  // One task per item: the items are a few thousand at most, each long
  // enough (a chunk of faces, a part of the mesh) that TBB's own splitting
  // would only add to their cost.
  arena_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) item(i);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace delmesh::detail
