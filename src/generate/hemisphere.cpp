// hemisphere: the upper unit hemisphere as latitude rings around the pole.
//
// Ring k (k = 1 .. K-1) has 6k vertices at polar angle k * delta; the rim
// ring on z = 0 has as many vertices as ring K-1, rotated by half a step, and
// ring K-1 is only 0.3 rim edges above it. Every rim edge is then the base of
// a flat isosceles triangle whose apex angle is about 118 degrees: an obtuse
// angle opposite each boundary edge (Definition 4, Section 4.2.5).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultRings = 6;
constexpr double kDefaultNoise = 0.05;
constexpr double kRimGap = 0.3;  // in rim edge lengths

}  // namespace

IndexedMesh hemisphere(const GenerateOptions& options, Rng& rng) {
  int rings = or_default(options.resolution, kDefaultRings);
  if (options.target_faces > 0) {  // F ~ 6 K^2
    rings = std::max(
        2,
        static_cast<int>(std::lround(std::sqrt(static_cast<double>(options.target_faces) / 6.0))));
  }
  const double noise = or_default(options.noise, kDefaultNoise);
  const int rim_count = 6 * (rings - 1);
  const double gap = kRimGap * 2.0 * det_sin(kPi / rim_count);
  const double delta = (0.5 * kPi - gap) / (rings - 1);

  MeshBuilder mesh;
  const std::uint32_t pole = mesh.add_vertex({0.0, 0.0, 1.0});
  std::vector<Ring> ring_list;
  double offset = 0.0;
  for (int k = 1; k <= rings; ++k) {
    const bool rim = k == rings;
    const int count = rim ? rim_count : 6 * k;
    offset = rim ? offset + kPi / count : rng.uniform(0.0, kTwoPi / count);
    double sp, cp;
    if (rim) {
      sp = 1.0, cp = 0.0;
    } else {
      sin_cos(k * delta, sp, cp);
    }
    Ring ring;
    for (int j = 0; j < count; ++j) {
      const double angle = offset + j * (kTwoPi / count);
      double s, c;
      sin_cos(angle, s, c);
      ring.ids.push_back(mesh.add_vertex({sp * c, sp * s, cp}));
      ring.angles.push_back(angle);
    }
    ring_list.push_back(std::move(ring));
  }
  const Ring& first = ring_list.front();
  for (std::size_t j = 0; j < first.ids.size(); ++j) {
    mesh.add_triangle(pole, first.ids[j], first.ids[(j + 1) % first.ids.size()]);
  }
  // zipper() walks from its first ring towards its second with angles
  // counter-clockwise about that direction: here upwards (+z), from ring k+1
  // to ring k.
  for (std::size_t k = 0; k + 1 < ring_list.size(); ++k)
    zipper(mesh, ring_list[k + 1], ring_list[k]);

  const double amplitude = noise * std::min(delta, gap);
  for (P3& p : mesh.positions()) p = (1.0 + amplitude * clamped_normal(rng)) * p;
  return mesh.finish();
}

}  // namespace delmesh::gen
