// Textured meshes (UV charts with seams) and attributes for any mesh. Same
// arithmetic rules as the families (det_math.h): no libm but sqrt.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh {
namespace {

using gen::P3;

P3 at(const IndexedMesh& m, std::uint32_t v) {
  const Vec3& p = m.positions[v];
  return {p.x(), p.y(), p.z()};
}

// Corner texcoords from a table of (u, v) rows.
CornerAttribute texcoord_attribute() {
  CornerAttribute a;
  a.name = "texcoord";
  a.kind = AttributeKind::texcoord;
  a.channels = {"u", "v"};
  return a;
}

std::uint32_t add_uv(CornerAttribute& a, double u, double v) {
  a.values.push_back(u);
  a.values.push_back(v);
  return static_cast<std::uint32_t>(a.values.size() / 2 - 1);
}

// A quad's two triangles (indices into its four corners, in order), split
// along a random diagonal.
using QuadSplit = std::array<std::array<int, 3>, 2>;
QuadSplit random_split(gen::Rng& rng) {
  return rng.uniform() < 0.5 ? QuadSplit{{{0, 1, 2}, {0, 2, 3}}} : QuadSplit{{{0, 1, 3}, {1, 2, 3}}};
}

int resolution(const char* name, int value, int fallback, int minimum) {
  if (value == 0) return fallback;
  if (value < minimum || value > 4096)
    throw InputError(fmt::format("generate {}: resolutions must be in [{}, 4096], got {}", name,
                                 minimum, value));
  return value;
}

TexturedMesh uv_sphere(const GenerateOptions& o, gen::Rng& rng) {
  const int bands = resolution("uv-sphere", o.resolution, 12, 3);
  const int sectors = resolution("uv-sphere", o.resolution2, 24, 3);
  const double amplitude = gen::or_default(o.noise, 0.05) * gen::kPi / bands;
  gen::MeshBuilder b;
  CornerAttribute uv = texcoord_attribute();
  std::vector<std::array<std::uint32_t, 3>> corners;
  auto radius = [&]() { return 1.0 + amplitude * gen::clamped_normal(rng); };
  const std::uint32_t north = b.add_vertex({0, 0, radius()});
  std::vector<std::uint32_t> ring;  // ring i (1..bands-1), sector j: ring[(i-1)*sectors + j]
  for (int i = 1; i < bands; ++i) {
    double st = 0, ct = 0;
    gen::sin_cos(gen::kPi * i / bands, st, ct);
    for (int j = 0; j < sectors; ++j) {
      double sp = 0, cp = 0;
      gen::sin_cos(gen::kTwoPi * j / sectors, sp, cp);
      ring.push_back(b.add_vertex(radius() * P3{st * cp, st * sp, ct}));
    }
  }
  const std::uint32_t south = b.add_vertex({0, 0, -radius()});
  // UV entries of the ring vertices, j = 0..sectors (j = sectors: the seam's
  // other side).
  std::vector<std::uint32_t> entry;
  for (int i = 1; i < bands; ++i)
    for (int j = 0; j <= sectors; ++j)
      entry.push_back(add_uv(uv, static_cast<double>(j) / sectors,
                             1.0 - static_cast<double>(i) / bands));
  auto vid = [&](int i, int j) { return ring[(i - 1) * sectors + (j % sectors)]; };
  auto eid = [&](int i, int j) { return entry[(i - 1) * (sectors + 1) + j]; };
  auto face = [&](std::uint32_t a, std::uint32_t c, std::uint32_t d, std::uint32_t ea,
                  std::uint32_t ec, std::uint32_t ed) {
    b.add_triangle(a, c, d);
    corners.push_back({ea, ec, ed});
  };
  for (int j = 0; j < sectors; ++j) {
    const double mid = (j + 0.5) / sectors;
    face(north, vid(1, j), vid(1, j + 1), add_uv(uv, mid, 1.0), eid(1, j), eid(1, j + 1));
  }
  for (int i = 1; i + 1 < bands; ++i) {
    for (int j = 0; j < sectors; ++j) {
      // (i, j) -> (i+1, j) -> (i+1, j+1) -> (i, j+1) turns counter-clockwise
      // seen from outside.
      const std::array<std::uint32_t, 4> v{vid(i, j), vid(i + 1, j), vid(i + 1, j + 1),
                                           vid(i, j + 1)};
      const std::array<std::uint32_t, 4> e{eid(i, j), eid(i + 1, j), eid(i + 1, j + 1),
                                           eid(i, j + 1)};
      for (const auto& t : random_split(rng))
        face(v[t[0]], v[t[1]], v[t[2]], e[t[0]], e[t[1]], e[t[2]]);
    }
  }
  for (int j = 0; j < sectors; ++j) {
    const double mid = (j + 0.5) / sectors;
    face(south, vid(bands - 1, j + 1), vid(bands - 1, j), add_uv(uv, mid, 0.0),
         eid(bands - 1, j + 1), eid(bands - 1, j));
  }
  uv.corners = std::move(corners);
  TexturedMesh out;
  out.mesh = b.finish();
  out.attributes.corner.push_back(std::move(uv));
  return out;
}

TexturedMesh uv_torus(const GenerateOptions& o, gen::Rng& rng) {
  const int major = resolution("uv-torus", o.resolution, 32, 3);
  const int minor = resolution("uv-torus", o.resolution2, 12, 3);
  const double big = 1.0, small = 0.4;
  double s1 = 0, c1 = 0;
  gen::sin_cos(gen::kTwoPi / minor, s1, c1);
  const double amplitude = gen::or_default(o.noise, 0.05) * small * gen::distance({1, 0, 0}, {c1, s1, 0});
  gen::MeshBuilder b;
  for (int i = 0; i < major; ++i) {
    double su = 0, cu = 0;
    gen::sin_cos(gen::kTwoPi * i / major, su, cu);
    for (int j = 0; j < minor; ++j) {
      double sv = 0, cv = 0;
      gen::sin_cos(gen::kTwoPi * j / minor, sv, cv);
      const double rho = big + small * cv;
      b.add_vertex(P3{rho * cu, rho * su, small * sv} + gen::jitter(rng, amplitude));
    }
  }
  CornerAttribute uv = texcoord_attribute();
  for (int i = 0; i <= major; ++i)
    for (int j = 0; j <= minor; ++j)
      add_uv(uv, static_cast<double>(i) / major, static_cast<double>(j) / minor);
  auto vid = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % major) * minor + (j % minor));
  };
  auto eid = [&](int i, int j) { return static_cast<std::uint32_t>(i * (minor + 1) + j); };
  std::vector<std::array<std::uint32_t, 3>> corners;
  for (int i = 0; i < major; ++i) {
    for (int j = 0; j < minor; ++j) {
      // +u then +v: counter-clockwise about the outward normal.
      const std::array<int, 4> di{0, 1, 1, 0}, dj{0, 0, 1, 1};
      std::array<std::uint32_t, 4> v{}, e{};
      for (int k = 0; k < 4; ++k) {
        v[k] = vid(i + di[k], j + dj[k]);
        e[k] = eid(i + di[k], j + dj[k]);
      }
      for (const auto& t : random_split(rng)) {
        b.add_triangle(v[t[0]], v[t[1]], v[t[2]]);
        corners.push_back({e[t[0]], e[t[1]], e[t[2]]});
      }
    }
  }
  uv.corners = std::move(corners);
  TexturedMesh out;
  out.mesh = b.finish();
  out.attributes.corner.push_back(std::move(uv));
  return out;
}

TexturedMesh cube(const GenerateOptions& o, gen::Rng& rng) {
  const int n = resolution("cube", o.resolution, 4, 1);
  const double amplitude = gen::or_default(o.noise, 0.3);
  if (amplitude >= 0.5) throw InputError("generate cube: noise must be below 0.5");
  // Vertices by lattice point (0..n per axis, on the surface); a coordinate
  // strictly inside (0, n) is jittered, so points stay on their sides, edges
  // and corners.
  const std::size_t m = static_cast<std::size_t>(n) + 1;
  std::vector<std::uint32_t> id(m * m * m, 0xffffffffu);
  gen::MeshBuilder b;
  auto vertex = [&](std::array<int, 3> l) {
    std::uint32_t& slot = id[(l[0] * m + l[1]) * m + l[2]];
    if (slot == 0xffffffffu) {
      std::array<double, 3> x{};
      for (int k = 0; k < 3; ++k) {
        const double jit = l[k] > 0 && l[k] < n ? rng.uniform(-amplitude, amplitude) : 0.0;
        x[k] = -1.0 + 2.0 * (l[k] + jit) / n;
      }
      slot = b.add_vertex({x[0], x[1], x[2]});
    }
    return slot;
  };
  CornerAttribute uv = texcoord_attribute();
  std::vector<std::array<std::uint32_t, 3>> corners;
  std::vector<std::uint32_t> material;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = 0; sign < 2; ++sign) {
      const int side = 2 * axis + sign;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;  // e_a1 x e_a2 = e_axis
      const double col = side % 3, row = side / 3;
      std::vector<std::uint32_t> entry_of(b.positions().size(), 0xffffffffu);
      auto entry = [&](std::uint32_t v) {
        if (v >= entry_of.size()) entry_of.resize(v + 1, 0xffffffffu);
        if (entry_of[v] == 0xffffffffu) {
          const P3& p = b.position(v);
          const std::array<double, 3> x{p.x, p.y, p.z};
          entry_of[v] = add_uv(uv, (col + 0.05 + 0.45 * (x[a1] + 1)) / 3,
                               (row + 0.05 + 0.45 * (x[a2] + 1)) / 2);
        }
        return entry_of[v];
      };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          std::array<std::uint32_t, 4> v{};
          const std::array<int, 4> di{0, 1, 1, 0}, dj{0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> l{};
            l[axis] = sign ? n : 0;
            l[a1] = i + di[k];
            l[a2] = j + dj[k];
            v[k] = vertex(l);
          }
          // Counter-clockwise about +e_axis; reversed on the negative side.
          if (!sign) std::swap(v[1], v[3]);
          for (const auto& t : random_split(rng)) {
            b.add_triangle(v[t[0]], v[t[1]], v[t[2]]);
            corners.push_back({entry(v[t[0]]), entry(v[t[1]]), entry(v[t[2]])});
            material.push_back(static_cast<std::uint32_t>(axis));
          }
        }
      }
    }
  }
  uv.corners = std::move(corners);
  TexturedMesh out;
  out.mesh = b.finish();
  out.attributes.corner.push_back(std::move(uv));
  out.attributes.materials = {"x", "y", "z"};
  out.attributes.face_material = std::move(material);
  return out;
}

}  // namespace

const char* to_string(TexturedFamily family) {
  switch (family) {
    case TexturedFamily::uv_sphere: return "uv-sphere";
    case TexturedFamily::uv_torus: return "uv-torus";
    case TexturedFamily::cube: return "cube";
  }
  return "unknown";
}

TexturedMesh generate_textured(TexturedFamily family, const GenerateOptions& options) {
  if (!std::isfinite(options.noise) || options.noise > 1.0)
    throw InputError(fmt::format("generate {}: noise must be finite and at most 1",
                                 to_string(family)));
  // Streams apart from generate()'s (family + 1 <= 8).
  gen::Rng rng(options.seed, 100 + static_cast<std::uint64_t>(family));
  TexturedMesh out;
  switch (family) {
    case TexturedFamily::uv_sphere: out = uv_sphere(options, rng); break;
    case TexturedFamily::uv_torus: out = uv_torus(options, rng); break;
    case TexturedFamily::cube: out = cube(options, rng); break;
  }
  MeshAttributes more = generate_attributes(out.mesh, {.texcoords = false});
  out.attributes.vertex = std::move(more.vertex);
  return out;
}

MeshAttributes generate_attributes(const IndexedMesh& mesh, const AttributeOptions& options) {
  MeshAttributes out;
  const std::size_t nv = mesh.positions.size();
  P3 lo{}, hi{};
  for (std::size_t v = 0; v < nv; ++v) {
    const P3 p = at(mesh, static_cast<std::uint32_t>(v));
    if (v == 0) lo = hi = p;
    lo = {std::fmin(lo.x, p.x), std::fmin(lo.y, p.y), std::fmin(lo.z, p.z)};
    hi = {std::fmax(hi.x, p.x), std::fmax(hi.y, p.y), std::fmax(hi.z, p.z)};
  }
  const std::array<double, 3> low{lo.x, lo.y, lo.z};
  std::array<double, 3> size{hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  for (double& s : size) s = s > 0 ? s : 1.0;
  std::vector<P3> normal(nv);
  std::vector<int> chart(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const P3 a = at(mesh, t[0]);
    const P3 n = gen::cross(at(mesh, t[1]) - a, at(mesh, t[2]) - a);  // twice the area
    for (const std::uint32_t v : t) normal[v] = normal[v] + n;
    const std::array<double, 3> c{n.x, n.y, n.z};
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(c[k]) > std::fabs(c[axis])) axis = k;
    chart[f] = 2 * axis + (c[axis] > 0 ? 1 : 0);
  }
  if (options.texcoords) {
    CornerAttribute uv = texcoord_attribute();
    std::vector<std::array<std::uint32_t, 6>> entry(nv);
    for (auto& e : entry) e.fill(0xffffffffu);
    uv.corners.resize(mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const int side = chart[f], axis = side / 2;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const double col = side % 3, row = side / 3;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh.triangles[f][k];
        std::uint32_t& slot = entry[v][side];
        if (slot == 0xffffffffu) {
          const P3 p = at(mesh, v);
          const std::array<double, 3> x{p.x, p.y, p.z};
          slot = add_uv(uv, (col + 0.05 + 0.9 * (x[a1] - low[a1]) / size[a1]) / 3,
                        (row + 0.05 + 0.9 * (x[a2] - low[a2]) / size[a2]) / 2);
        }
        uv.corners[f][k] = slot;
      }
    }
    out.corner.push_back(std::move(uv));
  }
  if (options.normals) {
    VertexAttribute a;
    a.name = "normal";
    a.kind = AttributeKind::normal;
    a.channels = {"nx", "ny", "nz"};
    a.values.reserve(3 * nv);
    for (const P3& n : normal) {
      const double len = gen::norm(n);
      const P3 u = len > 0 ? (1.0 / len) * n : P3{0, 0, 1};
      a.values.insert(a.values.end(), {u.x, u.y, u.z});
    }
    out.vertex.push_back(std::move(a));
  }
  if (options.colors) {
    VertexAttribute a;
    a.name = "color";
    a.kind = AttributeKind::color;
    a.channels = {"red", "green", "blue"};
    a.type = ScalarType::uint8;
    a.values.reserve(3 * nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const P3 p = at(mesh, static_cast<std::uint32_t>(v));
      const std::array<double, 3> x{(p.x - low[0]) / size[0], (p.y - low[1]) / size[1],
                                    (p.z - low[2]) / size[2]};
      for (int k = 0; k < 3; ++k) {
        const double s = gen::det_sin(gen::kTwoPi * (x[k] + 0.5 * x[(k + 1) % 3]) + k);
        a.values.push_back(std::round(127.5 + 127.5 * s));
      }
    }
    out.vertex.push_back(std::move(a));
  }
  return out;
}

}  // namespace delmesh
