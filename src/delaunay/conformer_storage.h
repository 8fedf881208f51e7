#pragma once
// Internal: the memory machinery of the geometry-preserving runner, in one
// part with one call site each in the runner: the arrays beside the mesh in
// one block of huge pages (HugeArena), and the page faults of the room the
// splits append to taken ahead on the scan helper (PageToucher). The
// refinement reads the same without it: docs/design.md, "Page faults".

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory_resource>
#include <vector>

#include "constraints.h"
#include "core/huge_arena.h"
#include "core/page_toucher.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "scan.h"

namespace delmesh::detail {

// The arrays beside the mesh, all allocated from the storage's block.
struct RefineArrays {
  std::pmr::vector<std::uint32_t>* label;    // per face
  std::pmr::vector<std::uint32_t>* segment;  // per edge
  std::pmr::vector<std::uint32_t>* stamp;    // per edge
  std::pmr::vector<double>* input_min_edge;  // per input vertex
  std::pmr::vector<std::uint8_t>* lost_edge;  // per vertex, when pruning
  std::pmr::vector<Segment>* segments;
};

class ConformerStorage {
 public:
  ConformerStorage(HalfedgeMesh& m, Positions& pos) : m_(m), pos_(pos) {}
  // The arrays' resource: they are made after the storage, with this one.
  std::pmr::memory_resource* resource() { return &arena_; }
  void attach(const RefineArrays& arrays) { a_ = arrays; }

  // Room for a typical refinement (a fifth more vertices) without regrowth,
  // in the mesh, the positions and the arrays, which are filled: labels
  // kUnknown, segments kNone, stamps 0, input edge lengths NaN (not
  // recorded), lost edges 0 (with `pruning`; else empty).
  void reserve(bool pruning, std::uint32_t unknown_label, std::uint32_t no_segment);

  // Touching ahead on `helper` while the refinement runs, at most the room
  // for a few splits per NLD edge of the first scan.
  void start_touching(ScanHelper* helper, std::size_t nld);
  void stop_touching();
  // Before a split appends: past what the helper has touched, the splits
  // take their own faults (the touching stops).
  void before_split() {
    if (touch_helper_ != nullptr && !room_ready()) stop_touching();
  }
  // Stops the touching when the run ends by an exception too, before the
  // storage or the helper goes.
  struct TouchGuard {
    ConformerStorage& s;
    ~TouchGuard() { s.stop_touching(); }
  };

 private:
  [[nodiscard]] bool room_ready();
  // The positions and the arrays the toucher covers, with the mesh's four.
  [[nodiscard]] std::array<HalfedgeMesh::Storage, 4> vector_storage();

  HalfedgeMesh& m_;
  Positions& pos_;
  RefineArrays a_{};
  detail::HugeArena arena_;
  detail::PageToucher toucher_;
  // toucher_'s range per mesh array, then pos_, label, segment, stamp
  std::array<int, 8> room_{};
  std::array<std::byte*, 8> room_base_{};
  ScanHelper* touch_helper_ = nullptr;  // non-null while touching
  std::function<void()> touch_work_;
};

}  // namespace delmesh::detail
