#pragma once
// Internal: the geometry-preserving refinement behind
// MakeDelaunayOptions::preserve_geometry and the feature threshold.

#include <chrono>
#include <exception>
#include <functional>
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
// `delmesh make` run. An exception from
// either pass is rethrown once both have finished (a's first).
template <class A, class B>
void run_both(std::size_t size, A&& a, B&& b) {
  if (size < 20000) {
    a();
    b();
    return;
  }
  std::exception_ptr a_error;
  std::thread other([&] {
    try {
      a();
    } catch (...) {
      a_error = std::current_exception();
    }
  });
  try {
    b();
  } catch (...) {
    other.join();
    if (a_error) std::rethrow_exception(a_error);
    throw;
  }
  other.join();
  if (a_error) std::rethrow_exception(a_error);
}

// Fills `report` (all but seconds_total) like make_delaunay's own runner.
// `check_face` (it throws InputError on a face no split can repair) is called
// by the first scan (see ScanOptions), before anything is changed.
void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report, const std::function<void(Face)>& check_face);

}  // namespace delmesh::detail
