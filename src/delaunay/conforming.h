#pragma once
// Internal: the geometry-preserving refinement behind
// MakeDelaunayOptions::preserve_geometry and the feature threshold.

#include <chrono>
#include <thread>

#include "delmesh/delaunay/make_delaunay.h"

namespace delmesh::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs two read-only passes side by side; small meshes stay on one thread.
// A plain thread rather than TBB: a single fork needs no scheduler, and TBB's
// start-up (its allocator, its worker) adds 0.7 MB to the peak memory of a
// `delmesh make` run, which is measured per face (issue 2).
template <class A, class B>
void run_both(std::size_t size, A&& a, B&& b) {
  if (size < 20000) {
    a();
    b();
    return;
  }
  std::thread other(std::forward<A>(a));
  try {
    b();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
}

// Fills `report` (all but seconds_total) like make_delaunay's own runner.
void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report);

}  // namespace delmesh::detail
