#pragma once
// Internal: cache hints, the one home of the compiler's prefetch builtin.
// Hints only: they change no result, and a compiler without the builtin
// gets none. Where they pay off is measured in docs/design.md ("Speed",
// "Threads and performance machinery").

#include "delmesh/core/halfedge_mesh.h"

#if defined(_MSC_VER) && !defined(__clang__)
#include <xmmintrin.h>
#endif

namespace delmesh::detail {

#if defined(__GNUC__)
#define DELMESH_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define DELMESH_ALWAYS_INLINE inline
#endif

/// Hints that the cache line at p is read soon.
DELMESH_ALWAYS_INLINE void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p);
#elif defined(_MSC_VER)
  _mm_prefetch(static_cast<const char*>(p), _MM_HINT_T0);
#else
  (void)p;
#endif
}

/// The mesh's arrays, for the hints below only (a friend of HalfedgeMesh).
struct MeshAccess {
  DELMESH_ALWAYS_INLINE static void prefetch(const HalfedgeMesh& m, Halfedge h) {
    detail::prefetch(m.link_.data() + h.idx());
    detail::prefetch(m.face_.data() + h.idx());
  }
  DELMESH_ALWAYS_INLINE static void prefetch(const HalfedgeMesh& m, Vertex v) {
    detail::prefetch(m.vertex_halfedge_.data() + v.idx());
  }
};

/// Hints that halfedge h's entries (and its twin's, which share their cache
/// lines) are read soon. Always inlined: GCC deletes a call to a function
/// that only prefetches, as one without effects.
DELMESH_ALWAYS_INLINE void prefetch(const HalfedgeMesh& m, Halfedge h) {
  MeshAccess::prefetch(m, h);
}
/// The same for vertex v's halfedge.
DELMESH_ALWAYS_INLINE void prefetch(const HalfedgeMesh& m, Vertex v) {
  MeshAccess::prefetch(m, v);
}

}  // namespace delmesh::detail
