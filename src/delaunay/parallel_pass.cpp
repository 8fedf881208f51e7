// The swap mode's first pass in parts (docs/design.md, "Parallel first
// pass"): the parts, their queues and the merge of what they leave.

#include <algorithm>
#include <atomic>
#include <bit>
#include <span>
#include <vector>

#include "swap_runner.h"

namespace delmesh::detail {

void Runner::prepare_parts(std::uint64_t mult, const std::vector<std::uint64_t>& mixed) {
  part_mult_ = mult;
  const std::size_t nv = m_.num_vertices();
  num_parts_ = static_cast<std::uint32_t>(((nv - 1) * mult >> 32) + 1);
  border_.assign((nv + 63) / 64, 0);
  // A vertex with a neighbour in another part has a face with vertices in two
  // parts: the scan's mixed faces.
  for (std::size_t w = 0; w < mixed.size(); ++w) {
    for (std::uint64_t b = mixed[w]; b != 0; b &= b - 1) {
      const Face f(static_cast<std::uint32_t>(64 * w + std::countr_zero(b)));
      for (const Vertex v : m_.face_vertices(f))
        border_[v.idx() >> 6] |= std::uint64_t{1} << (v.idx() & 63);
    }
  }
}

void Runner::swap_part(std::uint32_t part, PartWorker& w, std::size_t budget) {
  auto consider_here = [&](Edge x) {
    if (!needs_work(x)) {
      ++stamp_[x.idx()];
      certified(x);  // a byte of its own: no other part writes it
      return;
    }
    if (m_.is_boundary(x)) {
      w.refine.push_back(x.idx());
      return;
    }
    const QueueEntry en{detail::excess_key(m_, pos_, x), x.idx(), ++stamp_[x.idx()]};
    if (owner(x) == part) {
      w.queue.push(en);
    } else {
      w.deferred.push_back(en);
    }
  };
  std::size_t ops = 0;
  while (!w.queue.empty()) {
    if (ops >= budget) {  // the rest goes to the sequential queue, which stops too
      while (!w.queue.empty()) w.deferred.push_back(w.queue.pop());
      break;
    }
    prefetch_ahead(w.queue);
    const QueueEntry top = w.queue.pop();
    const Edge e(top.edge);
    if (top.stamp != stamp_[top.edge]) continue;  // stale
    DELMESH_ASSERT(needs_work(e) && owner(e) == part);
    if (blocked_reason(e) != Blocked::none) {
      w.refine.push_back(e.idx());
      continue;
    }
    swap_and_recheck(e, w.area_change, consider_here);
    ++w.swaps;
    ++ops;
  }
}

std::size_t Runner::parallel_swaps() {
  const std::vector<std::uint32_t> nld = std::move(first_nld_);
  first_nld_ = {};
  // The scan's list keyed in slices (read only: nothing is swapped yet, so a
  // slice may read the whole mesh), noting each entry's part.
  struct Keyed {
    std::vector<QueueEntry> entries;
    std::vector<std::uint8_t> part;  // per entry: owner(), or kNoPart
    std::vector<std::uint32_t> refine;
  };
  std::vector<Keyed> keyed(kKeySlices);
  workers_.for_each(kKeySlices, [&](std::size_t i) {
    Keyed& k = keyed[i];
    const std::size_t begin = nld.size() * i / kKeySlices;
    const std::size_t end = nld.size() * (i + 1) / kKeySlices;
    detail::reserve_huge(k.entries, end - begin);
    k.part.reserve(end - begin);
    for (std::size_t j = begin; j < end; ++j) {
      const Edge x(nld[j]);
      if (m_.is_boundary(x)) {
        k.refine.push_back(x.idx());
        continue;
      }
      k.entries.push_back({detail::excess_key(m_, pos_, x), x.idx(), ++stamp_[x.idx()]});
      k.part.push_back(owner(x));
    }
  });
  // The parts' runs side by side in one array, and one scatter buffer for
  // their sorts: many small arrays cost a page fault per 4 KiB each in a
  // fresh process, where these two get huge pages.
  std::vector<std::size_t> start(num_parts_ + 1, 0);
  for (const Keyed& k : keyed)
    for (const std::uint8_t p : k.part)
      if (p != kNoPart) ++start[p + 1];
  for (std::uint32_t p = 0; p < num_parts_; ++p) start[p + 1] += start[p];
  std::vector<QueueEntry> runs = detail::huge_vector<QueueEntry>(start[num_parts_]);
  std::vector<QueueEntry> scatter = detail::huge_vector<QueueEntry>(start[num_parts_]);
  {
    std::vector<std::size_t> at(start.begin(), start.end() - 1);
    for (const Keyed& k : keyed)
      for (std::size_t j = 0; j < k.entries.size(); ++j)
        if (k.part[j] != kNoPart) runs[at[k.part[j]]++] = k.entries[j];
  }
  // What a part does depends on nothing but the part, so the result depends
  // neither on which worker took it nor on how many there are. A part's
  // entries come in the scan's order.
  std::vector<PartWorker> parts(num_parts_);
  const std::size_t budget = (max_ops_ - std::min(max_ops_, ops_)) / num_parts_;
  std::atomic<std::size_t> done_swaps{0};  // of the parts finished, for progress
  workers_.for_each(num_parts_, [&](std::size_t item) {
    const auto p = static_cast<std::uint32_t>(item);
    const std::span<QueueEntry> run(runs.data() + start[p], start[p + 1] - start[p]);
    detail::SwapQueue::sort_run(run, {scatter.data() + start[p], run.size()});
    parts[p].queue.bulk_sorted(run);
    swap_part(p, parts[p], budget);
    done_swaps.fetch_add(parts[p].swaps, std::memory_order_relaxed);
    // on_pass stays on the caller's thread; it reads only the shared
    // counter and the report, which no part writes.
    if (workers_.on_caller()) report_running(done_swaps.load(std::memory_order_relaxed));
  });
  // The rest, in a fixed order, for the sequential queue and the refinement.
  std::vector<QueueEntry> rest;
  std::size_t swaps = 0;
  for (const Keyed& k : keyed) {
    for (std::size_t j = 0; j < k.entries.size(); ++j)
      if (k.part[j] == kNoPart) rest.push_back(k.entries[j]);
    refine_.insert(refine_.end(), k.refine.begin(), k.refine.end());
  }
  for (PartWorker& w : parts) {
    rest.insert(rest.end(), w.deferred.begin(), w.deferred.end());
    refine_.insert(refine_.end(), w.refine.begin(), w.refine.end());
    swaps += w.swaps;
    area_change_ += w.area_change;
  }
  ops_ += swaps;
  rep_.parallel_swaps = swaps;
  queue_.bulk(std::move(rest));
  return swaps;
}

}  // namespace delmesh::detail
