// delmesh_floor_study: make_delaunay against the floors of bench/floors.h on
// one mesh file, for issue 29's ratios.
//
//   delmesh_floor_study [--repeat N] [--threads T] [--stats] [--preserve] MESH...
//     the median wall time of each part over N interleaved runs (default 9),
//     each on a fresh copy of the mesh: fifo (the floor) and make (default
//     options; --threads sets MakeDelaunayOptions::threads, default 1;
//     --stats asks for the angle statistics; --preserve sets preserve_geometry).
//     One tab-separated row per mesh.
//   delmesh_floor_study --only none|fifo|make [--threads T] [--stats] [--preserve] MESH
//     one run and no output, for instruction counts: run under
//     `valgrind --tool=callgrind` and subtract the count of `--only none`.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/io/mesh_io.h"
#include "floors.h"

namespace {

using namespace delmesh;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) try {
  int repeat = 9;
  std::string only;
  MakeDelaunayOptions options;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--threads" && i + 1 < argc) {
      options.threads = std::atoi(argv[++i]);
    } else if (a == "--stats") {
      options.statistics = true;
    } else if (a == "--preserve") {
      options.preserve_geometry = true;
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "delmesh_floor_study: unknown option %s\n", a.c_str());
      return 2;
    } else {
      meshes.push_back(a);
    }
  }
  if (meshes.empty()) {
    std::fprintf(stderr, "usage: delmesh_floor_study [--repeat N] [--threads T] [--stats] [--preserve] "
                         "[--only none|fifo|make] MESH...\n");
    return 2;
  }
  if (!only.empty()) {
    const IndexedMesh in = read_mesh(meshes.front()).mesh;
    HalfedgeMesh mesh = HalfedgeMesh::from_triangles(in.positions.size(), in.triangles);
    Positions positions(in.positions);
    if (only == "fifo") bench::fifo_flips(mesh, positions);
    if (only == "make") make_delaunay(mesh, positions, options);
    return 0;
  }
  std::printf("mesh\tedges\tfifo_ms\tmake_ms\tratio\tswaps_fifo\tswaps_make\tverify_ms\n");
  for (const std::string& path : meshes) {
    const IndexedMesh in = read_mesh(path).mesh;
    const HalfedgeMesh base = HalfedgeMesh::from_triangles(in.positions.size(), in.triangles);
    const Positions base_positions(in.positions);
    std::vector<double> fifo, make, verify;
    std::size_t swaps_fifo = 0, swaps_make = 0;
    for (int r = 0; r < repeat; ++r) {
      {
        HalfedgeMesh mesh = base;
        const auto t0 = Clock::now();
        swaps_fifo = bench::fifo_flips(mesh, base_positions);
        fifo.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      }
      {
        HalfedgeMesh mesh = base;
        Positions positions = base_positions;
        const auto t0 = Clock::now();
        const MakeDelaunayReport rep = make_delaunay(mesh, positions, options);
        make.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        verify.push_back(rep.seconds_verify);
        swaps_make = rep.swaps;
      }
    }
    const double f = median(fifo), m = median(make);
    std::printf("%s\t%zu\t%.3f\t%.3f\t%.2f\t%zu\t%zu\t%.3f\n", path.c_str(), base.num_edges(),
                1e3 * f, 1e3 * m, m / f, swaps_fifo, swaps_make, 1e3 * median(verify));
    std::fflush(stdout);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "delmesh_floor_study: %s\n", e.what());
  return 1;
}
