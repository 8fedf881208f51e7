// libFuzzer target: building a mesh from a face list, then make_delaunay,
// intrinsic_delaunay, the Laplacian and the Voronoi diagram on it, on small
// meshes with exact degeneracies (points on a coarse grid, on each other's
// lines and planes, one ulp off them).
//
// Input: byte 0 picks the make_delaunay options; byte 1 the source:
//   bit 7 clear: n = 3 + byte1 % 29 vertices of 4 bytes each (three grid
//     coordinates, int8 / 4, and a byte that nudges each by an ulp or not),
//     then faces of 3 bytes each (indices mod n);
//   bit 7 set: a generator family (byte1 % 8) with a seed (byte 2) at a small
//     resolution (byte 3), then pairs of bytes (vertex, edit) that snap a
//     vertex to the grid, onto the midpoint of two others, onto another's
//     coordinate, or an ulp away.
// Contract: building throws delmesh::Error or gives a mesh that validate()
// accepts; make_delaunay throws InputError (and leaves the mesh as it was) or
// returns a valid mesh with the same topology, the input vertices
// bit-identical and no more area (the same with preserve_geometry), and when
// it says "converged" an independent exact check agrees; the intrinsic
// triangulation, its operators and the Voronoi diagram are finite (details
// at each check).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/validate.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/operators/laplacian.h"
#include "delmesh/operators/voronoi.h"

namespace {

using delmesh::HalfedgeMesh;
using delmesh::Vec3;

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_make_delaunay: %s\n", what);
  std::abort();
}

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] std::size_t left() const { return size_ - at_; }
  std::uint8_t next() { return at_ < size_ ? data_[at_++] : 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

double nudge(double x, unsigned how) {
  switch (how & 3u) {
    case 1: return std::nextafter(x, HUGE_VAL);
    case 2: return std::nextafter(x, -HUGE_VAL);
    default: return x;
  }
}

double grid(std::uint8_t b) { return static_cast<double>(static_cast<std::int8_t>(b)) / 4.0; }

delmesh::IndexedMesh raw_mesh(Bytes& in, std::uint8_t source) {
  delmesh::IndexedMesh m;
  const std::size_t n = 3 + source % 29;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t x = in.next(), y = in.next(), z = in.next(), k = in.next();
    m.positions.emplace_back(nudge(grid(x), k), nudge(grid(y), k >> 2), nudge(grid(z), k >> 4));
  }
  while (in.left() >= 3 && m.triangles.size() < 256) {
    const auto a = in.next(), b = in.next(), c = in.next();
    m.triangles.push_back({static_cast<std::uint32_t>(a % n), static_cast<std::uint32_t>(b % n),
                           static_cast<std::uint32_t>(c % n)});
  }
  return m;
}

bool generated_mesh(Bytes& in, std::uint8_t source, delmesh::IndexedMesh& m) {
  const auto families = delmesh::all_families();
  delmesh::GenerateOptions g;
  g.seed = in.next();
  const std::uint8_t r = in.next();
  g.resolution = 3 + r % 8;
  g.resolution2 = 3 + (r >> 3) % 6;
  try {
    m = delmesh::generate(families[source % families.size()], g);
  } catch (const delmesh::Error&) {
    return false;  // a resolution the family refuses
  }
  const std::size_t n = m.positions.size();
  while (in.left() >= 2) {
    const std::size_t v = in.next() % n;
    const std::uint8_t edit = in.next();
    Vec3& p = m.positions[v];
    const Vec3 a = m.positions[(v + 1 + edit / 4) % n], b = m.positions[(v + 7 + edit) % n];
    switch (edit & 3u) {
      case 0:  // onto the grid of eighths
        for (int k = 0; k < 3; ++k) p[k] = std::round(8 * p[k]) / 8;
        break;
      case 1:  // midpoint of two others: collinear faces where they are its neighbours
        p = 0.5 * (a + b);
        break;
      case 2:  // another vertex's coordinate on one axis: coplanar quads
        p[edit % 3] = a[edit % 3];
        break;
      default:  // an ulp off
        p[(edit >> 2) % 3] = nudge(p[(edit >> 2) % 3], 1 + (edit >> 4) % 2);
        break;
    }
  }
  return true;
}

delmesh::MakeDelaunayOptions options_from(std::uint8_t b) {
  delmesh::MakeDelaunayOptions o;
  o.boundary = (b & 1u) ? delmesh::BoundaryMode::keep : delmesh::BoundaryMode::split;
  o.boundary_split = (b & 2u) ? delmesh::BoundarySplit::bisector : delmesh::BoundarySplit::interval;
  switch ((b >> 2) & 3u) {
    case 1: o.preserve_geometry = true; break;
    case 2: o.feature_threshold = static_cast<double>(static_cast<int>(b >> 4) - 8) / 7.0; break;
    case 3: o.preserve_geometry = true; o.split_rule = delmesh::SplitRule::shell; break;
    default: break;
  }
  // Small meshes: a bound that a converging run stays far from, and that keeps
  // each input fast.
  o.max_operations = 4000;
  return o;
}

std::size_t boundary_loops(const HalfedgeMesh& m) {
  std::vector<char> seen(m.num_halfedges(), 0);
  std::size_t loops = 0;
  for (std::uint32_t i = 0; i < m.num_halfedges(); ++i) {
    delmesh::Halfedge h(i);
    if (!m.is_boundary(h) || seen[i]) continue;
    ++loops;
    for (std::size_t steps = 0; !seen[h.idx()]; h = m.next(h)) {
      seen[h.idx()] = 1;
      if (++steps > m.num_halfedges()) bug("a boundary loop does not close");
    }
  }
  return loops;
}

long long euler(const HalfedgeMesh& m) {
  return static_cast<long long>(m.num_vertices()) - static_cast<long long>(m.num_edges()) +
         static_cast<long long>(m.num_faces());
}

// The intrinsic Delaunay triangulation of the same surface, and its
// Laplacian: finite lengths, a valid Delta-complex, every interior edge
// Delaunay by the exact predicate when it says converged, finite weights and
// finite, non-negative masses.
void check_intrinsic(const HalfedgeMesh& mesh, const delmesh::Positions& pos) {
  delmesh::IntrinsicOptions io;
  io.max_flips = 4000;
  const delmesh::IntrinsicReport r = delmesh::intrinsic_delaunay(mesh, pos, io);
  const delmesh::IntrinsicTriangulation& t = r.triangulation;
  delmesh::ValidateOptions vo;
  vo.allow_delta_complex = true;
  if (!delmesh::validate(t.mesh, vo).ok()) bug("intrinsic_delaunay left an invalid Delta-complex");
  for (const double l : t.lengths.raw())
    if (!std::isfinite(l) || l < 0) bug("an intrinsic length is not finite");
  if (r.converged()) {
    for (std::uint32_t e = 0; e < t.mesh.num_edges(); ++e)
      if (delmesh::intrinsic_delaunay_sign(t, delmesh::Edge(e)) == delmesh::Sign::negative)
        bug("intrinsic_delaunay converged, but an edge is not Delaunay");
  }
  const Eigen::SparseMatrix<double> L = delmesh::cotan_laplacian(t.mesh, t.lengths);
  for (Eigen::Index k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (!std::isfinite(it.value())) bug("a Laplacian weight is not finite");
  const Eigen::VectorXd mass = delmesh::lumped_mass(t.mesh, t.lengths);
  if (!mass.allFinite() || (mass.array() < 0).any()) bug("a mass is negative or not finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  if (size < 2) return 0;
  const std::uint8_t opts = in.next(), source = in.next();
  delmesh::IndexedMesh input;
  if (source & 0x80u) {
    if (!generated_mesh(in, source & 0x7fu, input)) return 0;
  } else {
    input = raw_mesh(in, source);
  }

  // To reproduce a finding with the CLI: the input mesh, as the target built it.
  if (const char* dump = std::getenv("DELMESH_FUZZ_DUMP")) {
    try {
      (void)delmesh::write_mesh(dump, input.positions, input.triangles);
    } catch (const delmesh::Error&) {
    }
  }
  HalfedgeMesh mesh;
  try {
    mesh = HalfedgeMesh::from_triangles(input.positions.size(), input.triangles);
  } catch (const delmesh::Error&) {
    return 0;  // refused with a message: fine
  }
  if (!delmesh::validate(mesh).ok()) bug("from_triangles accepted a mesh validate() refuses");

  delmesh::Positions pos(input.positions);
  check_intrinsic(mesh, pos);
  const std::size_t n0 = pos.size(), f0 = mesh.num_faces();
  const long long chi0 = euler(mesh);
  const std::size_t loops0 = boundary_loops(mesh);
  const delmesh::MakeDelaunayOptions opt = options_from(opts);
  delmesh::MakeDelaunayReport rep;
  try {
    rep = delmesh::make_delaunay(mesh, pos, opt);
  } catch (const delmesh::InputError&) {
    if (mesh.num_vertices() != n0 || mesh.num_faces() != f0 || pos.size() != n0)
      bug("make_delaunay threw after changing the mesh");
    return 0;
  }

  if (!delmesh::validate(mesh).ok()) bug("make_delaunay left an invalid mesh");
  if (pos.size() != mesh.num_vertices()) bug("positions and vertices differ in number");
  for (std::size_t i = 0; i < n0; ++i)
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint64_t>(pos[delmesh::Vertex(static_cast<std::uint32_t>(i))][k]) !=
          std::bit_cast<std::uint64_t>(input.positions[i][k]))
        bug("an input vertex moved");
  for (std::size_t i = n0; i < pos.size(); ++i)
    if (!pos[delmesh::Vertex(static_cast<std::uint32_t>(i))].allFinite())
      bug("a new vertex is not finite");
  if (euler(mesh) != chi0) bug("the Euler characteristic changed");
  if (boundary_loops(mesh) != loops0) bug("the number of boundary loops changed");
  if (rep.output.vertices != mesh.num_vertices() || rep.output.faces != mesh.num_faces())
    bug("the report's counts differ from the mesh");
  if (rep.status == delmesh::MakeDelaunayStatus::converged &&
      !delmesh::check_delaunay(mesh, pos, opt.boundary).is_delaunay)
    bug("converged, but the independent check finds an edge not locally Delaunay");
  // Areas (Theorem 3: swaps never add area; splits and planar flips keep it):
  // a gross check, with slack for the rounding of split points, in units of
  // the squared bounding-box diagonal, since fuzzed meshes may have almost
  // no area.
  Vec3 lo = input.positions[0], hi = lo;
  for (const Vec3& p : input.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double slack = 1e-9 * (rep.area_before + (hi - lo).squaredNorm());
  if (std::isfinite(slack)) {
    if (rep.area_after > rep.area_before + slack) bug("the area grew");
    if (opt.preserve_geometry && rep.area_after < rep.area_before - slack)
      bug("the geometry-preserving mode lost area");
  }
  // The Voronoi diagram of a converged output: every point finite. (Not the
  // sum of the cell areas: on fuzzed meshes with vertices an ulp apart the
  // signed per-edge terms reach 1e12 and cancel only in exact arithmetic.)
  if (rep.status == delmesh::MakeDelaunayStatus::converged) {
    delmesh::VoronoiOptions vo;
    vo.max_walk_steps = 4 * mesh.num_faces() + 16;
    const delmesh::VoronoiDiagram d = delmesh::voronoi_diagram(mesh, pos, vo);
    for (const Vec3& x : d.face_points.raw())
      if (!x.allFinite()) bug("a Voronoi vertex is not finite");
    for (const auto& line : d.edge_polylines)
      for (const Vec3& x : line)
        if (!x.allFinite()) bug("a Voronoi edge point is not finite");
    for (const double a : d.cell_areas.raw())
      if (!std::isfinite(a)) bug("a Voronoi cell area is not finite");
  }
  return 0;
}
