// Soak (issue 25): generated meshes of every family with random seeds,
// sizes, noise and, for planar-random, z-jitter, in every mode. Every run
// must converge, pass run_checked's independent checks (valid mesh, input
// vertices bit for bit, Delaunay by the independent exact check, counts,
// areas) and, where the geometry is preserved, lie on the input surface.
// The one known limit: nearly flat meshes in the modes that never move the
// surface may stop at the growth bound (docs/design.md, "Nearly flat
// input"); that is asserted as such, never passed over.
//
// DELMESH_SOAK_RUNS (runs per mode; default 48, 6 in unoptimized builds such
// as the sanitizer one) and DELMESH_SOAK_SEED (default 25) scale and vary it;
// scripts/soak.sh runs it long.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "delaunay_test_util.h"
#include "delmesh/generate/generate.h"

namespace delmesh {
namespace {

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtoull(v, nullptr, 10) : fallback;
}

std::uint64_t soak_runs() {
#ifdef NDEBUG
  constexpr std::uint64_t kRuns = 48;
#else
  constexpr std::uint64_t kRuns = 6;
#endif
  return env_or("DELMESH_SOAK_RUNS", kRuns);
}

struct SoakCase {
  Family family;
  GenerateOptions gen;
  double jitter = 0.0;  // planar-random: normal deviate added to every z
  [[nodiscard]] std::string name() const {
    std::ostringstream s;
    s << to_string(family) << " seed " << gen.seed << " faces " << gen.target_faces << " noise "
      << gen.noise << " jitter " << jitter;
    return s.str();
  }
};

// The cases of one mode: the families in turn, the rest drawn from a
// generator seeded by the mode and DELMESH_SOAK_SEED, so a failure names a
// case that can be run again.
std::vector<SoakCase> soak_cases(std::uint64_t mode_seed) {
  std::mt19937_64 rng(env_or("DELMESH_SOAK_SEED", 25) * 1'000'003 + mode_seed);
  const std::vector<Family> families = all_families();
  constexpr std::array<double, 6> kJitters{0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3};
  std::vector<SoakCase> cases;
  for (std::uint64_t i = 0; i < soak_runs(); ++i) {
    SoakCase c{families[i % families.size()], {}, 0.0};
    c.gen.seed = rng() % 1'000'000 + 1;
    c.gen.target_faces = 100 + rng() % 2400;
    const std::uint64_t noise = rng() % 3;
    c.gen.noise = noise == 0 ? -1.0 : noise == 1 ? 0.0 : 0.3 * static_cast<double>(rng() % 1000) / 1000;
    if (c.family == Family::planar_random) {
      c.jitter = kJitters[rng() % kJitters.size()];
      // Nearly flat and preserved, the splits grow as the square of the size.
      if (c.jitter > 0) c.gen.target_faces = 60 + c.gen.target_faces % 240;
    }
    cases.push_back(c);
  }
  return cases;
}

IndexedMesh soak_input(const SoakCase& c) {
  IndexedMesh m = generate(c.family, c.gen);
  if (c.jitter > 0) test::jitter_z(m, c.jitter, c.gen.seed);
  return m;
}

// Runs every case in `options`; `never_moves` for the modes that keep the
// surface (preserve_geometry, feature threshold above 1).
void soak(const char* mode, std::uint64_t mode_seed, const MakeDelaunayOptions& options,
          bool never_moves) {
  std::size_t converged = 0, bounded = 0;
  // Most output / input vertices of a converged run, without and with jitter.
  std::array<double, 2> worst_ratio{1.0, 1.0};
  std::array<std::string, 2> worst;
  for (const SoakCase& c : soak_cases(mode_seed)) {
    SCOPED_TRACE(c.name());
    const IndexedMesh in = soak_input(c);
    const test::CheckedRun run = test::run_checked(in, options);
    const MakeDelaunayReport& r = run.report;
    const bool flat_limit = never_moves && c.jitter > 0;
    if (flat_limit && r.status == MakeDelaunayStatus::max_vertices_reached) {
      ++bounded;
      EXPECT_EQ(r.output.vertices, r.max_vertices);
    } else {
      EXPECT_TRUE(r.converged()) << to_string(r.status);
      converged += r.converged();
      const double ratio =
          static_cast<double>(r.output.vertices) / static_cast<double>(r.input.vertices);
      const std::size_t k = c.jitter > 0;
      if (ratio > worst_ratio[k]) {
        worst_ratio[k] = ratio;
        worst[k] = c.name();
      }
    }
    EXPECT_LE(r.output.vertices, r.max_vertices);
    if (r.conforming && (options.preserve_geometry || options.feature_threshold > 1.0)) {
      if (options.tolerance == 0) {
        EXPECT_EQ(r.surface_swaps, 0u);
      }
      EXPECT_LE(r.surface_error_bound, options.tolerance);
      EXPECT_EQ(test::count_off_surface(in, run.m.mesh, run.m.positions, true,
                                        std::max(1e-12, options.tolerance)),
                0u);
    }
  }
  // The figures scripts/soak.sh collects for docs/reliability.md.
  std::cout << "soak " << mode << ": " << soak_cases(mode_seed).size() << " runs, " << converged
            << " converged, " << bounded << " nearly flat at the growth bound; most output/input "
            << "vertices " << worst_ratio[0] << " (" << worst[0] << "), with jitter "
            << worst_ratio[1] << " (" << worst[1] << ")\n";
}

TEST(Soak, SwapMode) { soak("swap", 1, {}, false); }
TEST(Soak, SwapModeBoundaryKeep) { soak("swap, boundary keep", 2, {.boundary = BoundaryMode::keep}, false); }
TEST(Soak, PreserveLens) { soak("preserve lens", 3, {.preserve_geometry = true}, true); }
TEST(Soak, PreserveShell) {
  soak("preserve shell", 4, {.preserve_geometry = true, .split_rule = SplitRule::shell}, true);
}
TEST(Soak, PreserveLensBoundaryKeep) {
  soak("preserve lens, boundary keep", 5,
       {.preserve_geometry = true, .boundary = BoundaryMode::keep}, true);
}
// With a tolerance the surface may move by up to it; jitter near or above it
// leaves the exact mode's growth, which the bound may stop.
TEST(Soak, PreserveTolerance) {
  soak("preserve lens, tolerance 1e-6", 9, {.preserve_geometry = true, .tolerance = 1e-6}, true);
}
TEST(Soak, FeatureThresholds) {
  for (const double t : {0.5, 0.95, 1.01}) {
    SCOPED_TRACE(t);
    soak(t > 1 ? "feature 1.01" : t > 0.9 ? "feature 0.95" : "feature 0.5",
         6 + static_cast<std::uint64_t>(t * 100), {.feature_threshold = t}, t > 1.0);
  }
}

}  // namespace
}  // namespace delmesh
