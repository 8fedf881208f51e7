// Makes a planar non-Delaunay quad Delaunay through the installed library.
#include <delmesh/core/halfedge_mesh.h>
#include <delmesh/delaunay/make_delaunay.h>

int main() {
  using namespace delmesh;
  const std::vector<Triangle> faces = {{0, 1, 2}, {1, 0, 3}};
  HalfedgeMesh mesh = HalfedgeMesh::from_triangles(4, faces);
  Positions pos(std::vector<Vec3>{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.3, 0), Vec3(0, -0.3, 0)});
  const MakeDelaunayReport report = make_delaunay(mesh, pos);
  return report.converged() && report.swaps == 1 ? 0 : 1;
}
