#include "delmesh/stats/angle_stats.h"

#include <algorithm>

#include "stats/face_stats.h"

namespace delmesh {

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_position_count(mesh, pos);
  detail::FaceStatsAccumulator total;
  const std::size_t nf = mesh.num_faces();
  for (std::size_t begin = 0; begin < nf; begin += detail::kFaceChunk) {
    detail::FaceStatsAccumulator acc;
    for (std::size_t i = begin; i < std::min(nf, begin + detail::kFaceChunk); ++i) {
      const Halfedge h0 = mesh.halfedge(Face(static_cast<std::uint32_t>(i)));
      const Halfedge h1 = mesh.next(h0), h2 = mesh.next(h1);
      acc.add(h0, h1, h2, pos[mesh.tail(h0)], pos[mesh.tip(h0)], pos[mesh.tip(h1)]);
    }
    total.merge(acc);
  }
  return total.finish(mesh, pos);
}

AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  return surface_stats(mesh, pos).angles;
}

}  // namespace delmesh
