// Makes a planar non-Delaunay quad Delaunay through the installed library and
// writes it with the in-place mesh writer.
#include <delmesh/core/halfedge_mesh.h>
#include <delmesh/delaunay/make_delaunay.h>
#include <delmesh/io/mesh_io.h>

int main() {
  using namespace delmesh;
  const std::vector<Triangle> faces = {{0, 1, 2}, {1, 0, 3}};
  HalfedgeMesh mesh = HalfedgeMesh::from_triangles(4, faces);
  Positions pos(std::vector<Vec3>{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.3, 0), Vec3(0, -0.3, 0)});
  const MakeDelaunayReport report = make_delaunay(mesh, pos);
  write_mesh("consumer-out.obj", mesh, pos.raw());
  const ReadResult back = read_mesh("consumer-out.obj");
  return report.converged() && report.swaps == 1 && back.mesh.triangles == mesh.triangles() ? 0 : 1;
}
