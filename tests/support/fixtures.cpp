#include "support/fixtures.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

namespace delmesh::test {

MeshWithPositions build(const IndexedMesh& in) {
  MeshWithPositions r;
  r.mesh = HalfedgeMesh::from_triangles(in.positions.size(), in.triangles);
  r.positions = Positions(in.positions);
  return r;
}

IndexedMesh diamond(double h) {
  return {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, h, 0), Vec3(0, -h, 0)}, {{0, 1, 2}, {1, 0, 3}}};
}

IndexedMesh fan(int n) {
  IndexedMesh m;
  m.positions.push_back(Vec3::Zero());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    m.positions.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  for (int i = 0; i < n; ++i)
    m.triangles.push_back({0, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % n)});
  return m;
}

IndexedMesh regular_tetrahedron() {
  return {{Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)},
          {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}};
}

IndexedMesh flat_tetrahedron() {
  // Base triangle in z = 0 (CCW seen from above), apex barely above it.
  return {{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1.7, 0), Vec3(1, 0.6, 0.05)},
          {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}};
}

IndexedMesh spike() {
  // An octahedron whose face (0, 1, 2) is replaced by a tall valence-3 cone.
  IndexedMesh m;
  m.positions = {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0),
                 Vec3(0, 0, -1)};
  m.triangles = {{0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  // Face (0, 1, 2) is replaced by three faces around spike vertex 6.
  // The spike vertex sits beyond edge [1, 2] as seen from vertex 0, so both
  // angles opposite [0, 6] are obtuse; its opposing edge [1, 2] exists.
  const Vec3 c = (m.positions[0] + m.positions[1] + m.positions[2]) / 3.0;
  m.positions.push_back(m.positions[1] + m.positions[2] - m.positions[0] + 0.5 * c.normalized());
  m.triangles.push_back({0, 1, 6});
  m.triangles.push_back({1, 2, 6});
  m.triangles.push_back({2, 0, 6});
  return m;
}

IndexedMesh thin_slab() {
  // A closed triangular prism along x, length 10, thin cross-section.
  IndexedMesh m;
  const double w = 0.3, hgt = 0.05;
  const int n = 4;  // rings
  for (int i = 0; i < n; ++i) {
    const double x = 10.0 * i / (n - 1);
    m.positions.emplace_back(x, -w, 0.0);
    m.positions.emplace_back(x, w, 0.0);
    m.positions.emplace_back(x, 0.0, hgt);
  }
  auto id = [](int ring, int k) { return static_cast<std::uint32_t>(3 * ring + k); };
  for (int i = 0; i + 1 < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      m.triangles.push_back({id(i, k), id(i + 1, k1), id(i + 1, k)});
      m.triangles.push_back({id(i, k), id(i, k1), id(i + 1, k1)});
    }
  }
  m.triangles.push_back({id(0, 0), id(0, 2), id(0, 1)});
  m.triangles.push_back({id(n - 1, 0), id(n - 1, 1), id(n - 1, 2)});
  return m;
}

IndexedMesh obtuse_triangle() {
  return {{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1.5, 0.5, 0)}, {{0, 1, 2}}};
}

IndexedMesh cylinder_quad(double r, double l, double eps) {
  // u, v on a line parallel to the axis (distance l + eps); p, q on the
  // circle through the mid-height, symmetric, at chord length l.
  const double half_angle = 2 * std::asin(l / (4 * r));
  const double z = (l + eps) / 2;
  const Vec3 u(r, 0, -z), v(r, 0, z);
  const Vec3 p(r * std::cos(half_angle), r * std::sin(half_angle), 0);
  const Vec3 q(r * std::cos(half_angle), -r * std::sin(half_angle), 0);
  // Vertices 0 = u, 1 = v, 2 = p, 3 = q; faces share [u, v].
  return {{u, v, p, q}, {{0, 1, 2}, {1, 0, 3}}};
}

std::optional<std::filesystem::path> shared_dir() {
  if (const char* env = std::getenv("DELMESH_SHARED"); env && *env) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  const std::filesystem::path p(DELMESH_SHARED_DIR);
  if (std::filesystem::is_directory(p / "meshes")) return p;
  return std::nullopt;
}

}  // namespace delmesh::test
