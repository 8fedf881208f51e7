#pragma once
/// \file
/// validate(): checks every invariant of a HalfedgeMesh. Tests call it after
/// every mutation.

#include <string>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"

namespace delmesh {

/// The broken invariants, one sentence each naming the element.
struct ValidationReport {
  std::vector<std::string> problems;
  [[nodiscard]] bool ok() const { return problems.empty(); }
  /// All problems joined by newlines (empty when ok()).
  [[nodiscard]] std::string to_string() const;
};

/// What validate() accepts beyond a simplicial manifold mesh.
struct ValidateOptions {
  /// Accept a Delta-complex (intrinsic triangulations, Definition 2): several
  /// edges between two vertices, edges from a vertex to itself, faces that
  /// repeat a vertex. Default false.
  bool allow_delta_complex = false;
  /// Stop collecting after this many problems. Default 20.
  std::size_t max_problems = 20;
};

/// Checks twin/next/prev consistency, triangular faces, face and vertex
/// back-pointers, boundary conventions, edge- and vertex-manifoldness, that no
/// two edges join the same pair of vertices, and consistent orientation.
/// O(n) expected time.
ValidationReport validate(const HalfedgeMesh& mesh, const ValidateOptions& options = {});

}  // namespace delmesh
