// tetrahedron: an irregular, flattened tetrahedron with an NLD edge.
//
// The apex d sits low over the base triangle (a, b, c), near the edge ab, so
// the angle adb is wide: the angles opposite [a, b] (at c and at d) sum to
// clearly more than pi. Every edge's opposing edge is in the mesh and all four
// faces of the swap tet are mesh faces: the 4-exposed case (Section 4.2.4).
//
//          c
//         / \       d above the base, close to ab
//        /   \      (seen from above)
//       /  d  \     the angle adb is wide
//      a-------b
#include <array>
#include <cstdint>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {

namespace {
constexpr double kDefaultNoise = 0.1;
}  // namespace

IndexedMesh tetrahedron(const GenerateOptions& options, Rng& rng) {
  const double noise = or_default(options.noise, kDefaultNoise);
  const double amplitude = 2.0 * noise;  // the base edge ab has length ~2
  for (;;) {
    // One draw per statement: operands of + are evaluated in unspecified order.
    const P3 a = P3{-1.0, 0.0, 0.0} + jitter(rng, 0.5 * amplitude);
    const P3 b = P3{1.0, 0.0, 0.0} + jitter(rng, 0.5 * amplitude);
    P3 c{rng.uniform(-0.4, 0.4), rng.uniform(1.0, 1.5), 0.0};  // braced lists run left to right
    c = c + jitter(rng, 0.5 * amplitude);
    const P3 mid = 0.5 * (a + b);
    const double along = rng.uniform(0.15, 0.35);
    const double height = rng.uniform(0.08, 0.2);
    const P3 d = mid + along * (c - mid) + P3{0.0, 0.0, height} + jitter(rng, 0.1 * amplitude);
    // Opposite angles of [a, b]: at c (face abc) and d (face abd).
    if (cot_at(c, a, b) + cot_at(d, a, b) > -0.3) continue;
    std::array<P3, 4> p{a, b, c, d};
    MeshBuilder mesh;
    for (const P3& q : p) mesh.add_vertex(q);
    // Outward for positive orientation det(b - a, c - a, d - a).
    const bool positive = dot(cross(b - a, c - a), d - a) > 0.0;
    const std::array<std::array<std::uint32_t, 3>, 4> faces{
        {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
    for (const auto& f : faces) {
      if (positive) {
        mesh.add_triangle(f[0], f[1], f[2]);
      } else {
        mesh.add_triangle(f[0], f[2], f[1]);
      }
    }
    return mesh.finish();
  }
}

}  // namespace delmesh::gen
