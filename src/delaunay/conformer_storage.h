#pragma once
// Internal: the memory machinery of the geometry-preserving runner, in one
// part with one call site in the runner: the arrays beside the mesh in one
// block of huge pages (HugeArena). The refinement reads the same without it:
// docs/design.md, "Page faults".

#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "constraints.h"
#include "core/huge_arena.h"
#include "delmesh/geometry/mesh_geometry.h"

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

 private:
  HalfedgeMesh& m_;
  Positions& pos_;
  RefineArrays a_{};
  detail::HugeArena arena_;
};

}  // namespace delmesh::detail
