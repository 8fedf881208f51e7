#include "delmesh/stats/angle_stats.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include <fmt/format.h>

#include "core/workers.h"
#include "delmesh/core/errors.h"
#include "stats/face_stats.h"

namespace delmesh {

namespace {

detail::FaceStatsAccumulator chunk_stats(const HalfedgeMesh& mesh, const Positions& pos,
                                         std::size_t begin) {
  detail::FaceStatsAccumulator acc;
  const std::size_t end = std::min(mesh.num_faces(), begin + detail::kFaceChunk);
  for (std::size_t i = begin; i < end; ++i) {
    const Halfedge h0 = mesh.halfedge(Face(static_cast<std::uint32_t>(i)));
    const Halfedge h1 = mesh.next(h0), h2 = mesh.next(h1);
    acc.add(h0, h1, h2, pos[mesh.tail(h0)], pos[mesh.tip(h0)], pos[mesh.tip(h1)]);
  }
  return acc;
}

}  // namespace

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  return surface_stats(mesh, pos, 1);
}

SurfaceStats surface_stats(const HalfedgeMesh& mesh, const Positions& pos, int threads) {
  validate_position_count(mesh, pos);
  if (threads < 0)
    throw InputError(fmt::format("threads {} is negative (0 = all the caller's cores)", threads));
  const std::size_t chunks = (mesh.num_faces() + detail::kFaceChunk - 1) / detail::kFaceChunk;
  detail::FaceStatsAccumulator total;
  if (threads == 1 || chunks <= 1) {
    for (std::size_t c = 0; c < chunks; ++c)
      total.merge(chunk_stats(mesh, pos, c * detail::kFaceChunk));
    return total.finish(mesh, pos);
  }
  std::vector<detail::FaceStatsAccumulator> parts(chunks);
  detail::Workers(threads).for_each(
      chunks, [&](std::size_t c) { parts[c] = chunk_stats(mesh, pos, c * detail::kFaceChunk); });
  for (const detail::FaceStatsAccumulator& acc : parts) total.merge(acc);
  return total.finish(mesh, pos);
}

AngleStats angle_stats(const HalfedgeMesh& mesh, const Positions& pos) {
  return surface_stats(mesh, pos).angles;
}

}  // namespace delmesh
