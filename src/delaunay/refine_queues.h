#pragma once
// Internal: the work lists of the geometry-preserving refinement and the
// order it takes them in: planar flips first (in any order: the region's
// constrained Delaunay triangulation does not depend on it, up to ties),
// then surface-moving swaps, then constraint splits, then the splits
// deferred because they leave a neighbour behind (docs/design.md, "Forced
// splits last"). Within each queue the largest excess comes first
// (Section 4.2.1's priority, by excess_key).

#include <cstdint>
#include <memory_resource>
#include <queue>
#include <vector>

#include "delmesh/core/growth.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "excess_key.h"
#include "queue_entry.h"

namespace delmesh::detail {

class RefineQueues {
 public:
  using Queue = std::priority_queue<QueueEntry>;  // largest key first

  explicit RefineQueues(std::pmr::memory_resource* r) : stamp_(r) {}

  [[nodiscard]] bool empty() const {
    return planar.empty() && surface.empty() && splits.empty() && forced.empty();
  }
  // Entries waiting in the priority queues (for on_pass).
  [[nodiscard]] std::size_t waiting() const {
    return splits.size() + forced.size() + surface.size();
  }
  // The priority queue to pop next (empty when all are).
  Queue& next() { return !surface.empty() ? surface : !splits.empty() ? splits : forced; }

  void push(Queue& q, const HalfedgeMesh& m, const Positions& pos, Edge e) {
    const std::uint32_t s = ++stamp_[e.idx()];
    q.push({excess_key(m, pos, e), e.idx(), s});
  }
  // The entry is the edge's latest (an operation on the edge since makes it
  // stale).
  [[nodiscard]] bool current(const QueueEntry& q) const { return q.stamp == stamp_[q.edge]; }
  // Per edge: the stamp of its latest entry.
  std::pmr::vector<std::uint32_t>& stamps() { return stamp_; }
  [[nodiscard]] const std::pmr::vector<std::uint32_t>& stamps() const { return stamp_; }

  std::vector<std::uint32_t> planar;  // planar flips to do
  Queue surface;                      // surface-moving swaps
  Queue splits;                       // constraint edges to split
  Queue forced;                       // deferred splits: made when nothing else is left

 private:
  std::pmr::vector<std::uint32_t> stamp_;
};

}  // namespace delmesh::detail
