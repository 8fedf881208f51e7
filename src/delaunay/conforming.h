#pragma once
// Internal: the geometry-preserving refinement behind
// MakeDelaunayOptions::preserve_geometry and the feature threshold.

#include <chrono>
#include <functional>

#include "delmesh/delaunay/make_delaunay.h"
#include "scan.h"

namespace delmesh::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The growth bound that applies (MakeDelaunayOptions::max_vertices): four
// times the most the corpus and the generated families need (docs/design.md,
// "Growth bound"), and room for small inputs.
inline std::size_t vertex_bound(const MakeDelaunayOptions& options, std::size_t input_vertices) {
  return options.max_vertices ? options.max_vertices : 16 * input_vertices + 10'000;
}

// Why a run that ran out of a bound stopped.
inline MakeDelaunayStatus stop_status(bool stuck, bool grown) {
  return stuck   ? MakeDelaunayStatus::split_not_representable
         : grown ? MakeDelaunayStatus::max_vertices_reached
                 : MakeDelaunayStatus::max_operations_reached;
}

// Fills `report` (all but seconds_total) like make_delaunay's own runner.
// `check_face` (it throws InputError on a face no split can repair) is called
// by the first scan (see ScanOptions), before anything is changed.
void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report, const FaceCheck& check_face);

}  // namespace delmesh::detail
