// delmesh_bench: registers the benchmarks for the corpus meshes found at run
// time and for the generated meshes, with a default --benchmark_min_time that
// keeps the whole suite to a few minutes, then runs them.
//
//   delmesh_bench                                   # everything, console output
//   delmesh_bench --benchmark_filter='make_delaunay/.*'
//   delmesh_bench --benchmark_out=b.json --benchmark_out_format=json
//   DELMESH_SHARED=/path/to/shared delmesh_bench    # another corpus folder

#include <malloc.h>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks.h"
#include "cases.h"

namespace delmesh::bench {
void register_intrinsic_floor(const std::vector<MeshCase>& cases);  // intrinsic_floor.cpp
}  // namespace delmesh::bench

namespace {

// Seconds per benchmark (per repetition) unless --benchmark_min_time is given.
// Large cases take a single iteration regardless.
constexpr const char* kDefaultMinTime = "--benchmark_min_time=0.05";

bool has_flag(int argc, char** argv, std::string_view flag) {
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]).substr(0, flag.size()) == flag) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace delmesh;
  // Every iteration frees what the last one allocated; with glibc's dynamic
  // thresholds whether the next one gets that memory back or fresh pages
  // (a fault each, 12 µs on the machine of docs/benchmarks.md) depended on
  // the sizes involved, so one array more in a copy changed a timing by half.
  // Keeping freed memory makes every benchmark measure warm memory; whole
  // runs, page faults included, are `delmesh` processes (run_benchmarks.sh).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  std::vector<char*> args(argv, argv + argc);
  std::string min_time = kDefaultMinTime;
  if (!has_flag(argc, argv, "--benchmark_min_time")) args.push_back(min_time.data());
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

  std::vector<bench::MeshCase> cases = bench::corpus_cases();
  if (cases.empty())
    std::fprintf(stderr, "delmesh_bench: no corpus meshes under %s/meshes (set DELMESH_SHARED)\n",
                 bench::shared_dir().string().c_str());
#ifdef DELMESH_BENCH_HAS_GENERATE
  const std::vector<bench::MeshCase> generated = bench::generated_cases(
      {Family::torus_knot, Family::bumpy_torus, Family::noisy_sphere, Family::planar_random},
      {10'000, 100'000, 1'000'000});
  cases.insert(cases.end(), generated.begin(), generated.end());
#else
  std::fprintf(stderr,
               "delmesh_bench: built without the mesh generator; generated cases skipped\n");
#endif
  bench::register_benchmarks(cases);
  bench::register_intrinsic_floor(cases);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  bench::remove_scratch_dir();
  return 0;
}
