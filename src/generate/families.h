#pragma once
// One builder per family; generate() validates the options and dispatches.
// Each builder reads the fields documented in generate.h for its family.

#include "delmesh/core/indexed_mesh.h"
#include "delmesh/generate/generate.h"
#include "generate/rng.h"

namespace delmesh::gen {

IndexedMesh torus_knot(const GenerateOptions& options, Rng& rng);
IndexedMesh noisy_sphere(const GenerateOptions& options, Rng& rng);
IndexedMesh thin_slab(const GenerateOptions& options, Rng& rng);
IndexedMesh cylinder(const GenerateOptions& options, Rng& rng);
IndexedMesh planar_random(const GenerateOptions& options, Rng& rng);
IndexedMesh tetrahedron(const GenerateOptions& options, Rng& rng);
IndexedMesh hemisphere(const GenerateOptions& options, Rng& rng);
IndexedMesh bumpy_torus(const GenerateOptions& options, Rng& rng);

/// `value` when positive, else `fallback`.
inline int or_default(int value, int fallback) {
  return value > 0 ? value : fallback;
}
/// `value` when >= 0, else `fallback`.
inline double or_default(double value, double fallback) {
  return value >= 0.0 ? value : fallback;
}

}  // namespace delmesh::gen
