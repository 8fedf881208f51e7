// Folded edges (normals_dot_sign in geometry/predicates.h: the exact sign of
// the dot product of two face normals) and self-intersections (CGAL's
// Polygon_mesh_processing on a Surface_mesh with exact predicates).
// docs/design.md, "Surface report".

#include "delmesh/stats/surface_quality.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <fmt/format.h>

#include "delmesh/core/errors.h"

namespace delmesh {

namespace {

// --- self-intersections: CGAL ------------------------------------------------

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using CgalFace = CgalMesh::Face_index;

// The faces of `mesh` as a Surface_mesh: vertex i is vertex i, face f is face
// f (Surface_mesh numbers elements in the order they are added).
CgalMesh to_cgal(const HalfedgeMesh& mesh, const Positions& pos) {
  CgalMesh out;
  out.reserve(static_cast<CgalMesh::size_type>(mesh.num_vertices()),
              static_cast<CgalMesh::size_type>(mesh.num_edges()),
              static_cast<CgalMesh::size_type>(mesh.num_faces()));
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
    const Vec3& p = pos.raw()[i];
    out.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto vs = mesh.face_vertices(Face(static_cast<Face::Index>(f)));
    for (const Vertex v : vs) {
      if (!pos[v].allFinite()) {
        throw InputError(fmt::format("vertex {} has a non-finite coordinate", v.idx()));
      }
    }
    const CgalFace added =
        out.add_face(CgalMesh::Vertex_index(vs[0].idx()), CgalMesh::Vertex_index(vs[1].idx()),
                     CgalMesh::Vertex_index(vs[2].idx()));
    // A HalfedgeMesh is a manifold, oriented simplicial complex, which
    // Surface_mesh accepts face by face in any order; a refusal would shift
    // every later face index, so it must not pass silently.
    if (added == CgalMesh::null_face() || added.idx() != f) {
      throw TopologyError(fmt::format(
          "face {} ({}, {}, {}) cannot be added to a surface mesh (not a simplicial complex?)", f,
          vs[0].idx(), vs[1].idx(), vs[2].idx()));
    }
  }
  return out;
}

}  // namespace

bool is_folded_edge(const HalfedgeMesh& mesh, const Positions& pos, Edge e) {
  if (mesh.is_boundary(e)) return false;
  const Halfedge h = HalfedgeMesh::halfedge(e, 0);
  const Halfedge t = HalfedgeMesh::twin(h);
  return normals_dot_sign(pos[mesh.tail(h)], pos[mesh.tip(h)], pos[mesh.tip(mesh.next(h))],
                          pos[mesh.tip(mesh.next(t))]) == Sign::negative;
}

std::vector<Edge> folded_edges(const HalfedgeMesh& mesh, const Positions& pos) {
  validate_position_count(mesh, pos);
  std::vector<Edge> folded;
  for (std::size_t i = 0; i < mesh.num_edges(); ++i) {
    const Edge e(static_cast<Edge::Index>(i));
    if (is_folded_edge(mesh, pos, e)) folded.push_back(e);
  }
  return folded;
}

SelfIntersectionReport self_intersections(const HalfedgeMesh& mesh, const Positions& pos,
                                          const SelfIntersectionOptions& options) {
  validate_position_count(mesh, pos);
  const auto start = std::chrono::steady_clock::now();
  const CgalMesh cgal_mesh = to_cgal(mesh, pos);

  std::vector<std::pair<CgalFace, CgalFace>> found;
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Sequential_tag>(
      cgal_mesh, std::back_inserter(found));

  SelfIntersectionReport report;
  std::vector<std::pair<Face, Face>> pairs;
  pairs.reserve(found.size());
  for (const auto& [f, g] : found) {
    if (f == g) {  // CGAL's marker for a degenerate face
      ++report.degenerate_faces;
      continue;
    }
    const auto a = static_cast<Face::Index>(std::min(f.idx(), g.idx()));
    const auto b = static_cast<Face::Index>(std::max(f.idx(), g.idx()));
    pairs.emplace_back(Face(a), Face(b));
  }
  report.intersecting_pairs = pairs.size();
  const auto by_index = [](const std::pair<Face, Face>& x, const std::pair<Face, Face>& y) {
    return std::pair(x.first.idx(), x.second.idx()) < std::pair(y.first.idx(), y.second.idx());
  };
  const std::size_t keep = std::min(options.max_examples, pairs.size());
  std::partial_sort(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(keep), pairs.end(),
                    by_index);
  report.examples.assign(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(keep));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

SurfaceQualityReport surface_quality(const HalfedgeMesh& mesh, const Positions& pos,
                                     const SurfaceQualityOptions& options) {
  SurfaceQualityReport report;
  const std::vector<Edge> folded = folded_edges(mesh, pos);
  report.folded_edges = folded.size();
  report.folded_examples.assign(
      folded.begin(),
      folded.begin() + static_cast<std::ptrdiff_t>(std::min(options.max_examples, folded.size())));
  if (options.self_intersections) {
    report.self_intersections =
        self_intersections(mesh, pos, {.max_examples = options.max_examples});
    report.has_self_intersections = true;
  }
  return report;
}

SurfaceComparison compare_surfaces(const HalfedgeMesh& input_mesh, const Positions& input_pos,
                                   const HalfedgeMesh& output_mesh, const Positions& output_pos,
                                   const SurfaceQualityOptions& options) {
  return {surface_quality(input_mesh, input_pos, options),
          surface_quality(output_mesh, output_pos, options)};
}

}  // namespace delmesh
