#include "delmesh/stats/angle_stats.h"

#include "stats/face_stats.h"

namespace delmesh {

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_position_count(mesh, pos);
  detail::FaceStatsAccumulator acc;
  for (std::size_t i = 0; i < mesh.num_faces(); ++i) {
    const Halfedge h0 = mesh.halfedge(Face(static_cast<std::uint32_t>(i)));
    const Halfedge h1 = mesh.next(h0), h2 = mesh.next(h1);
    acc.add(h0, h1, h2, pos[mesh.tail(h0)], pos[mesh.tip(h0)], pos[mesh.tip(h1)]);
  }
  return acc.finish(mesh, pos);
}

AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  return surface_stats(mesh, pos).angles;
}

}  // namespace delmesh
