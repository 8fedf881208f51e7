#pragma once
// Internal: an entry of the runners' priority queues (Section 4.2.1: the
// largest excess first).

#include <cstdint>

namespace delmesh::detail {

struct QueueEntry {
  double key;  ///< excess_key: orders like the angle sum minus pi
  std::uint32_t edge;
  std::uint32_t stamp;  ///< the edge's stamp when queued; stale if it changed
  bool operator<(const QueueEntry& o) const { return key < o.key; }
};

}  // namespace delmesh::detail
