// torus-knot: the (2,3) torus knot (trefoil) swept by a coarse tube.
//
// The tube is a sequence of rings along the knot, each a polygon in the plane
// normal to the curve, framed by the normal of the torus the knot lies on (a
// smooth frame that closes up exactly). Consecutive rings are staggered by
// about half a side, and every quad is split along its longer diagonal, which
// is the one that is not locally Delaunay (Figure 1's observation): about a
// third of the edges are NLD.
//
// A few "necks" model the thin, sparsely sampled structures that give the
// paper's coarse knot its 2-exposed swap tets (Section 4.2.4, Figure 4a): the
// tube narrows and is sampled by three vertices per ring, A, B, C, with A
// shifted half a ring spacing forward. Splitting walls AB and CA towards the
// next ring makes each longitudinal edge [A_i, A_i+1] have the apexes B_i+1
// and C_i+1, both seeing it under an obtuse angle, while its opposing edge
// [B_i+1, C_i+1] is a ring edge already in the mesh: a 2-exposed swap tet.
//
//   along the knot:  ring i          ring i+1          ring i+2
//   B, C:            B_i, C_i ------ B_i+1, C_i+1 ---- B_i+2, C_i+2
//   A:                       A_i --------------- A_i+1
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr double kTubeRadius = 0.35;  // tube radius; strands are >= 1.66 apart
constexpr double kNeckRadius = 0.10;  // radius inside a neck
constexpr int kNeckRings = 4;         // rings per neck
constexpr int kDefaultRings = 56;
constexpr int kDefaultSides = 8;
constexpr int kDefaultNecks = 3;
constexpr double kDefaultNoise = 0.05;

struct Frame {
  P3 point, tangent, normal, binormal;
};

// (p, q) = (2, 3): x = (2 + cos 3t) cos 2t, y = (2 + cos 3t) sin 2t, z = sin 3t.
Frame knot_frame(double t) {
  double s2, c2, s3, c3;
  sin_cos(2.0 * t, s2, c2);
  sin_cos(3.0 * t, s3, c3);
  const double r = 2.0 + c3;
  Frame f;
  f.point = {r * c2, r * s2, s3};
  f.tangent =
      normalized(P3{-3.0 * s3 * c2 - 2.0 * r * s2, -3.0 * s3 * s2 + 2.0 * r * c2, 3.0 * c3});
  const P3 torus_normal{c3 * c2, c3 * s2, s3};
  f.normal = normalized(torus_normal - dot(torus_normal, f.tangent) * f.tangent);
  f.binormal = cross(f.tangent, f.normal);
  return f;
}

// Arc length parametrization by a table of chord lengths.
class ArcLength {
 public:
  explicit ArcLength(std::size_t samples) : t_(samples + 1), s_(samples + 1) {
    P3 prev = knot_frame(0.0).point;
    s_[0] = 0.0;
    t_[0] = 0.0;
    for (std::size_t k = 1; k <= samples; ++k) {
      t_[k] = kTwoPi * static_cast<double>(k) / static_cast<double>(samples);
      const P3 p = knot_frame(t_[k]).point;
      s_[k] = s_[k - 1] + distance(prev, p);
      prev = p;
    }
  }
  double length() const { return s_.back(); }
  /// Parameter t at arc length s (taken modulo the length).
  double parameter(double s) const {
    const double len = length();
    s = s - len * std::floor(s / len);
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    const std::size_t k = std::min<std::size_t>(
        s_.size() - 1, static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - s_.begin())));
    const double w = (s - s_[k - 1]) / (s_[k] - s_[k - 1]);
    return t_[k - 1] + w * (t_[k] - t_[k - 1]);
  }

 private:
  std::vector<double> t_, s_;
};

}  // namespace

IndexedMesh torus_knot(const GenerateOptions& options, Rng& rng) {
  int rings = or_default(options.resolution, kDefaultRings);
  int sides = or_default(options.resolution2, kDefaultSides);
  int necks = options.necks >= 0 ? options.necks : (options.target_faces > 0 ? 0 : kDefaultNecks);
  const double noise = or_default(options.noise, kDefaultNoise);
  const ArcLength arc(8192);  // fixed, so the table never depends on the resolution
  const double length = arc.length();
  if (options.target_faces > 0) {
    // Genus 1: F = 2V. Sides such that the quads are roughly square.
    const double vertices = static_cast<double>(options.target_faces) / 2.0;
    const double ratio = length / (kTwoPi * kTubeRadius);
    sides = std::max(3, static_cast<int>(std::lround(std::sqrt(vertices / ratio))));
    rings = std::max(16, static_cast<int>(std::lround(vertices / sides)));
  }
  necks = std::min(necks, rings / (kNeckRings + 2));

  // Neck rings, and the angular offset shared by the rings of each neck (so
  // that its walls are aligned quads).
  std::vector<char> in_neck(static_cast<std::size_t>(rings), 0);
  std::vector<double> neck_offset(static_cast<std::size_t>(rings), 0.0);
  for (int k = 0; k < necks; ++k) {
    const double centre = (k + 0.5 + rng.uniform(-0.15, 0.15)) * rings / necks;
    const double offset = rng.uniform(0.0, kTwoPi);
    const int first = static_cast<int>(std::lround(centre)) - kNeckRings / 2;
    for (int i = 0; i < kNeckRings; ++i) {
      const auto r = static_cast<std::size_t>(((first + i) % rings + rings) % rings);
      in_neck[r] = 1;
      neck_offset[r] = offset;
    }
  }

  const double spacing = length / rings;
  const double step = kTwoPi / sides;
  const double side_length = 2.0 * kTubeRadius * det_sin(kPi / sides);
  const double neck_side = kNeckRadius * std::sqrt(3.0);
  MeshBuilder mesh;
  mesh.reserve(static_cast<std::size_t>(rings) * static_cast<std::size_t>(sides),
               2 * static_cast<std::size_t>(rings) * static_cast<std::size_t>(sides));
  std::vector<Ring> ring_list(static_cast<std::size_t>(rings));
  for (int i = 0; i < rings; ++i) {
    Ring& ring = ring_list[static_cast<std::size_t>(i)];
    const bool neck = in_neck[static_cast<std::size_t>(i)] != 0;
    const int count = neck ? 3 : sides;
    const double radius = neck ? kNeckRadius : kTubeRadius;
    const double ring_step = kTwoPi / count;
    const double offset = neck ? neck_offset[static_cast<std::size_t>(i)]
                               : ((i % 2) * 0.5 + rng.uniform(-0.1, 0.1)) * step;
    const double amplitude = noise * (neck ? neck_side : std::min(side_length, spacing));
    for (int j = 0; j < count; ++j) {
      double s = i * spacing;
      if (neck && j == 0) s += 0.5 * spacing;  // the staggered A vertex
      const Frame f = knot_frame(arc.parameter(s));
      const double angle = offset + j * ring_step;
      double sa, ca;
      sin_cos(angle, sa, ca);
      const P3 p = f.point + radius * (ca * f.normal + sa * f.binormal) + jitter(rng, amplitude);
      ring.ids.push_back(mesh.add_vertex(p));
      ring.angles.push_back(angle);
    }
  }

  for (int i = 0; i < rings; ++i) {
    const Ring& a = ring_list[static_cast<std::size_t>(i)];
    const Ring& b = ring_list[static_cast<std::size_t>((i + 1) % rings)];
    // The torus-normal frame is periodic, so the last ring joins the first
    // without any twist correction.
    if (a.ids.size() != b.ids.size()) {
      zipper(mesh, a, b);
      continue;
    }
    std::vector<int> diagonal = longer_diagonals(mesh, a, b);
    const bool neck_strip =
        in_neck[static_cast<std::size_t>(i)] && in_neck[static_cast<std::size_t>((i + 1) % rings)];
    if (neck_strip && a.ids.size() == 3) {
      diagonal[0] = 0;  // A_i - B_i+1
      diagonal[2] = 1;  // A_i - C_i+1
    }
    quad_strip(mesh, a, b, diagonal);
  }
  return mesh.finish();
}

}  // namespace delmesh::gen
