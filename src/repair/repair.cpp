// repair(): see delmesh/repair/repair.h. (Being written: for now the input
// comes back unchanged.)

#include "delmesh/repair/repair.h"

#include <numeric>

namespace delmesh {

bool RepairReport::changed() const {
  return !triangulated.empty() || !welded.empty() || !repeated_vertex_faces.empty() ||
         !duplicate_faces.empty() || !zero_area_faces.empty() || !flipped_faces.empty() ||
         !nonmanifold_edges.empty() || !detached_faces.empty() || !cut_edges.empty() ||
         !split_vertices.empty() || !dropped_component_faces.empty() || !removed_vertices.empty();
}

RepairResult repair(const IndexedMesh& mesh, std::span<const PolygonFan> polygons,
                    const MeshAttributes& attributes, const RepairOptions& options) {
  (void)polygons;
  (void)options;
  RepairResult r{mesh, attributes, {}};
  r.report.vertex_origin.resize(mesh.positions.size());
  std::iota(r.report.vertex_origin.begin(), r.report.vertex_origin.end(), 0u);
  r.report.face_origin.resize(mesh.triangles.size());
  std::iota(r.report.face_origin.begin(), r.report.face_origin.end(), 0u);
  return r;
}

}  // namespace delmesh
