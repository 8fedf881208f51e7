// The geometry-preserving runner's block of arrays and its page toucher.

#include "conformer_storage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/core/assert.h"

namespace delmesh::detail {
namespace {

template <class V>
HalfedgeMesh::Storage storage_of(V& v) {
  using T = typename V::value_type;
  return {reinterpret_cast<std::byte*>(v.data()), v.size() * sizeof(T), v.capacity() * sizeof(T)};
}

}  // namespace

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

std::array<HalfedgeMesh::Storage, 4> ConformerStorage::vector_storage() {
  return {storage_of(pos_.raw()), storage_of(*a_.label), storage_of(*a_.segment),
          storage_of(*a_.stamp)};
}

void ConformerStorage::start_touching(ScanHelper* helper, std::size_t nld) {
  // At most the room for a few splits per NLD edge, so that a large mesh
  // with little to refine does not make its room resident.
  const std::size_t splits = 3 * nld + 1024;
  auto add = [&](std::size_t i, const HalfedgeMesh::Storage& s, std::size_t per_split) {
    room_base_[i] = s.data;
    room_[i] = toucher_.add(s.data + s.used, s.data + std::min(s.reserved, s.used + splits * per_split));
  };
  // Per split: 6 halfedges, 2 faces, 1 vertex, 3 edges (an interior edge).
  const auto st = m_.storage();
  const std::array<std::size_t, 4> mesh_per_split = {6 * 8, 6 * 4, 4, 2 * 4};
  for (std::size_t i = 0; i < st.size(); ++i) add(i, st[i], mesh_per_split[i]);
  const auto vs = vector_storage();
  const std::array<std::size_t, 4> per_split = {sizeof(Vec3), 2 * sizeof(std::uint32_t),
                                                3 * sizeof(std::uint32_t),
                                                3 * sizeof(std::uint32_t)};
  for (std::size_t i = 0; i < vs.size(); ++i) add(4 + i, vs[i], per_split[i]);
  touch_work_ = [this] { toucher_.run(); };
  touch_helper_ = helper;
  helper->post(&touch_work_);
}

void ConformerStorage::stop_touching() {
  if (touch_helper_ == nullptr) return;
  toucher_.stop();
  touch_helper_->finish();  // the run has returned, or was never begun
  touch_helper_ = nullptr;
}

// Whether a split may append now: at most 6 halfedges (48 bytes of links),
// 2 faces and a vertex, below what the toucher has done.
bool ConformerStorage::room_ready() {
  constexpr std::size_t kSplitBytes = 64;
  const auto st = m_.storage();
  const auto vs = vector_storage();
  for (std::size_t i = 0; i < 8; ++i) {
    const HalfedgeMesh::Storage& s = i < 4 ? st[i] : vs[i - 4];
    // No reallocation while touching (an array without a range may move).
    DELMESH_ASSERT(room_[i] < 0 || s.data == room_base_[i]);
    if (!toucher_.ready(room_[i], s.data + s.used + kSplitBytes)) return false;
  }
  return true;
}

}  // namespace delmesh::detail
