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

/// Checks twin/next/prev consistency, triangular faces, face and vertex
/// back-pointers, boundary conventions, edge- and vertex-manifoldness, that no
/// two edges join the same pair of vertices, and consistent orientation.
/// Stops collecting after `max_problems` entries. O(n) expected time.
ValidationReport validate(const HalfedgeMesh& mesh, std::size_t max_problems = 20);

}  // namespace delmesh
