#include "support/fixtures.h"

#include <cmath>
#include <cstdint>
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

IndexedMesh double_fan(int n) {
  IndexedMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double r = 1.0 + 0.3 * std::fmod(i * (std::numbers::phi - 1.0), 1.0);
    m.positions.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
  }
  m.positions.emplace_back(0.1, 0.0, 0.001);
  m.positions.emplace_back(0.0, 0.1, -0.001);
  const auto u = [](int i) { return static_cast<std::uint32_t>(i); };
  for (int i = 0; i < n; ++i) m.triangles.push_back({u(i), u((i + 1) % n), u(n)});
  for (int i = 0; i < n; ++i) m.triangles.push_back({u((i + 1) % n), u(i), u(n + 1)});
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

namespace {

// Circumcentre of triangle (a, b, c) in its plane.
Vec3 circumcentre(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, n = ab.cross(ac);
  return a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) /
                 (2.0 * n.squaredNorm());
}

}  // namespace

IndexedMesh thin_slab() {
  // A closed, thin triangular tube along x with three strands: A on the x axis
  // at even x, B and C at odd x, close to A (distance about 0.32 for edges of
  // length 2). Every edge [a_i, a_i+1] sees b_i and c_i under obtuse angles
  // (NLD), and its opposing edge [b_i, c_i] is a rung of the B-C strip whose
  // faces contain neither a_i nor a_i+1: a 2-exposed swap tet (Figure 4a).
  // Each end loop (a, b, c) is closed by three faces around a cap vertex
  // above the loop's circumcentre, so the cap's edges are locally Delaunay.
  IndexedMesh m;
  constexpr int n = 4;  // segments of strand A
  const double w = 0.3, hgt = 0.1;
  auto a = [](int i) { return static_cast<std::uint32_t>(i); };
  auto b = [](int j) { return static_cast<std::uint32_t>(n + 1 + j); };
  auto c = [](int j) { return static_cast<std::uint32_t>(2 * n + 1 + j); };
  const auto s = static_cast<std::uint32_t>(3 * n + 1), t = s + 1;
  for (int i = 0; i <= n; ++i) m.positions.emplace_back(2.0 * i, 0.0, 0.0);
  for (int j = 0; j < n; ++j) m.positions.emplace_back(2.0 * j + 1, -w, hgt);
  for (int j = 0; j < n; ++j) m.positions.emplace_back(2.0 * j + 1, w, hgt);
  auto cap_vertex = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
    const Vec3 &pi = m.positions[i], &pj = m.positions[j], &pk = m.positions[k];
    return Vec3(circumcentre(pi, pj, pk) + 0.2 * (pj - pi).cross(pk - pi).normalized());
  };
  const Vec3 cap_s = cap_vertex(a(0), b(0), c(0));
  const Vec3 cap_t = cap_vertex(a(n), c(n - 1), b(n - 1));
  m.positions.push_back(cap_s);
  m.positions.push_back(cap_t);
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({a(i), a(i + 1), b(i)});  // A-B strip
    m.triangles.push_back({a(i + 1), a(i), c(i)});  // C-A strip
  }
  for (int j = 0; j + 1 < n; ++j) {
    m.triangles.push_back({b(j + 1), b(j), a(j + 1)});
    m.triangles.push_back({c(j), c(j + 1), a(j + 1)});
    m.triangles.push_back({b(j), b(j + 1), c(j + 1)});  // B-C strip
    m.triangles.push_back({b(j), c(j + 1), c(j)});
  }
  m.triangles.push_back({a(0), b(0), s});
  m.triangles.push_back({b(0), c(0), s});
  m.triangles.push_back({c(0), a(0), s});
  m.triangles.push_back({a(n), c(n - 1), t});
  m.triangles.push_back({c(n - 1), b(n - 1), t});
  m.triangles.push_back({b(n - 1), a(n), t});
  return m;
}

IndexedMesh obtuse_triangle() {
  return {{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1.5, 0.5, 0)}, {{0, 1, 2}}};
}

IndexedMesh collinear_strip(int n, double lift) {
  IndexedMesh m;
  for (int i = 0; i <= n; ++i) m.positions.emplace_back(i, 0, 0);
  for (int i = 0; i < n; ++i) m.positions.emplace_back(i + 0.5, lift, 0);
  const auto b = [](int i) { return static_cast<std::uint32_t>(i); };
  const auto t = [n](int i) { return static_cast<std::uint32_t>(n + 1 + i); };
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({b(i), b(i + 1), t(i)});
    if (i + 1 < n) m.triangles.push_back({t(i), b(i + 1), t(i + 1)});
  }
  return m;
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

IndexedMesh folded_diamond(double h, double lift) {
  return {{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, h, lift), Vec3(0, -h, lift)},
          {{0, 1, 2}, {1, 0, 3}}};
}

IndexedMesh obtuse_isosceles_triangle() {
  return {{Vec3(-2, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}}};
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
