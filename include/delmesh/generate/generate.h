#pragma once
/// \file
/// Procedural meshes for the demo, the tests and the benchmarks. Every family
/// is deterministic for a given seed on every platform (own RNG, no
/// std::distribution).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/indexed_mesh.h"

namespace delmesh {

/// The generator families.
enum class Family {
  torus_knot,     ///< a (p, q) torus knot as a coarse tube: the demo (Table 1 "coarse knot")
  noisy_sphere,   ///< a noisy sphere with valence-three spikes (3-exposed cases)
  thin_slab,      ///< a long thin closed slab, coarsely sampled (2-exposed cases)
  cylinder,       ///< an open cylinder with NLD diagonals (Figure 1)
  planar_random,  ///< random points in the unit square, a random non-Delaunay triangulation
  tetrahedron,    ///< an irregular (flattened) tetrahedron (4-exposed)
  hemisphere,     ///< an open hemisphere (boundary)
  bumpy_torus,    ///< a torus with random bumps
};

/// Family names as the CLI spells them: "torus-knot", "noisy-sphere", ...
const char* to_string(Family family);
/// \throws InputError for an unknown name (the message lists the valid ones).
Family family_from_string(std::string_view name);
/// All families, in declaration order.
std::vector<Family> all_families();

/// Options shared by the families; each family documents which it reads.
struct GenerateOptions {
  std::uint64_t seed = 1;  ///< random seed
  /// Resolution: number of segments along the main direction; 0 = family default.
  int resolution = 0;
  /// Second resolution (around the tube / ring count); 0 = family default.
  int resolution2 = 0;
  /// Random perturbation amplitude relative to the feature size; < 0 = family default.
  double noise = -1.0;
  /// Target number of faces; when > 0 it overrides the resolutions (benchmarks).
  std::size_t target_faces = 0;
};

/// Generates a manifold, consistently oriented triangle mesh of the family.
IndexedMesh generate(Family family, const GenerateOptions& options = {});

}  // namespace delmesh
