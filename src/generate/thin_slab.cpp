// thin-slab: a long thin closed prism (a fin) sampled by its three long edges.
//
// Cross-section: B = (y 0, z -T/2) and C = (y 0, z +T/2) span the thickness T,
// A = (y W, 0) is the sharp edge. B and C are sampled at x = 0, 1, ..., n; A
// at 0, 1/2, 3/2, ..., n - 1/2, n. The walls AB and CA are strips between
// their lines, the wall BC a ladder whose rungs [B_k, C_k] cross the thickness,
// and the ends are triangles. Each interior edge [A_k, A_k+1] (length 1) has
// the apexes B_k and C_k at its midpoint, at distance ~W < 1/2, so both of its
// opposite angles are obtuse (NLD), and its opposing edge is the rung
// [B_k, C_k]: a 2-exposed swap tet (Figure 4a, sparse sampling of a thin part).
//
//   A:   0 ---- 1/2 ---------- 3/2 ---------- 5/2 ...
//   B,C: 0 ----------- 1 ------------- 2 ------- ...
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultSegments = 10;
constexpr double kDefaultNoise = 0.05;
constexpr double kThickness = 0.1;
constexpr double kWidth = 0.3;

// Strip between two open polylines, merged by x.
void strip(MeshBuilder& mesh, const std::vector<std::uint32_t>& p,
           const std::vector<std::uint32_t>& q) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i + 1 < p.size() || j + 1 < q.size()) {
    bool advance_p;
    if (i + 1 == p.size()) {
      advance_p = false;
    } else if (j + 1 == q.size()) {
      advance_p = true;
    } else {
      advance_p = mesh.position(p[i + 1]).x <= mesh.position(q[j + 1]).x;
    }
    if (advance_p) {
      mesh.add_triangle(p[i], p[i + 1], q[j]);
      ++i;
    } else {
      mesh.add_triangle(p[i], q[j + 1], q[j]);
      ++j;
    }
  }
}

}  // namespace

IndexedMesh thin_slab(const GenerateOptions& options, Rng& rng) {
  int n = or_default(options.resolution, kDefaultSegments);
  if (options.target_faces > 0) {
    n = std::max(
        2, static_cast<int>(std::lround((static_cast<double>(options.target_faces) - 4.0) / 6.0)));
  }
  const double noise = or_default(options.noise, kDefaultNoise);
  const double length = n;
  MeshBuilder mesh;
  std::vector<std::uint32_t> a_line, b_line, c_line;
  for (int k = 0; k <= n; ++k) {
    b_line.push_back(mesh.add_vertex({static_cast<double>(k), 0.0, -0.5 * kThickness}));
    c_line.push_back(mesh.add_vertex({static_cast<double>(k), 0.0, 0.5 * kThickness}));
  }
  a_line.push_back(mesh.add_vertex({0.0, kWidth, 0.0}));
  for (int k = 0; k < n; ++k) a_line.push_back(mesh.add_vertex({k + 0.5, kWidth, 0.0}));
  a_line.push_back(mesh.add_vertex({length, kWidth, 0.0}));

  for (std::size_t k = 0; k + 1 < b_line.size(); ++k) {
    const std::uint32_t b0 = b_line[k], b1 = b_line[k + 1];
    const std::uint32_t c0 = c_line[k], c1 = c_line[k + 1];
    if (rng.below(2) == 0) {
      mesh.add_triangle(b0, b1, c1);
      mesh.add_triangle(b0, c1, c0);
    } else {
      mesh.add_triangle(b0, b1, c0);
      mesh.add_triangle(b1, c1, c0);
    }
  }
  strip(mesh, b_line, a_line);
  strip(mesh, c_line, a_line);
  mesh.add_triangle(a_line.front(), b_line.front(), c_line.front());
  mesh.add_triangle(a_line.back(), b_line.back(), c_line.back());

  // The slab is convex: orient every face away from the axis through the
  // centroid of the cross-section (exact positions, before the noise).
  for (Triangle& t : mesh.triangles()) {
    const P3 p0 = mesh.position(t[0]), p1 = mesh.position(t[1]), p2 = mesh.position(t[2]);
    const P3 centre = (1.0 / 3.0) * (p0 + p1 + p2);
    const P3 axis{std::clamp(centre.x, 0.25, length - 0.25), kWidth / 3.0, 0.0};
    if (dot(cross(p1 - p0, p2 - p0), centre - axis) < 0.0) std::swap(t[1], t[2]);
  }
  const double amplitude = noise * kThickness;
  for (P3& p : mesh.positions()) p = p + jitter(rng, amplitude);
  return mesh.finish();
}

}  // namespace delmesh::gen
