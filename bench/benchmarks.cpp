#include "benchmarks.h"

#include <chrono>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <time.h>

#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/io/mesh_io.h"
#include "floors.h"

namespace delmesh::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the whole process (every thread). On a shared machine the wall
// time of a run includes the time it waited for a core; its CPU time does not,
// so the report shows both.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall time (reported to Google Benchmark as the iteration time) and process
// CPU time (accumulated, reported as the counter cpu_s) of one timed call.
class Timer {
 public:
  void start() {
    cpu0_ = process_cpu_seconds();
    wall0_ = Clock::now();
  }
  void stop(benchmark::State& state) {
    state.SetIterationTime(seconds_since(wall0_));
    cpu_ += process_cpu_seconds() - cpu0_;
  }
  void set_counter(benchmark::State& state) const {
    if (state.iterations() > 0)
      state.counters["cpu_s"] = cpu_ / static_cast<double>(state.iterations());
  }

 private:
  Clock::time_point wall0_;
  double cpu0_ = 0.0;
  double cpu_ = 0.0;
};

// Input sizes, the same on every benchmark so that the report can show them.
void set_size_counters(benchmark::State& state, const LoadedMesh& m) {
  state.counters["faces"] = static_cast<double>(m.mesh.num_faces());
  state.counters["edges"] = static_cast<double>(m.mesh.num_edges());
  state.counters["vertices"] = static_cast<double>(m.mesh.num_vertices());
}

// Faces handled per wall-clock second.
void set_face_rate(benchmark::State& state, const LoadedMesh& m) {
  state.counters["faces_per_s"] = benchmark::Counter(static_cast<double>(m.mesh.num_faces()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}

void bm_read(benchmark::State& state, const MeshCase& c, std::size_t file_index) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  const std::filesystem::path& path = m->files.at(file_index);
  Timer timer;
  for (auto _ : state) {
    timer.start();
    ReadResult r = read_mesh(path);
    benchmark::DoNotOptimize(r.mesh.triangles.data());
    timer.stop(state);
  }
  timer.set_counter(state);
  set_size_counters(state, *m);
  set_face_rate(state, *m);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(file_bytes(path)));
}

void bm_build(benchmark::State& state, const MeshCase& c) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  Timer timer;
  for (auto _ : state) {
    timer.start();
    HalfedgeMesh mesh = HalfedgeMesh::from_triangles(m->soup.positions.size(), m->soup.triangles);
    benchmark::DoNotOptimize(mesh);
    timer.stop(state);
  }
  timer.set_counter(state);
  set_size_counters(state, *m);
  set_face_rate(state, *m);
}

void bm_make_delaunay(benchmark::State& state, const MeshCase& c,
                      const MakeDelaunayOptions& options) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  MakeDelaunayReport report;
  double swap_s = 0, refine_s = 0, verify_s = 0;
  Timer timer;
  for (auto _ : state) {
    HalfedgeMesh mesh = m->mesh;  // copies: untimed
    Positions positions = m->positions;
    timer.start();
    try {
      report = make_delaunay(mesh, positions, options);
    } catch (const std::exception& e) {
      state.SkipWithError((c.name + ": " + e.what()).c_str());
      break;
    }
    timer.stop(state);
    swap_s += report.seconds_swap;
    refine_s += report.seconds_refine;
    verify_s += report.seconds_verify;
  }
  if (state.error_occurred()) return;
  timer.set_counter(state);
  set_size_counters(state, *m);
  const double n = static_cast<double>(state.iterations());
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(m->mesh.num_edges()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["swaps"] = static_cast<double>(report.swaps);
  state.counters["vertices_added"] = static_cast<double>(report.vertices_added);
  state.counters["refinements"] = static_cast<double>(report.refined.total());
  state.counters["passes"] = report.passes;
  state.counters["nld_before"] = static_cast<double>(report.nld_edges_before);
  state.counters["converged"] = report.converged() ? 1 : 0;
  state.counters["s_swap"] = swap_s / n;
  state.counters["s_refine"] = refine_s / n;
  state.counters["s_verify"] = verify_s / n;
}

void bm_fifo_flips(benchmark::State& state, const MeshCase& c,
                   std::size_t (*flips)(HalfedgeMesh&, const Positions&)) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  std::size_t swaps = 0;
  HalfedgeMesh mesh;
  Timer timer;
  for (auto _ : state) {
    mesh = m->mesh;  // copies: untimed
    timer.start();
    swaps = flips(mesh, m->positions);
    timer.stop(state);
    benchmark::DoNotOptimize(mesh);
  }
  timer.set_counter(state);
  set_size_counters(state, *m);
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(m->mesh.num_edges()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["swaps"] = static_cast<double>(swaps);
  // What the floor leaves, by the exact test: the edges it could not flip
  // (and, for the rounded loops, rounding-level misjudgements).
  std::size_t nld = 0;
  for (std::uint32_t i = 0; i < mesh.num_edges(); ++i)
    if (!mesh.is_boundary(Edge(i)) &&
        delaunay_edge_sign(mesh, m->positions, Edge(i)) == Sign::negative)
      ++nld;
  state.counters["nld_after"] = static_cast<double>(nld);
}

void bm_write(benchmark::State& state, const MeshCase& c, const char* ext) {
  const LoadedMesh* m = load_or_skip(state, c);
  if (m == nullptr) return;
  std::string stem = c.name;
  for (char& ch : stem)
    if (ch == '/') ch = '_';
  const std::filesystem::path path = scratch_dir() / ("write-" + stem + ext);
  std::error_code ec;
  Timer timer;
  for (auto _ : state) {
    // Untimed: on ext4, renaming onto an existing file forces the new file's
    // blocks out first (auto_da_alloc), a fixed 2-3 ms that would swamp the
    // writer on small meshes. The CLI pays it when it overwrites an output.
    std::filesystem::remove(path, ec);
    timer.start();
    write_mesh(path, m->soup.positions, m->soup.triangles);
    timer.stop(state);
  }
  timer.set_counter(state);
  set_size_counters(state, *m);
  set_face_rate(state, *m);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(file_bytes(path)));
  std::filesystem::remove(path, ec);
}

benchmark::internal::Benchmark* configure(benchmark::internal::Benchmark* b) {
  return b->UseManualTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

const LoadedMesh* load_or_skip(benchmark::State& state, const MeshCase& c) {
  try {
    return &load(c);
  } catch (const std::exception& e) {
    state.SkipWithError(("cannot load " + c.name + ": " + e.what()).c_str());
    return nullptr;
  }
}

void register_benchmarks(const std::vector<MeshCase>& cases) {
  for (const MeshCase& c : cases) {
    if (c.family) {
      configure(benchmark::RegisterBenchmark(("read/" + c.name + ".obj").c_str(), bm_read, c,
                                             std::size_t{0}));
      configure(benchmark::RegisterBenchmark(("read/" + c.name + ".ply").c_str(), bm_read, c,
                                             std::size_t{1}));
    } else {
      configure(
          benchmark::RegisterBenchmark(("read/" + c.name).c_str(), bm_read, c, std::size_t{0}));
    }
    configure(benchmark::RegisterBenchmark(("build/" + c.name).c_str(), bm_build, c));
    // Every CPU, as the CLI runs (the library's own default is one thread).
    MakeDelaunayOptions swap;
    swap.threads = 0;
    configure(benchmark::RegisterBenchmark(("make_delaunay/" + c.name).c_str(), bm_make_delaunay, c,
                                           swap));
    configure(benchmark::RegisterBenchmark(("fifo_flips/" + c.name).c_str(), bm_fifo_flips, c,
                                           fifo_flips));
    configure(benchmark::RegisterBenchmark(("fifo_exact/" + c.name).c_str(), bm_fifo_flips, c,
                                           fifo_exact_flips));
    configure(benchmark::RegisterBenchmark(("priority_flips/" + c.name).c_str(), bm_fifo_flips, c,
                                           priority_flips));
    configure(benchmark::RegisterBenchmark(("priority_exact/" + c.name).c_str(), bm_fifo_flips, c,
                                           priority_exact_flips));
    MakeDelaunayOptions preserve = swap;
    preserve.preserve_geometry = true;
    configure(benchmark::RegisterBenchmark(("preserve_geometry/" + c.name).c_str(),
                                           bm_make_delaunay, c, preserve));
    // What pruning costs and saves: the same run keeping every split's vertex.
    MakeDelaunayOptions unpruned = preserve;
    unpruned.prune = false;
    configure(benchmark::RegisterBenchmark(("preserve_no_prune/" + c.name).c_str(),
                                           bm_make_delaunay, c, unpruned));
    configure(benchmark::RegisterBenchmark(("write_obj/" + c.name).c_str(), bm_write, c, ".obj"));
    configure(benchmark::RegisterBenchmark(("write_ply/" + c.name).c_str(), bm_write, c, ".ply"));
  }
}

}  // namespace delmesh::bench
