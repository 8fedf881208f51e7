// bumpy-torus: a torus (major radius 1, minor 0.4) whose tube radius is
// modulated by random smooth bumps and dents, with randomly split quads.
// The bumps use the compactly supported kernel (1 - d^2 / sigma^2)^3 of the
// distance d to their centre on the plain torus: polynomial, hence
// reproducible bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "generate/builder.h"
#include "generate/families.h"

namespace delmesh::gen {
namespace {

constexpr int kDefaultMajor = 48;
constexpr int kDefaultMinor = 16;
constexpr int kDefaultBumps = 12;
constexpr double kDefaultNoise = 0.05;
constexpr double kMajor = 1.0;
constexpr double kMinor = 0.4;

struct TorusPoint {
  P3 centre;  // on the core circle
  P3 normal;  // unit, outward from the core circle
};

// v turns counter-clockwise about the tangent of the core circle, so that
// quads (i, j), (i, j+1), (i+1, j+1), (i+1, j) face outward.
TorusPoint torus_point(double u, double v) {
  double su, cu, sv, cv;
  sin_cos(u, su, cu);
  sin_cos(v, sv, cv);
  return {{kMajor * cu, kMajor * su, 0.0}, {cv * cu, cv * su, -sv}};
}

struct Bump {
  P3 centre;
  double radius, height;
};

}  // namespace

IndexedMesh bumpy_torus(const GenerateOptions& options, Rng& rng) {
  int major = or_default(options.resolution, kDefaultMajor);
  int minor = or_default(options.resolution2, kDefaultMinor);
  if (options.target_faces > 0) {  // F = 2 N M with N = 2.5 M
    const double faces = static_cast<double>(options.target_faces);
    minor = std::max(3, static_cast<int>(std::lround(std::sqrt(faces / 5.0))));
    major = std::max(3, static_cast<int>(std::lround(faces / (2.0 * minor))));
  }
  const int bump_count = options.bumps >= 0 ? options.bumps : kDefaultBumps;
  const double noise = or_default(options.noise, kDefaultNoise);

  std::vector<Bump> bumps;
  for (int k = 0; k < bump_count; ++k) {
    // One draw per statement: the order of evaluation of arguments is unspecified.
    const double u = rng.uniform(0.0, kTwoPi);
    const double v = rng.uniform(0.0, kTwoPi);
    const TorusPoint tp = torus_point(u, v);
    const double sign = rng.below(3) == 0 ? -1.0 : 1.0;
    bumps.push_back({tp.centre + kMinor * tp.normal, kMinor * rng.uniform(0.5, 1.2),
                     sign * kMinor * rng.uniform(0.15, 0.35)});
  }
  const double edge = std::min(kTwoPi * kMinor / minor, kTwoPi * kMajor / major);
  const double amplitude = noise * edge;

  MeshBuilder mesh;
  mesh.reserve(static_cast<std::size_t>(major) * static_cast<std::size_t>(minor),
               2 * static_cast<std::size_t>(major) * static_cast<std::size_t>(minor));
  std::vector<Ring> rings(static_cast<std::size_t>(major));
  for (int i = 0; i < major; ++i) {
    const double u = kTwoPi * i / major;
    for (int j = 0; j < minor; ++j) {
      const double v = kTwoPi * j / minor;
      const TorusPoint tp = torus_point(u, v);
      const P3 plain = tp.centre + kMinor * tp.normal;
      double radius = kMinor;
      for (const Bump& b : bumps) {
        const P3 d = plain - b.centre;
        const double w = 1.0 - dot(d, d) / (b.radius * b.radius);
        if (w > 0.0) radius += b.height * (w * w * w);
      }
      radius = std::max(radius, 0.4 * kMinor);
      const P3 p = tp.centre + radius * tp.normal + jitter(rng, amplitude);
      rings[static_cast<std::size_t>(i)].ids.push_back(mesh.add_vertex(p));
      rings[static_cast<std::size_t>(i)].angles.push_back(v);
    }
  }
  std::vector<int> diagonal(static_cast<std::size_t>(minor));
  for (int i = 0; i < major; ++i) {
    for (int& d : diagonal) d = static_cast<int>(rng.below(2));
    quad_strip(mesh, rings[static_cast<std::size_t>(i)],
               rings[static_cast<std::size_t>((i + 1) % major)], diagonal);
  }
  return mesh.finish();
}

}  // namespace delmesh::gen
