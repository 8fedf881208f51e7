#pragma once
// The floors issue 29 measures delmesh against: bare loops that any flip
// algorithm needs at least, with none of delmesh's guarantees.

#include <cstddef>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::bench {

/// The extrinsic floor: a first-in-first-out flip loop over every interior
/// edge, one thread, the rounded cotangent test (no exact fallback), no
/// priority, no refinement, no final scan, no statistics. Not a Delaunay tool:
/// it stops at edges it cannot flip and may leave rounding-level ties either
/// way. Returns the number of flips.
std::size_t fifo_flips(HalfedgeMesh& mesh, const Positions& positions);

/// fifo_flips with the library's exact test (delaunay_edge_sign: its
/// floating-point filter and exact fallback) in place of the rounded one:
/// what exactness alone costs the floor, without the priority order, the
/// refinement or the final check.
std::size_t fifo_exact_flips(HalfedgeMesh& mesh, const Positions& positions);

/// The floor of Section 4.2.1's order: fifo_flips's loop (interior edges, one
/// thread, the rounded test, no refinement, no final scan) with the paper's
/// priority queue in place of the FIFO. The largest angle sum first, by the
/// library's kind of key (-cot of the excess, rounded): the first NLD edges
/// sorted once into a run, later ones in a binary heap, stale entries told by
/// a stamp per edge. As in fifo_flips, an edge that cannot be flipped when
/// popped is dropped. Returns the number of flips.
std::size_t priority_flips(HalfedgeMesh& mesh, const Positions& positions);

/// priority_flips with the library's exact test (delaunay_edge_sign) deciding
/// which edges are NLD; the key stays rounded. Exactness and the paper's
/// order, without the refinement, the parallel parts or the final check.
std::size_t priority_exact_flips(HalfedgeMesh& mesh, const Positions& positions);

}  // namespace delmesh::bench
