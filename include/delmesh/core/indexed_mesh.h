#pragma once
/// \file
/// A triangle soup as files store it: positions and faces that index them.
/// Readers produce it, writers consume it, HalfedgeMesh::from_triangles builds
/// connectivity from it.

#include <array>
#include <cstdint>
#include <vector>

#include "delmesh/geometry/vec.h"

namespace delmesh {

/// One triangle: three 0-based vertex indices, counter-clockwise seen from
/// outside (the orientation the file gives).
using Triangle = std::array<std::uint32_t, 3>;

/// Positions plus triangles, exactly as read. Unreferenced vertices are kept so
/// that vertex indices match the file.
struct IndexedMesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

}  // namespace delmesh
