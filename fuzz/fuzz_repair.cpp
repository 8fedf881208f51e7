// libFuzzer target: repair() on triangle and polygon soups the bytes build,
// then make_delaunay on what it returns.
//
// Input: byte 0 the repair options, byte 1 the source:
//   0x00-0x7f: a grid (byte 1 bit 0: flat or a height field; bit 1: closed,
//     a torus), bytes 2-3 the cells across and along (up to 8 x 8), byte 4 a
//     seed, then damage, 3 bytes each (damage());
//   0x80-0xff: raw: n = 3 + byte1 % 32 vertices of 3 bytes each (coordinates
//     on a coarse grid, so that duplicates, collinear corners and coplanar
//     faces are frequent), then faces: a size byte (3 + b % 6 corners) and
//     that many index bytes (mod n); faces of 4 or more corners are polygons.
// Contract (repair.h): repair throws nothing on this input (finite positions,
// indices in range, polygons well formed); its output has every index in
// range, HalfedgeMesh::from_triangles accepts it and validate() holds, no face
// has zero area (exact), vertex_origin and face_origin have one entry per
// output vertex and face and each names an input element, every vertex has
// its origin's exact coordinates (and, without compact, an input vertex keeps
// its index); unless no face is left (documented), make_delaunay accepts the output and ends,
// Delaunay by the independent check when it says converged.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/validate.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/repair/repair.h"

namespace {

using delmesh::Vec3;

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_repair: %s\n", what);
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

// A soup: positions and faces of 3 or more corners.
struct Soup {
  std::vector<Vec3> positions;
  std::vector<std::vector<std::uint32_t>> faces;
};

Soup grid_soup(Bytes& in, std::uint8_t source) {
  const bool height = (source & 1u) != 0, torus = (source & 2u) != 0;
  const std::size_t nx = std::max<std::size_t>(1 + in.next() % 8, torus ? 3 : 1);
  const std::size_t ny = std::max<std::size_t>(1 + in.next() % 8, torus ? 3 : 1);
  std::uint64_t state = in.next();
  auto rnd = [&state] {  // splitmix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  const std::size_t cols = torus ? nx : nx + 1, rows = torus ? ny : ny + 1;
  Soup s;
  constexpr double two_pi = 6.283185307179586;
  for (std::size_t j = 0; j < rows; ++j) {
    for (std::size_t i = 0; i < cols; ++i) {
      const double z = height ? static_cast<double>(rnd() % 4) / 8 : 0.0;
      if (torus) {
        const double t = two_pi * static_cast<double>(i) / static_cast<double>(nx);
        const double u = two_pi * static_cast<double>(j) / static_cast<double>(ny);
        const double r = 2 + (1 + z) * std::cos(u);
        s.positions.emplace_back(r * std::cos(t), r * std::sin(t), (1 + z) * std::sin(u));
      } else {
        s.positions.emplace_back(static_cast<double>(i), static_cast<double>(j), z);
      }
    }
  }
  auto at = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>((j % rows) * cols + i % cols);
  };
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (rnd() & 1u) {
        s.faces.push_back({a, b, c});
        s.faces.push_back({a, c, d});
      } else {
        s.faces.push_back({a, b, d});
        s.faces.push_back({b, c, d});
      }
    }
  }
  return s;
}

Soup raw_soup(Bytes& in, std::uint8_t source) {
  Soup s;
  const std::size_t n = 3 + source % 32;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = in.next(), y = in.next(), z = in.next();
    s.positions.emplace_back(static_cast<std::int8_t>(x) / 16.0, static_cast<std::int8_t>(y) / 16.0,
                             static_cast<std::int8_t>(z) / 16.0);
  }
  while (in.left() > 0 && s.faces.size() < 256) {
    const std::size_t k = 3 + in.next() % 6;
    std::vector<std::uint32_t> f;
    for (std::size_t c = 0; c < k; ++c) f.push_back(static_cast<std::uint32_t>(in.next() % n));
    s.faces.push_back(std::move(f));
  }
  return s;
}

// One damage of a soup. Byte `op`: bits 0-3 the kind, bits 4-7 its detail;
// then a face and a vertex byte (indices mod the counts).
void damage(Bytes& in, Soup& s) {
  const std::uint8_t op = in.next(), fb = in.next(), vb = in.next();
  if (s.faces.empty() || s.faces.size() > 400 || s.positions.size() > 400) return;
  const unsigned detail = op >> 4;
  const std::size_t fi = fb % s.faces.size();
  const auto v = static_cast<std::uint32_t>(vb % s.positions.size());
  auto& f = s.faces[fi];
  switch (op & 15u) {
    case 0:  // flipped
      std::reverse(f.begin(), f.end());
      break;
    case 1: {  // duplicated, rotated by `detail`, reversed if odd
      std::vector<std::uint32_t> g = f;
      std::rotate(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(detail % g.size()), g.end());
      if (detail & 8u) std::reverse(g.begin(), g.end());
      s.faces.push_back(std::move(g));
      break;
    }
    case 2: {  // merged with a neighbour across its edge `detail`: a quad (or polygon)
      const std::size_t k = detail % f.size();
      const std::uint32_t a = f[k], b = f[(k + 1) % f.size()];
      for (std::size_t gi = 0; gi < s.faces.size(); ++gi) {
        if (gi == fi) continue;
        auto& g = s.faces[gi];
        for (std::size_t m = 0; m < g.size(); ++m) {
          if (g[m] != b || g[(m + 1) % g.size()] != a) continue;
          // f = a b ..., g = b a rest: the merge is a (g's rest) b (f's rest).
          std::vector<std::uint32_t> merged{a};
          for (std::size_t q = 2; q < g.size(); ++q) merged.push_back(g[(m + q) % g.size()]);
          for (std::size_t q = 1; q < f.size(); ++q) merged.push_back(f[(k + q) % f.size()]);
          s.faces[fi] = std::move(merged);
          s.faces.erase(s.faces.begin() + static_cast<std::ptrdiff_t>(gi));
          return;
        }
      }
      break;
    }
    case 3: {  // a copy of a vertex (exact, or an ulp off) taking this face's corner: a seam
      Vec3 p = s.positions[f[detail % f.size()]];
      if (detail & 8u) p[detail % 3] = std::nextafter(p[detail % 3], HUGE_VAL);
      s.positions.push_back(p);
      f[detail % f.size()] = static_cast<std::uint32_t>(s.positions.size() - 1);
      break;
    }
    case 4:  // a repeated index
      f[detail % f.size()] = f[(detail / 4 + 1) % f.size()];
      break;
    case 5: {  // a corner moved onto the line of two others: zero area
      const std::size_t k = detail % f.size();
      const Vec3 a = s.positions[f[(k + 1) % f.size()]], b = s.positions[f[(k + 2) % f.size()]];
      s.positions[f[k]] = (detail & 4u) ? Vec3(0.5 * (a + b)) : Vec3(a + (a - b));
      break;
    }
    case 6:  // this face's corner replaced by vertex v: pinches and bow-ties
      f[detail % f.size()] = v;
      break;
    case 7: {  // a third (or fourth) face on an edge
      const std::size_t k = detail % f.size();
      s.faces.push_back({f[k], f[(k + 1) % f.size()], v});
      break;
    }
    case 8: {  // a polygon through random vertices (maybe non-planar, self-crossing)
      std::vector<std::uint32_t> g{v};
      for (unsigned q = 0; q < 3 + detail % 4; ++q)
        g.push_back(static_cast<std::uint32_t>((v + 1 + q * (1 + fb % 7)) % s.positions.size()));
      s.faces.push_back(std::move(g));
      break;
    }
    case 9:  // removed: a hole
      s.faces.erase(s.faces.begin() + static_cast<std::ptrdiff_t>(fi));
      break;
    case 10:  // vertex v moved onto the one this corner uses: a near-duplicate position
      s.positions[v] = s.positions[f[detail % f.size()]];
      if (detail & 8u) s.positions[v][detail % 3] = std::nextafter(s.positions[v][detail % 3], 0.0);
      break;
    case 11:  // a face swapped with the last one (polygons before triangles, and back)
      std::swap(f, s.faces.back());
      break;
    default:  // a corner of this face moved by a few ulps
      s.positions[f[detail % f.size()]][detail % 3] = std::nextafter(
          s.positions[f[detail % f.size()]][detail % 3], (detail & 4u) ? HUGE_VAL : -HUGE_VAL);
      break;
  }
}

delmesh::RepairOptions options_from(std::uint8_t b) {
  delmesh::RepairOptions o;
  switch (b & 3u) {
    case 1:
      o.weld_tolerance = -1;
      break;
    case 2:
      o.weld_tolerance = 1e-9;
      break;
    case 3:
      o.weld_tolerance = 0.01;
      break;
    default:
      break;
  }
  o.compact = (b & 4u) != 0;
  o.orient_outward = (b & 8u) == 0;
  o.min_component_faces = (b >> 4) & 3u;
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  if (size < 2) return 0;
  const std::uint8_t opts = in.next(), source = in.next();
  Soup soup;
  if (source & 0x80u) {
    soup = raw_soup(in, source);
  } else {
    soup = grid_soup(in, source);
    while (in.left() > 0) damage(in, soup);
  }
  // The soup as a reader gives it: triangles, and polygons as fans.
  delmesh::IndexedMesh input;
  input.positions = soup.positions;
  std::vector<delmesh::PolygonFan> polygons;
  for (const auto& f : soup.faces) {
    if (f.size() > 3)
      polygons.push_back({static_cast<std::uint32_t>(input.triangles.size()),
                          static_cast<std::uint32_t>(f.size())});
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      input.triangles.push_back({f[0], f[k], f[k + 1]});
  }
  const std::size_t n_in = input.positions.size(), faces_in = soup.faces.size();
  if (const char* dump = std::getenv("DELMESH_FUZZ_DUMP")) {
    try {  // the fans, as triangles: what the soup was, for a look in a viewer
      (void)delmesh::write_mesh(dump, input.positions, input.triangles);
    } catch (const delmesh::Error&) {
    }
  }

  const delmesh::RepairOptions ro = options_from(opts);
  delmesh::RepairResult r;
  try {
    r = delmesh::repair(input, polygons, {}, ro);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "fuzz_repair: %s\n", e.what());
    bug("repair threw on an input within its preconditions");
  }
  const delmesh::IndexedMesh& out = r.mesh;
  const delmesh::RepairReport& rep = r.report;
  const std::size_t nv = out.positions.size();
  for (const auto& t : out.triangles)
    for (const std::uint32_t i : t)
      if (i >= nv) bug("an output index is out of range");
  if (rep.vertex_origin.size() != nv) bug("vertex_origin does not have one entry per vertex");
  if (rep.face_origin.size() != out.triangles.size())
    bug("face_origin does not have one entry per face");
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t o = rep.vertex_origin[v];
    if (o >= n_in) bug("a vertex_origin entry names no input vertex");
    if (!ro.compact && v < n_in && o != v) bug("an input vertex lost its index");
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint64_t>(out.positions[v][k]) !=
          std::bit_cast<std::uint64_t>(input.positions[o][k]))
        bug("a vertex does not have its origin's exact coordinates");
  }
  for (const std::uint32_t o : rep.face_origin)
    if (o >= faces_in) bug("a face_origin entry names no input face");
  for (const auto& t : out.triangles)
    if (delmesh::collinear(out.positions[t[0]], out.positions[t[1]], out.positions[t[2]]))
      bug("an output face has zero area");

  if (out.triangles.empty()) return 0;  // nothing left: documented (repair.h)
  delmesh::HalfedgeMesh mesh;
  try {
    mesh = delmesh::HalfedgeMesh::from_triangles(nv, out.triangles);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "fuzz_repair: %s\n", e.what());
    bug("from_triangles refused repair's output");
  }
  if (!delmesh::validate(mesh).ok()) bug("repair's output fails validate()");

  delmesh::Positions pos(out.positions);
  delmesh::MakeDelaunayOptions mo;
  mo.max_operations = 4000;  // ends fast; a stop is a clean end
  mo.preserve_geometry = (opts & 0x40u) != 0;
  delmesh::MakeDelaunayReport md;
  try {
    md = delmesh::make_delaunay(mesh, pos, mo);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "fuzz_repair: %s\n", e.what());
    bug("make_delaunay refused repair's output");
  }
  if (md.converged() && !delmesh::check_delaunay(mesh, pos, mo.boundary).is_delaunay)
    bug("make_delaunay converged on repair's output, but the check disagrees");
  return 0;
}
