// The geometry-preserving runner's block of arrays.

#include "conformer_storage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/core/assert.h"

namespace delmesh::detail {
void ConformerStorage::reserve(bool pruning, std::uint32_t unknown_label,
                               std::uint32_t no_segment) {
  const std::size_t nv = m_.num_vertices(), ne = m_.num_edges(), nf = m_.num_faces();
  m_.reserve(nv + nv / 5, ne + 3 * (nv / 5), nf + 2 * (nv / 5));
  pos_.reserve(nv + nv / 5);
  const std::size_t face_room = nf + 2 * (nv / 5), edge_room = ne + 3 * (nv / 5),
                    stamp_room = edge_room + 1024, vertex_room = pruning ? nv + nv / 5 : 0;
  // One block for the five arrays and the segments: apart the arrays are
  // each too small for a huge page (docs/design.md, "Page faults"). The arena
  // makes the block whole huge pages once it is above one MiB, so that what
  // the refinement appends is in huge pages too.
  using A = detail::HugeArena;
  const std::size_t segment_room = std::max<std::size_t>(1024, ne / 8);
  const std::size_t arena_bytes = A::footprint(face_room * sizeof(std::uint32_t)) +
                                  A::footprint(edge_room * sizeof(std::uint32_t)) +
                                  A::footprint(stamp_room * sizeof(std::uint32_t)) +
                                  A::footprint(nv * sizeof(double)) + A::footprint(vertex_room) +
                                  A::footprint(segment_room * sizeof(Segment));
  arena_.reserve(arena_bytes);
  a_.input_min_edge->reserve(nv);
  if (pruning) {
    a_.lost_edge->reserve(vertex_room);
    a_.lost_edge->assign(nv, 0);
  }
  a_.label->reserve(face_room);
  a_.segment->reserve(edge_room);
  a_.stamp->reserve(stamp_room);
  a_.stamp->assign(ne, 0);  // after the reserve, which would copy it otherwise
  // A segment per input edge split.
  a_.segments->reserve(segment_room);
  a_.label->assign(nf, unknown_label);
  a_.segment->assign(ne, no_segment);
  a_.input_min_edge->assign(nv, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace delmesh::detail
