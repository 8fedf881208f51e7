#pragma once
// Internal: the geometry-preserving refinement behind
// MakeDelaunayOptions::preserve_geometry and the feature threshold.

#include <chrono>

#include <tbb/parallel_invoke.h>

#include "delmesh/delaunay/make_delaunay.h"

namespace delmesh::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs two read-only passes side by side; small meshes stay on one thread.
template <class A, class B>
void run_both(std::size_t size, A&& a, B&& b) {
  if (size < 20000) {
    a();
    b();
  } else {
    tbb::parallel_invoke(a, b);
  }
}

// Fills `report` (all but seconds_total) like make_delaunay's own runner.
void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report);

}  // namespace delmesh::detail
