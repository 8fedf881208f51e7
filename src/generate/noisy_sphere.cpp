// noisy-sphere: a geodesic sphere (each icosahedron face cut into n^2
// triangles, projected to the unit sphere) with radial noise and leaning
// valence-three spikes.
//
// A spike replaces a face (a, b, c) by the fan (a, b, s), (b, c, s), (c, a, s)
// around a new vertex s raised above the face. Raised straight above the
// centroid, s never makes an edge NLD (the angles at b and c opposite [s, a]
// stay below pi/2), so s also leans away from a, past the edge bc, until the
// angles at b and c opposite [s, a] sum to clearly more than pi. The swap tet of
// [s, a] is then (s, a, b, c) with s of valence three: 3-exposed (Figure 7).
//
//            s       (above the face, leaning over bc)
//          / | \     (fan of three faces)
//         b--|--c
//          \ | /
//            a
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "delmesh/core/assert.h"
#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultFrequency = 8;
constexpr int kDefaultSpikes = 6;
constexpr double kDefaultNoise = 0.15;
constexpr double kIcosahedronEdge = 1.0514622242382672;  // on the unit sphere

struct Icosahedron {
  std::array<P3, 12> vertices;
  std::vector<std::array<int, 3>> faces;  // outward, counter-clockwise
};

Icosahedron icosahedron() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  Icosahedron ico;
  int k = 0;
  for (int s1 : {-1, 1}) {
    for (int s2 : {-1, 1}) {
      const double a = s1;
      const double b = s2 * phi;
      ico.vertices[static_cast<std::size_t>(k++)] = {0.0, a, b};
      ico.vertices[static_cast<std::size_t>(k++)] = {a, b, 0.0};
      ico.vertices[static_cast<std::size_t>(k++)] = {b, 0.0, a};
    }
  }
  // Faces: the triples at mutual distance 2 (the edge length before scaling).
  auto adjacent = [&](int i, int j) {
    const P3 d =
        ico.vertices[static_cast<std::size_t>(i)] - ico.vertices[static_cast<std::size_t>(j)];
    return std::abs(dot(d, d) - 4.0) < 1e-9;
  };
  for (int i = 0; i < 12; ++i) {
    for (int j = i + 1; j < 12; ++j) {
      for (int l = j + 1; l < 12; ++l) {
        if (!adjacent(i, j) || !adjacent(j, l) || !adjacent(i, l)) continue;
        const P3 a = ico.vertices[static_cast<std::size_t>(i)];
        const P3 b = ico.vertices[static_cast<std::size_t>(j)];
        const P3 c = ico.vertices[static_cast<std::size_t>(l)];
        if (dot(cross(b - a, c - a), a + b + c) > 0.0) {
          ico.faces.push_back({i, j, l});
        } else {
          ico.faces.push_back({i, l, j});
        }
      }
    }
  }
  DELMESH_ASSERT(ico.faces.size() == 20);
  for (P3& v : ico.vertices) v = normalized(v);
  return ico;
}

// Geodesic sphere of frequency n with shared vertices along icosahedron edges.
void geodesic_sphere(MeshBuilder& mesh, int n) {
  const Icosahedron ico = icosahedron();
  int edge_index[12][12];
  std::array<std::array<int, 2>, 30> edges{};
  int edge_count = 0;
  for (auto& row : edge_index) std::fill(std::begin(row), std::end(row), -1);
  for (const auto& f : ico.faces) {
    for (int k = 0; k < 3; ++k) {
      const int u =
          std::min(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]);
      const int v =
          std::max(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]);
      if (edge_index[u][v] < 0) {
        edges[static_cast<std::size_t>(edge_count)] = {u, v};
        edge_index[u][v] = edge_index[v][u] = edge_count++;
      }
    }
  }
  DELMESH_ASSERT(edge_count == 30);
  const std::size_t nn = static_cast<std::size_t>(n);
  const std::size_t interior = (nn - 1) * (nn >= 2 ? nn - 2 : 0) / 2;
  mesh.reserve(10 * nn * nn + 2, 20 * nn * nn);
  for (const P3& v : ico.vertices) mesh.add_vertex(v);
  const double inv_n = 1.0 / n;
  for (const auto& e : edges) {
    const P3 a = ico.vertices[static_cast<std::size_t>(e[0])];
    const P3 b = ico.vertices[static_cast<std::size_t>(e[1])];
    for (int k = 1; k < n; ++k) mesh.add_vertex(normalized(a + (k * inv_n) * (b - a)));
  }
  const std::uint32_t edge_base = 12;
  const std::uint32_t face_base = static_cast<std::uint32_t>(12 + 30 * (nn - 1));
  auto edge_vertex = [&](int u, int v, int k_from_u) -> std::uint32_t {
    const int e = edge_index[u][v];
    const int k = u < v ? k_from_u : n - k_from_u;
    return edge_base + static_cast<std::uint32_t>(e * (n - 1) + k - 1);
  };
  std::vector<std::uint32_t> grid((nn + 1) * (nn + 1));
  for (std::size_t f = 0; f < ico.faces.size(); ++f) {
    const auto& face = ico.faces[f];
    const int ia = face[0], ib = face[1], ic = face[2];
    const P3 pa = ico.vertices[static_cast<std::size_t>(ia)];
    const P3 pb = ico.vertices[static_cast<std::size_t>(ib)];
    const P3 pc = ico.vertices[static_cast<std::size_t>(ic)];
    std::uint32_t next_interior = face_base + static_cast<std::uint32_t>(f * interior);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        std::uint32_t id;
        if (i == 0 && j == 0) {
          id = static_cast<std::uint32_t>(ia);
        } else if (i == n) {
          id = static_cast<std::uint32_t>(ib);
        } else if (j == n) {
          id = static_cast<std::uint32_t>(ic);
        } else if (j == 0) {
          id = edge_vertex(ia, ib, i);
        } else if (i == 0) {
          id = edge_vertex(ia, ic, j);
        } else if (i + j == n) {
          id = edge_vertex(ib, ic, j);
        } else {
          id = next_interior++;
          [[maybe_unused]] const std::uint32_t added =
              mesh.add_vertex(normalized(pa + (i * inv_n) * (pb - pa) + (j * inv_n) * (pc - pa)));
          DELMESH_ASSERT(added == id);
        }
        grid[static_cast<std::size_t>(i) * (nn + 1) + static_cast<std::size_t>(j)] = id;
      }
    }
    auto at = [&](int i, int j) {
      return grid[static_cast<std::size_t>(i) * (nn + 1) + static_cast<std::size_t>(j)];
    };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        mesh.add_triangle(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j < n - 1) mesh.add_triangle(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  }
}

// Tries to raise a leaning spike on face t; false if no lean makes [s, a] NLD
// with a clear margin (never seen in practice).
bool add_spike(MeshBuilder& mesh, std::size_t t, Rng& rng) {
  Triangle face = mesh.triangles()[t];
  const std::size_t rot = static_cast<std::size_t>(rng.below(3));
  std::rotate(face.begin(), face.begin() + static_cast<std::ptrdiff_t>(rot), face.end());
  const P3 a = mesh.position(face[0]);
  const P3 b = mesh.position(face[1]);
  const P3 c = mesh.position(face[2]);
  const P3 normal = normalized(cross(b - a, c - a));
  const double edge = (distance(a, b) + distance(b, c) + distance(c, a)) / 3.0;
  const double height = edge * rng.uniform(0.8, 1.2);
  const P3 towards = 0.5 * (b + c) - a;  // from a to the midpoint of bc
  for (double lean = rng.uniform(1.6, 1.9); lean < 4.0; lean += 0.2) {
    const P3 s = a + lean * towards + height * normal;
    if (cot_at(b, a, s) + cot_at(c, a, s) < -0.15) {
      const std::uint32_t v = mesh.add_vertex(s);
      mesh.triangles()[t] = {face[0], face[1], v};
      mesh.add_triangle(face[1], face[2], v);
      mesh.add_triangle(face[2], face[0], v);
      return true;
    }
  }
  return false;
}

}  // namespace

IndexedMesh noisy_sphere(const GenerateOptions& options, Rng& rng) {
  int spikes = options.spikes >= 0 ? options.spikes : kDefaultSpikes;
  int n = or_default(options.resolution, kDefaultFrequency);
  if (options.target_faces > 0) {
    const double faces = static_cast<double>(options.target_faces) - 2.0 * spikes;
    n = std::max(1, static_cast<int>(std::lround(std::sqrt(std::max(faces, 20.0) / 20.0))));
  }
  const double noise = or_default(options.noise, kDefaultNoise);
  MeshBuilder mesh;
  geodesic_sphere(mesh, n);

  const double amplitude = noise * kIcosahedronEdge / n;
  for (P3& p : mesh.positions()) p = (1.0 + amplitude * clamped_normal(rng)) * p;

  // Spikes on vertex-disjoint faces, so that no two spikes share a corner.
  const std::size_t face_count = mesh.triangles().size();
  std::vector<char> used(mesh.positions().size(), 0);
  spikes = std::min<int>(spikes, static_cast<int>(face_count / 20 + 1));
  int placed = 0;
  for (int attempt = 0; placed < spikes && attempt < 100 * spikes; ++attempt) {
    const std::size_t t = static_cast<std::size_t>(rng.below(face_count));
    const Triangle f = mesh.triangles()[t];
    if (used[f[0]] || used[f[1]] || used[f[2]]) continue;
    if (!add_spike(mesh, t, rng)) continue;
    for (std::uint32_t v : f) used[v] = 1;
    ++placed;
  }
  return mesh.finish();
}

}  // namespace delmesh::gen
