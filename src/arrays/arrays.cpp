// The library on flat arrays: build, call, flatten.

#include "delmesh/arrays.h"

#include <cstring>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "delmesh/core/errors.h"
#include "delmesh/operators/laplacian.h"
#include "delmesh/operators/voronoi.h"

namespace delmesh {

namespace {

// Triangle is three packed uint32s, so flat indices are read in place.
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t));
static_assert(alignof(Triangle) == alignof(std::uint32_t));
static_assert(sizeof(Vec3) == 3 * sizeof(double));

std::span<const Triangle> as_triangles(std::span<const std::uint32_t> triangles) {
  if (triangles.size() % 3 != 0)
    throw InputError(fmt::format("{} triangle indices: not a multiple of 3", triangles.size()));
  return {reinterpret_cast<const Triangle*>(triangles.data()), triangles.size() / 3};
}

// What the CLI's load_mesh does after reading: connectivity, then the input
// rule every command shares (unless `validated` is false).
struct Loaded {
  HalfedgeMesh mesh;
  Positions positions;
};

Loaded load(std::span<const double> xyz, std::span<const std::uint32_t> triangles) {
  Positions positions = positions_from_xyz(xyz);
  HalfedgeMesh mesh = mesh_from_triangles(positions.size(), triangles);
  validate_input(mesh, positions);
  return {std::move(mesh), std::move(positions)};
}

CsrMatrix to_csr(const Eigen::SparseMatrix<double>& m) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> r = m;
  CsrMatrix out;
  out.rows = static_cast<std::size_t>(r.rows());
  out.cols = static_cast<std::size_t>(r.cols());
  out.row_starts.assign(r.outerIndexPtr(), r.outerIndexPtr() + r.rows() + 1);
  out.columns.assign(r.innerIndexPtr(), r.innerIndexPtr() + r.nonZeros());
  out.values.assign(r.valuePtr(), r.valuePtr() + r.nonZeros());
  return out;
}

// The exact signs `delmesh laplacian` corrects the rounded weights by
// (app/cmd_laplacian.cpp): on an intrinsic triangulation, the sign it flips
// by; a boundary edge's only where its face is an input face.
std::optional<Sign> intrinsic_exact_sign(const IntrinsicTriangulation& tri, Edge e) {
  if (!tri.mesh.is_boundary(e)) return intrinsic_delaunay_sign(tri, e);
  Halfedge h = HalfedgeMesh::halfedge(e, 0);
  if (tri.mesh.is_boundary(h)) h = HalfedgeMesh::twin(h);
  if (tri.is_input_edge.size() != tri.mesh.num_edges()) return std::nullopt;
  for (const Halfedge g : {h, tri.mesh.next(h), tri.mesh.next(tri.mesh.next(h))})
    if (!tri.is_input_edge[HalfedgeMesh::edge(g)]) return std::nullopt;
  return delaunay_edge_sign(tri.mesh, tri.positions, e);
}

}  // namespace

Positions positions_from_xyz(std::span<const double> xyz) {
  if (xyz.size() % 3 != 0)
    throw InputError(fmt::format("{} coordinates: not a multiple of 3", xyz.size()));
  std::vector<Vec3> p(xyz.size() / 3);
  if (!xyz.empty()) std::memcpy(p.data()->data(), xyz.data(), xyz.size_bytes());
  return Positions(std::move(p));
}

HalfedgeMesh mesh_from_triangles(std::size_t num_vertices,
                                 std::span<const std::uint32_t> triangles) {
  return HalfedgeMesh::from_triangles(num_vertices, as_triangles(triangles));
}

MeshArrays to_arrays(const HalfedgeMesh& mesh, const Positions& positions) {
  validate_position_count(mesh, positions);
  MeshArrays out;
  out.xyz.resize(3 * positions.size());
  if (!out.xyz.empty())
    std::memcpy(out.xyz.data(), positions.raw().data()->data(), out.xyz.size() * sizeof(double));
  out.triangles.resize(3 * mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face_vertices(Face(static_cast<std::uint32_t>(f)));
    for (int i = 0; i < 3; ++i) out.triangles[3 * f + i] = v[i].idx();
  }
  return out;
}

MakeDelaunayArraysResult make_delaunay(std::span<const double> xyz,
                                       std::span<const std::uint32_t> triangles,
                                       const MakeDelaunayOptions& options) {
  Loaded in = load(xyz, triangles);
  MakeDelaunayArraysResult out;
  out.report = make_delaunay(in.mesh, in.positions, options);
  out.mesh = to_arrays(in.mesh, in.positions);
  return out;
}

CheckReport check_delaunay(std::span<const double> xyz, std::span<const std::uint32_t> triangles,
                           BoundaryMode boundary) {
  const Loaded in = load(xyz, triangles);
  return check_delaunay(in.mesh, in.positions, boundary);
}

IntrinsicArraysResult intrinsic_delaunay(std::span<const double> xyz,
                                         std::span<const std::uint32_t> triangles,
                                         const IntrinsicOptions& options) {
  const Loaded in = load(xyz, triangles);
  IntrinsicArraysResult out;
  out.report = intrinsic_delaunay(in.mesh, in.positions, options);
  const IntrinsicTriangulation& tri = out.report.triangulation;
  out.triangles.resize(3 * tri.mesh.num_faces());
  out.lengths.resize(3 * tri.mesh.num_faces());
  for (std::size_t f = 0; f < tri.mesh.num_faces(); ++f) {
    // Corner i is the tail of the face's i-th halfedge (face_vertices' order),
    // so the side opposite it is the halfedge after next.
    Halfedge h = tri.mesh.halfedge(Face(static_cast<std::uint32_t>(f)));
    for (int i = 0; i < 3; ++i) {
      out.triangles[3 * f + i] = tri.mesh.tail(h).idx();
      out.lengths[3 * f + (i + 2) % 3] = tri.lengths[HalfedgeMesh::edge(h)];
      h = tri.mesh.next(h);
    }
  }
  return out;
}

CsrMatrix cotan_laplacian(std::span<const double> xyz, std::span<const std::uint32_t> triangles,
                          const OperatorOptions& options) {
  const Loaded in = load(xyz, triangles);
  if (options.intrinsic) {
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    const IntrinsicTriangulation& tri = r.triangulation;
    return to_csr(cotan_laplacian(tri.mesh, tri.lengths,
                                  [&](Edge e) { return intrinsic_exact_sign(tri, e); }));
  }
  return to_csr(cotan_laplacian(in.mesh, in.positions));
}

std::vector<double> lumped_mass(std::span<const double> xyz,
                                std::span<const std::uint32_t> triangles,
                                const OperatorOptions& options) {
  const Loaded in = load(xyz, triangles);
  Eigen::VectorXd mass;
  if (options.intrinsic) {
    const IntrinsicReport r = intrinsic_delaunay(in.mesh, in.positions);
    mass = lumped_mass(r.triangulation.mesh, r.triangulation.lengths);
  } else {
    mass = lumped_mass(in.mesh, in.positions);
  }
  return {mass.data(), mass.data() + mass.size()};
}

std::vector<double> voronoi_areas(std::span<const double> xyz,
                                  std::span<const std::uint32_t> triangles) {
  const Loaded in = load(xyz, triangles);
  // The areas alone: the walks (Voronoi vertices and edges) are not needed.
  VoronoiDiagram d = voronoi_diagram(in.mesh, in.positions, {.areas_only = true});
  if (d.areas_out_of_range > 0)
    throw InputError(fmt::format(
        "{} Voronoi cell areas are beyond the double range (above 1.8e308 or below 5e-324)",
        d.areas_out_of_range));
  return std::move(d.cell_areas.raw());
}

DistanceReport mesh_distance(std::span<const double> xyz_a,
                             std::span<const std::uint32_t> triangles_a,
                             std::span<const double> xyz_b,
                             std::span<const std::uint32_t> triangles_b,
                             const DistanceOptions& options) {
  const Positions a = positions_from_xyz(xyz_a);
  const Positions b = positions_from_xyz(xyz_b);
  return mesh_distance(a.raw(), as_triangles(triangles_a), b.raw(), as_triangles(triangles_b),
                       options);
}

}  // namespace delmesh
