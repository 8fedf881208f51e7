// libFuzzer target: make_delaunay on meshes the bytes build by a small
// generator (a perturbed grid of up to 512 faces, a sequence of edge flips,
// near-ties: points moved by a few ulps onto co-circular or coplanar
// positions, wild scales, with or without boundary), on the generator
// families with the same edits, and on raw face lists with exact
// degeneracies; with intrinsic_delaunay, the Laplacian and the Voronoi
// diagram on some of them.
//
// Input: byte 0 the make_delaunay options, byte 1 more of them (see
// options_from); byte 2 the source:
//   0x00-0x7f: a grid (grid_mesh: kind, diagonals, scale from byte 2; then
//     bytes 3-7 the cells across and along (up to 16 x 16), the noise, a
//     seed, a scale);
//   0x80-0xbf: a generator family (byte 2 % 8) with a seed (byte 3) at a
//     small resolution (byte 4);
//   0xc0-0xff: raw: n = 3 + (byte2 & 63) % 29 vertices of 4 bytes each (three grid
//     coordinates, int8 / 4, and a byte that nudges each by an ulp or not),
//     then faces of 3 bytes each (indices mod n).
// After a grid or a family, the rest are edits of 3 bytes each (edit()).
// Contract: building throws delmesh::Error or gives a mesh that validate()
// accepts; make_delaunay throws InputError (and leaves the mesh as it was) or
// returns a valid mesh with the same topology, the input vertices
// bit-identical and no more area (no less with preserve_geometry and no
// tolerance); when it
// says "converged" the independent exact check agrees; when it stops, its
// status names a bound it reached; the intrinsic triangulation, its
// operators and the Voronoi diagram are finite (details at each check).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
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
    case 1:
      return std::nextafter(x, HUGE_VAL);
    case 2:
      return std::nextafter(x, -HUGE_VAL);
    default:
      return x;
  }
}

double grid(std::uint8_t b) {
  return static_cast<double>(static_cast<std::int8_t>(b)) / 4.0;
}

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

// A small deterministic random source for the grid's noise, so that one
// seed byte perturbs every vertex (splitmix64).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1)

 private:
  std::uint64_t s_;
};

// A grid of nx x ny cells, each split along one diagonal. Kind (source bits
// 0-1): a square (one boundary loop), a height field (random heights), a
// cylinder (x wraps: two loops) or a torus (both wrap: closed). Diagonals
// (bits 2-3): all one way, alternating, random, or the longer one of the
// perturbed quad (many NLD edges). Scale (bits 4-5): none; 2^e with e from
// the scale byte (exact: ties stay ties); a scale and an offset that are not
// powers of two; or coordinates rounded to eighths (many exact ties).
delmesh::IndexedMesh grid_mesh(Bytes& in, std::uint8_t source) {
  const unsigned kind = source & 3u, diagonals = (source >> 2) & 3u, scaling = (source >> 4) & 3u;
  const bool wrap_x = kind >= 2, wrap_y = kind == 3;
  const std::uint8_t bx = in.next(), by = in.next(), noise = in.next(), seed = in.next(),
                     scale = in.next();
  // Cells: 1 + (b % 16) >> (b >> 6), so that most inputs are small (fast).
  const std::size_t nx = std::max<std::size_t>(1 + ((bx & 15u) >> (bx >> 6)), wrap_x ? 3 : 1);
  const std::size_t ny = std::max<std::size_t>(1 + ((by & 15u) >> (by >> 6)), wrap_y ? 3 : 1);
  const std::size_t cols = wrap_x ? nx : nx + 1, rows = wrap_y ? ny : ny + 1;
  Rng rng(seed);
  // noise % 8: amplitude 0, or 0.4 / 8^k of the spacing; noise >> 3: up to
  // 3 ulps more on every coordinate (near-ties of the unperturbed grid).
  const double amp = (noise & 7u) == 0 ? 0.0 : 0.4 * std::ldexp(1.0, -3 * ((noise & 7) - 1));
  const unsigned ulps = (noise >> 3) & 3u;
  delmesh::IndexedMesh m;
  m.positions.reserve(cols * rows);
  constexpr double two_pi = 6.283185307179586;
  for (std::size_t j = 0; j < rows; ++j) {
    for (std::size_t i = 0; i < cols; ++i) {
      const double u = static_cast<double>(i) + amp * (2 * rng.uniform() - 1);
      const double v = static_cast<double>(j) + amp * (2 * rng.uniform() - 1);
      Vec3 p;
      switch (kind) {
        case 0:
          p = Vec3(u, v, 0);
          break;
        case 1:
          p = Vec3(u, v, 0.5 * rng.uniform());
          break;
        case 2: {
          const double t = two_pi * u / static_cast<double>(nx);
          p = Vec3(std::cos(t), std::sin(t), 0.5 * v);
          break;
        }
        default: {
          const double t = two_pi * u / static_cast<double>(nx);
          const double s = two_pi * v / static_cast<double>(ny);
          const double r = 2 + std::cos(s);
          p = Vec3(r * std::cos(t), r * std::sin(t), std::sin(s));
          break;
        }
      }
      for (int k = 0; k < 3; ++k)
        for (unsigned q = rng.next() % (ulps + 1); q > 0; --q) p[k] = nudge(p[k], 1 + (q & 1u));
      m.positions.push_back(p);
    }
  }
  const int e = std::clamp(4 * static_cast<int>(static_cast<std::int8_t>(scale)), -1000, 1000);
  for (Vec3& p : m.positions) {
    switch (scaling) {
      case 1:
        p *= std::ldexp(1.0, e);
        break;
      case 2:
        p = p * (1.0 + scale / 7.0) + Vec3(0.1, -3.3, 1e3 * (scale & 1u));
        break;
      case 3:
        for (int k = 0; k < 3; ++k) p[k] = std::round(8 * p[k]) / 8;
        break;
      default:
        break;
    }
  }
  auto at = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>((j % rows) * cols + i % cols);
  };
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      bool ac = true;
      switch (diagonals) {
        case 1:
          ac = (i + j) % 2 == 0;
          break;
        case 2:
          ac = (rng.next() & 1u) != 0;
          break;
        case 3:
          ac = (m.positions[a] - m.positions[c]).squaredNorm() >
               (m.positions[b] - m.positions[d]).squaredNorm();
          break;
        default:
          break;
      }
      if (ac) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  }
  return m;
}

bool family_mesh(Bytes& in, std::uint8_t source, delmesh::IndexedMesh& m) {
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
  return true;
}

// The circumcentre of triangle abc (in its plane), or false when abc is
// (nearly) degenerate.
bool circumcentre(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& centre) {
  const Vec3 ab = b - a, ac = c - a, n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  if (!(n2 > 0) || !std::isfinite(n2)) return false;
  centre = a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2 * n2);
  return centre.allFinite();
}

// One edit of a built mesh. Byte `op`: bits 0-2 the kind, bits 3-7 its
// detail; then an edge or vertex index of one or two bytes.
//   0, 1: flip an edge (where the flip keeps the mesh valid);
//   2: move the far vertex d of an edge's quad (a, b, c, d) onto the circle
//      through a, b, c (a co-circular tie), then `op >> 3` % 8 - 4 ulps;
//   3: the same onto the plane of a, b, c (a coplanar tie);
//   4: a vertex's coordinate moved by up to 15 ulps;
//   5: a vertex rounded onto the grid of eighths;
//   6: a vertex onto the midpoint of one of its edges' far ends, an ulp off
//      (near-collinear corners);
//   7: one coordinate of a vertex set to another's (axis-plane ties).
void edit(Bytes& in, HalfedgeMesh& mesh, std::vector<Vec3>& pos) {
  const std::uint8_t op = in.next();
  const std::size_t ne = mesh.num_edges(), nv = pos.size();
  const unsigned detail = op >> 3;
  auto edge_arg = [&] {
    const std::size_t hi = in.next();
    return delmesh::Edge(static_cast<std::uint32_t>((hi << 8 | in.next()) % ne));
  };
  auto vertex_arg = [&] {
    const std::size_t hi = in.next();
    return (hi << 8 | in.next()) % nv;
  };
  auto ulp_walk = [](double x, int steps) {
    for (; steps > 0; --steps) x = std::nextafter(x, HUGE_VAL);
    for (; steps < 0; ++steps) x = std::nextafter(x, -HUGE_VAL);
    return x;
  };
  switch (op & 7u) {
    case 0:
    case 1: {
      const delmesh::Edge e = edge_arg();
      if (mesh.can_flip(e)) mesh.flip(e);
      break;
    }
    case 2:
    case 3: {
      const delmesh::Edge e = edge_arg();
      if (mesh.is_boundary(e)) break;
      const delmesh::Halfedge h = HalfedgeMesh::halfedge(e, static_cast<int>(detail & 1u));
      const Vec3 a = pos[mesh.tail(h).idx()], b = pos[mesh.tip(h).idx()];
      const Vec3 c = pos[mesh.tip(mesh.next(h)).idx()];
      Vec3& d = pos[mesh.tip(mesh.next(HalfedgeMesh::twin(h))).idx()];
      const Vec3 n = (b - a).cross(c - a);
      if (!(n.squaredNorm() > 0) || !n.allFinite()) break;
      const Vec3 unit = n.normalized();
      Vec3 target = d - unit * unit.dot(d - a);  // onto the plane
      if ((op & 7u) == 2) {
        Vec3 centre;
        if (!circumcentre(a, b, c, centre)) break;
        const Vec3 out = target - centre;
        if (!(out.squaredNorm() > 0)) break;
        target = centre + out.normalized() * (a - centre).norm();
      }
      if (!target.allFinite()) break;
      d = target;
      d[detail % 3] = ulp_walk(d[detail % 3], static_cast<int>((detail >> 2) % 8) - 4);
      break;
    }
    case 4: {
      Vec3& p = pos[vertex_arg()];
      p[detail % 3] = ulp_walk(p[detail % 3], static_cast<int>(detail >> 2) % 8 * 2 - 7);
      break;
    }
    case 5: {
      Vec3& p = pos[vertex_arg()];
      for (int k = 0; k < 3; ++k) p[k] = std::round(8 * p[k]) / 8;
      break;
    }
    case 6: {
      const std::size_t v = vertex_arg();
      delmesh::Halfedge h = mesh.halfedge(delmesh::Vertex(static_cast<std::uint32_t>(v)));
      if (!h.is_valid()) break;
      for (unsigned k = detail % 4; k > 0; --k) h = mesh.rotate_cw(h);
      const delmesh::Halfedge g = mesh.next(h);  // tip(h) -> tip(g): an edge of a fan face
      if (mesh.is_boundary(h)) break;
      Vec3& p = pos[v];
      p = 0.5 * (pos[mesh.tip(h).idx()] + pos[mesh.tip(g).idx()]);
      p[detail % 3] = ulp_walk(p[detail % 3], (detail & 4u) ? 1 : -1);
      break;
    }
    default: {
      const std::size_t v = vertex_arg(), w = (v + 1 + detail) % nv;
      pos[v][detail % 3] = pos[w][detail % 3];
      break;
    }
  }
}

// Byte 0: bit 0 boundary keep, bit 1 bisector splits, bits 2-3 the mode
// (swap, preserve_geometry, a feature threshold, preserve_geometry with the
// shell rule), bit 4 two threads, bit 5 no pruning, bit 6 a tolerance (with
// preserve_geometry), bit 7 the intrinsic and Voronoi checks. Byte 1: bits
// 0-3 the threshold, (k - 8) / 7, or a small budget's size; bits 4-5 the
// budget: 4000 operations, 1 + k operations, k more vertices, 1 + k % 2
// passes; bit 6 parallel_swaps off.
delmesh::MakeDelaunayOptions options_from(std::uint8_t b, std::uint8_t c, std::size_t vertices) {
  delmesh::MakeDelaunayOptions o;
  o.boundary = (b & 1u) ? delmesh::BoundaryMode::keep : delmesh::BoundaryMode::split;
  o.boundary_split = (b & 2u) ? delmesh::BoundarySplit::bisector : delmesh::BoundarySplit::interval;
  const unsigned k = c & 15u;
  switch ((b >> 2) & 3u) {
    case 1:
      o.preserve_geometry = true;
      break;
    case 2:
      o.feature_threshold = static_cast<double>(static_cast<int>(k) - 8) / 7.0;
      break;
    case 3:
      o.preserve_geometry = true;
      o.split_rule = delmesh::SplitRule::shell;
      break;
    default:
      break;
  }
  if (b & 0x10u) o.threads = 2;
  if (b & 0x20u) o.prune = false;
  if ((b & 0x40u) && o.preserve_geometry) o.tolerance = std::ldexp(1.0, -static_cast<int>(4 + k));
  if (c & 0x40u) o.parallel_swaps = false;
  // Both final checks: the full scan with statistics, the certified edges'
  // re-test without.
  o.statistics = (c & 0x80u) != 0;
  // Small meshes: a bound that a converging run stays far from, and that keeps
  // each input fast; or a small budget, to exercise the stops.
  o.max_operations = 4000;
  switch ((c >> 4) & 3u) {
    case 1:
      o.max_operations = 1 + k;
      break;
    case 2:
      o.max_vertices = vertices + k;
      break;
    case 3:
      o.max_passes = 1 + static_cast<int>(k % 2);
      break;
    default:
      break;
  }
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
  if (size < 3) return 0;
  const std::uint8_t opts = in.next(), opts2 = in.next(), source = in.next();
  delmesh::IndexedMesh input;
  const bool raw = source >= 0xc0u;
  if (raw) {
    input = raw_mesh(in, source & 0x3fu);
  } else if (source & 0x80u) {
    if (!family_mesh(in, source & 0x7fu, input)) return 0;
  } else {
    input = grid_mesh(in, source);
  }
  HalfedgeMesh mesh;
  try {
    mesh = HalfedgeMesh::from_triangles(input.positions.size(), input.triangles);
  } catch (const delmesh::Error&) {
    if (!raw) bug("from_triangles refused a generated mesh");
    return 0;  // refused with a message: fine
  }
  if (!raw && mesh.num_edges() > 0) {
    while (in.left() > 0) edit(in, mesh, input.positions);
    input.triangles = mesh.triangles();
  }

  // To reproduce a finding with the CLI: the input mesh, as the target built it.
  if (const char* dump = std::getenv("DELMESH_FUZZ_DUMP")) {
    try {
      (void)delmesh::write_mesh(dump, input.positions, input.triangles);
    } catch (const delmesh::Error&) {
    }
  }
  if (!delmesh::validate(mesh).ok())
    bug("from_triangles (and flips) gave a mesh validate() refuses");

  delmesh::Positions pos(input.positions);
  const bool extra = (opts & 0x80u) != 0;
  if (extra) check_intrinsic(mesh, pos);
  const std::size_t n0 = pos.size(), f0 = mesh.num_faces();
  const long long chi0 = euler(mesh);
  const std::size_t loops0 = boundary_loops(mesh);
  delmesh::MakeDelaunayOptions opt = options_from(opts, opts2, n0);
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
  if (rep.status != delmesh::MakeDelaunayStatus::split_not_representable &&
      rep.unsplittable_reason != delmesh::UnsplittableReason::none)
    bug("a reason for a split that did not stop the run");
  switch (rep.status) {
    case delmesh::MakeDelaunayStatus::converged:
      if (!delmesh::check_delaunay(mesh, pos, opt.boundary).is_delaunay)
        bug("converged, but the independent check finds an edge not locally Delaunay");
      if (rep.nld_edges_remaining != 0) bug("converged, with NLD edges remaining");
      break;
    case delmesh::MakeDelaunayStatus::max_passes_reached:
      if (rep.passes < opt.max_passes) bug("max_passes_reached before max_passes");
      break;
    case delmesh::MakeDelaunayStatus::max_operations_reached:
      // Algorithm 1 counts a swap or a split as an operation (a 3-exposed
      // repair is three splits: count vertices); the geometry-preserving
      // runner also counts its pruning, which the report does not total.
      if (!rep.conforming && rep.swaps + rep.vertices_added < rep.max_operations)
        bug("max_operations_reached before max_operations");
      break;
    case delmesh::MakeDelaunayStatus::max_vertices_reached:
      break;
    case delmesh::MakeDelaunayStatus::split_not_representable:
      if (!rep.unsplittable[0].is_valid() || !rep.unsplittable[1].is_valid())
        bug("split_not_representable without the edge");
      if (rep.unsplittable_reason == delmesh::UnsplittableReason::none)
        bug("split_not_representable without a reason");
      break;
    default:
      bug("a status that is none of the documented ones");
  }
  if (mesh.num_vertices() > std::max(n0, rep.max_vertices)) bug("more vertices than max_vertices");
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
  if (opt.statistics && std::isfinite(slack)) {
    if (rep.area_after > rep.area_before + slack) bug("the area grew");
    if (opt.preserve_geometry && opt.tolerance == 0 && rep.area_after < rep.area_before - slack)
      bug("the geometry-preserving mode (no tolerance) lost area");
  }
  // The Voronoi diagram of a converged output: every point finite. (Not the
  // sum of the cell areas: on fuzzed meshes with vertices an ulp apart the
  // signed per-edge terms reach 1e12 and cancel only in exact arithmetic.)
  // Only where the bounding box is within 2^+-60: voronoi_diagram does not
  // scale its input, and its circumcentres (fourth powers of the
  // coordinates) overflow near 1e72 (a known finding: docs/reliability.md).
  const double diagonal = (hi - lo).norm();
  if (extra && rep.status == delmesh::MakeDelaunayStatus::converged && diagonal < 0x1p60 &&
      diagonal > 0x1p-60) {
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
