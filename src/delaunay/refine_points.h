#pragma once
// Internal: where the swap mode's refinement splits (Section 4.2.2): the
// 3-exposed case of TetRefine (Figure 7) and Definition 4's boundary split.
// Pure functions of the points involved. The 2-exposed case (Figure 6)
// splits where the unfolded diagonal crosses the edge
// (unfolded_crossing_parameter).

#include <array>

#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/vec.h"

namespace delmesh::detail {

// 3-exposed (and 4-exposed): the valence-three vertex w with neighbours
// ends[i]: a point on each edge [w, ends[i]] at half the shortest of the
// three lengths from w.
std::array<Vec3, 3> exposed3_split_points(const Vec3& w, const std::array<Vec3, 3>& ends);

// Definition 4: the split point on boundary edge [a, b] whose apex c sees it
// at an obtuse angle; `ca_boundary` and `bc_boundary` tell whether the
// sides [c, a] and [b, c] are boundary edges too.
Vec3 boundary_split_point(const Vec3& a, const Vec3& b, const Vec3& c, bool ca_boundary,
                          bool bc_boundary, BoundarySplit rule);

}  // namespace delmesh::detail
