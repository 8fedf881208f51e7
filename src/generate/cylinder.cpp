// cylinder: the open cylinder of Figure 1 (Section 4.1).
//
// Rings k = 0 .. R-1 of M vertices on the unit cylinder, ring k rotated by
// (k mod 2) / 2 sectors. Around each interior ring edge [p, q] the vertices u
// (ring k-1) and v (ring k+1) between them form a diamond p u q v whose
// diagonals are near-equal: the ring spacing h is 10 % more than the chord to
// the neighbouring ring's vertex. Each diamond is triangulated with its axial
// diagonal [u, v], the longer one, whose opposite angles (at p and q) then
// exceed pi/2 each: NLD in the mesh, although it is the geodesically shorter
// choice. The two boundary rings keep their edges.
//
//        v          ring k+1
//      / | \        (axial edge u-v)
//     p  |  q       ring k   (no edge p-q)
//      \ | /
//        u          ring k-1
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultRings = 8;
constexpr int kDefaultSectors = 16;
constexpr double kDefaultNoise = 0.01;
constexpr double kExcess = 0.1;  // |u v| / |p q| - 1 in the planar sense

}  // namespace

IndexedMesh cylinder(const GenerateOptions& options, Rng& rng) {
  int rings = or_default(options.resolution, kDefaultRings);
  int sectors = or_default(options.resolution2, kDefaultSectors);
  if (options.target_faces > 0) {  // F = 2 M (R - 1)
    const double half = static_cast<double>(options.target_faces) / 2.0;
    sectors = std::max(3, static_cast<int>(std::lround(std::sqrt(half))));
    rings = std::max(3, static_cast<int>(std::lround(half / sectors)) + 1);
  }
  const double noise = or_default(options.noise, kDefaultNoise);
  const double sector = kTwoPi / sectors;
  const double chord = 2.0 * det_sin(sector / 4.0);  // p to the vertex between p and q
  const double spacing = (1.0 + kExcess) * chord;
  const double amplitude = noise * chord;

  MeshBuilder mesh;
  mesh.reserve(static_cast<std::size_t>(rings) * static_cast<std::size_t>(sectors),
               2 * static_cast<std::size_t>(rings) * static_cast<std::size_t>(sectors));
  auto id = [&](int k, int j) {
    return static_cast<std::uint32_t>(k * sectors + ((j % sectors) + sectors) % sectors);
  };
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < sectors; ++j) {
      double s, c;
      sin_cos((j + 0.5 * (k % 2)) * sector, s, c);
      mesh.add_vertex(P3{c, s, k * spacing} + jitter(rng, amplitude));
    }
  }
  // The vertex of ring k +- 1 between (k, j) and (k, j + 1).
  auto between = [&](int k, int j) { return k % 2 == 0 ? j : j + 1; };
  for (int j = 0; j < sectors; ++j) {
    mesh.add_triangle(id(0, j), id(0, j + 1), id(1, between(0, j)));
    const int top = rings - 1;
    mesh.add_triangle(id(top, j + 1), id(top, j), id(top - 1, between(top, j)));
  }
  for (int k = 1; k + 1 < rings; ++k) {
    for (int j = 0; j < sectors; ++j) {
      const std::uint32_t p = id(k, j), q = id(k, j + 1);
      const std::uint32_t u = id(k - 1, between(k, j)), v = id(k + 1, between(k, j));
      mesh.add_triangle(u, v, p);
      mesh.add_triangle(v, u, q);
    }
  }
  return mesh.finish();
}

}  // namespace delmesh::gen
