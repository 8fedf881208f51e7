// delmesh_arrays_make: the C++ side of bench/python_overhead.py. Loads a mesh
// (a file, or gen:FAMILY:FACES), then times make_delaunay on flat arrays
// (delmesh/arrays.h) `repeat` times, arrays in and out, as the Python
// module calls it. Prints one line: the median seconds and the output size.
// The last line of output also gives the call's own peak memory: the peak
// resident set above what the process held just before the first call (KiB).
//   delmesh_arrays_make MESH [repeat] [--provenance] [--on-pass] [--threads N]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "delmesh/arrays.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace {

long resident_kib() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

long peak_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace delmesh;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH|gen:FAMILY:FACES [repeat] [--provenance] [--threads N]\n",
                 argv[0]);
    return 2;
  }
  const std::string source = argv[1];
  int repeat = 1;
  MakeDelaunayOptions options;
  options.threads = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--provenance") {
      options.record_provenance = true;
    } else if (a == "--on-pass") {
      options.on_pass = [](const PassProgress&) {};  // what the Python module sets
    } else if (a == "--threads" && i + 1 < argc) {
      options.threads = std::atoi(argv[++i]);
    } else {
      repeat = std::atoi(argv[i]);
    }
  }
  IndexedMesh mesh;
  if (source.rfind("gen:", 0) == 0) {
    const std::size_t colon = source.find(':', 4);
    mesh = generate(family_from_string(source.substr(4, colon - 4)),
                    {.target_faces = std::stoull(source.substr(colon + 1))});
  } else {
    mesh = read_mesh(source).mesh;
  }
  // The reader's buffers as flat arrays, as the Python module gets them.
  const std::span<const double> xyz(mesh.positions.data()->data(), 3 * mesh.positions.size());
  const std::span<const std::uint32_t> tri(mesh.triangles.data()->data(), 3 * mesh.triangles.size());
  const long before = resident_kib();
  std::vector<double> seconds;
  std::size_t vertices = 0;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const MakeDelaunayArraysResult out = make_delaunay(xyz, tri, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    vertices = out.mesh.num_vertices();
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("%.6f %zu %zu %ld\n", seconds[seconds.size() / 2], mesh.triangles.size(), vertices,
              peak_kib() - before);
  return 0;
}
