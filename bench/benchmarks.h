#pragma once
// Registration of the benchmarks: for every case, read (per file), build
// (HalfedgeMesh::from_triangles), make_delaunay, and write to OBJ and binary
// PLY. All use manual timing around the measured call only, so copies,
// set-up and destruction stay outside, and rates are per wall-clock second
// (make_delaunay runs its read-only scans on two threads). Each also reports
// cpu_s, the process CPU time (all threads) per iteration, which unlike the
// wall time does not grow while the run waits for a core on a loaded machine.

#include <vector>

#include <benchmark/benchmark.h>

#include "cases.h"

namespace delmesh::bench {

/// Registers the benchmarks of every case, in case order:
/// read/NAME (read/NAME.obj and read/NAME.ply for a generated mesh),
/// build/NAME, make_delaunay/NAME, fifo_flips/NAME (the bare FIFO floor),
/// fifo_exact/NAME (the same with the exact test), priority_flips/NAME and
/// priority_exact/NAME (the floor of the paper's priority order, rounded and
/// exact), preserve_geometry/NAME, preserve_no_prune/NAME, write_obj/NAME, write_ply/NAME.
void register_benchmarks(const std::vector<MeshCase>& cases);

/// Loads the case, or marks the benchmark skipped and returns null.
const LoadedMesh* load_or_skip(benchmark::State& state, const MeshCase& c);

}  // namespace delmesh::bench
