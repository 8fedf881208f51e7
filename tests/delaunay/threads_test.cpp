// MakeDelaunayOptions::threads: the output is the same, bit for bit, for
// every thread count, in every mode, on meshes large enough for the parallel
// first pass and the parallel scans, on every generator family and on the
// corpus. A scheduling-dependent swap order, a merge in completion order or a
// part count that follows the threads would break it.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"
#include "support/fixtures.h"
#include "support/sanitized.h"

namespace delmesh {
namespace {

struct Mode {
  const char* name;
  MakeDelaunayOptions options;
};

std::vector<Mode> modes() {
  return {{"swap", {}},
          {"preserve", {.preserve_geometry = true}},
          {"feature 0.9", {.feature_threshold = 0.9}}};
}

struct Outcome {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vec3> positions;
  MakeDelaunayReport report;
};

Outcome run(const IndexedMesh& in, MakeDelaunayOptions options, int threads) {
  auto m = test::build(in);
  options.threads = threads;
  options.statistics = true;  // compared too
  Outcome r;
  r.report = make_delaunay(m.mesh, m.positions, options);
  for (const auto& t : m.mesh.triangles()) r.triangles.push_back({t[0], t[1], t[2]});
  r.positions = m.positions.raw();
  return r;
}

void expect_same(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)),
            0);
  EXPECT_EQ(a.report.status, b.report.status);
  EXPECT_EQ(a.report.passes, b.report.passes);
  EXPECT_EQ(a.report.swaps, b.report.swaps);
  EXPECT_EQ(a.report.parallel_swaps, b.report.parallel_swaps);
  EXPECT_EQ(a.report.refined.total(), b.report.refined.total());
  EXPECT_EQ(a.report.angles_after.min_deg, b.report.angles_after.min_deg);
  EXPECT_EQ(a.report.area_after, b.report.area_after);
}

void expect_thread_counts_agree(const IndexedMesh& in, const std::vector<Mode>& ms) {
  // 8 threads even on a machine with fewer CPUs (else TBB would run fewer).
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  for (const Mode& mode : ms) {
    SCOPED_TRACE(mode.name);
    const Outcome one = run(in, mode.options, 1);
    // Under ASan one count beside 1 (the main stage runs all).
    const std::vector<int> counts =
        test::kSanitized ? std::vector<int>{3} : std::vector<int>{2, 3, 8};
    for (const int threads : counts) {
      SCOPED_TRACE(::testing::Message() << threads << " threads");
      expect_same(run(in, mode.options, threads), one);
    }
  }
}

TEST(Threads, LargeMeshesGiveTheSameOutputOnEveryThreadCount) {
  // Over 100 000 edges with over 16 384 NLD ones: the first pass runs in parts.
  const std::size_t faces = test::kSanitized ? 70'000 : 140'000;
  for (const Family f : {Family::torus_knot, Family::planar_random, Family::bumpy_torus}) {
    SCOPED_TRACE(to_string(f));
    const IndexedMesh in = generate(f, {.seed = 2, .target_faces = faces});
    const Outcome one = run(in, {}, 1);
    ASSERT_GT(one.report.parallel_swaps, 0u) << "the parallel first pass did not run";
    std::vector<Mode> ms = modes();
    if (test::kSanitized) ms.resize(1);
    expect_thread_counts_agree(in, ms);
  }
}

TEST(Threads, EveryFamilyGivesTheSameOutputOnEveryThreadCount) {
  const int seeds = test::kSanitized ? 1 : 3;
  for (const Family f : all_families()) {
    for (int seed = 1; seed <= seeds; ++seed) {
      SCOPED_TRACE(::testing::Message() << to_string(f) << " seed " << seed);
      expect_thread_counts_agree(
          generate(f,
                   {.seed = static_cast<std::uint64_t>(seed),
                    .target_faces = test::kSanitized ? std::size_t{10'000} : std::size_t{30'000}}),
          modes());
    }
  }
}

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  if (const auto shared = test::shared_dir()) {
    for (const auto& e : std::filesystem::directory_iterator(*shared / "meshes")) {
      const std::string ext = e.path().extension().string();
      if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") continue;
      const std::string name = e.path().filename().string();
      if (name == "cow.obj") continue;  // non-manifold (MANIFEST)
      names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) names.emplace_back("none");
  return names;
}

class ThreadsCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreadsCorpus, SameOutputOnEveryThreadCount) {
  const auto shared = test::shared_dir();
  if (!shared || GetParam() == "none")
    GTEST_SKIP() << "shared/meshes not found (set DELMESH_SHARED)";
  const IndexedMesh in = read_mesh(*shared / "meshes" / GetParam()).mesh;
  if (test::kSanitized && in.triangles.size() > 20'000)
    GTEST_SKIP() << "large corpus meshes run in the main stage";
  expect_thread_counts_agree(in, modes());
}

INSTANTIATE_TEST_SUITE_P(Corpus, ThreadsCorpus, ::testing::ValuesIn(corpus()),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Threads, NegativeCountIsRefused) {
  auto m = test::build(generate(Family::tetrahedron, {}));
  EXPECT_THROW((void)make_delaunay(m.mesh, m.positions, {.threads = -1}), InputError);
}

}  // namespace
}  // namespace delmesh
