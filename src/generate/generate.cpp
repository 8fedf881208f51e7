#include "delmesh/generate/generate.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "delmesh/core/assert.h"
#include "delmesh/core/errors.h"
#include "generate/families.h"
#include "generate/rng.h"

namespace delmesh {
namespace {

constexpr std::array<std::pair<Family, const char*>, 8> kNames{{
    {Family::torus_knot, "torus-knot"},
    {Family::noisy_sphere, "noisy-sphere"},
    {Family::thin_slab, "thin-slab"},
    {Family::cylinder, "cylinder"},
    {Family::planar_random, "planar-random"},
    {Family::tetrahedron, "tetrahedron"},
    {Family::hemisphere, "hemisphere"},
    {Family::bumpy_torus, "bumpy-torus"},
}};

constexpr std::size_t kMaxFaces = 100'000'000;

void check_options(Family family, const GenerateOptions& o) {
  const std::string name = to_string(family);
  auto fail = [&](const std::string& what) { throw InputError("generate " + name + ": " + what); };
  if (o.resolution < 0)
    fail("resolution must be >= 0 (0 = default), got " + std::to_string(o.resolution));
  if (o.resolution2 < 0)
    fail("resolution2 must be >= 0 (0 = default), got " + std::to_string(o.resolution2));
  if (!std::isfinite(o.noise)) fail("noise must be finite");
  if (o.noise > 1.0) fail(fmt::format("noise must be at most 1, got {}", o.noise));
  if (o.target_faces > kMaxFaces) fail("target_faces must be at most 10^8");
  if (o.necks > 1000 || o.spikes > 1000 || o.bumps > 1000)
    fail("necks, spikes and bumps must be at most 1000");
  const long long r1 = o.resolution;
  const long long r2 = o.resolution2;
  auto at_least = [&](long long value, long long minimum, const char* what) {
    if (value != 0 && value < minimum) {
      fail(std::string(what) + " must be at least " + std::to_string(minimum) + ", got " +
           std::to_string(value));
    }
  };
  double faces = 0.0;  // rough face count from the resolutions, for the size limit
  switch (family) {
    case Family::torus_knot:
      at_least(r1, 16, "resolution (rings)");  // fewer chords cut through other strands
      at_least(r2, 3, "resolution2 (sides)");
      faces = 2.0 * static_cast<double>(r1 ? r1 : 56) * static_cast<double>(r2 ? r2 : 8);
      break;
    case Family::noisy_sphere:
      faces = 20.0 * static_cast<double>(r1) * static_cast<double>(r1);
      break;
    case Family::thin_slab:
      at_least(r1, 2, "resolution (segments)");
      faces = 6.0 * static_cast<double>(r1) + 4.0;
      break;
    case Family::cylinder:
      at_least(r1, 3, "resolution (rings)");
      at_least(r2, 3, "resolution2 (sectors)");
      faces = 2.0 * static_cast<double>(r1 ? r1 : 8) * static_cast<double>(r2 ? r2 : 16);
      break;
    case Family::planar_random:
      at_least(r1, 3, "resolution (points)");
      faces = 2.0 * static_cast<double>(r1) + 2.0;
      break;
    case Family::tetrahedron:
      break;
    case Family::hemisphere:
      at_least(r1, 2, "resolution (rings)");
      faces = 6.0 * static_cast<double>(r1) * static_cast<double>(r1);
      break;
    case Family::bumpy_torus:
      at_least(r1, 3, "resolution (major segments)");
      at_least(r2, 3, "resolution2 (minor segments)");
      faces = 2.0 * static_cast<double>(r1 ? r1 : 48) * static_cast<double>(r2 ? r2 : 16);
      break;
  }
  if (faces > static_cast<double>(kMaxFaces)) fail("resolution too large (more than 10^8 faces)");
}

}  // namespace

const char* to_string(Family family) {
  for (const auto& [f, name] : kNames) {
    if (f == family) return name;
  }
  return "unknown";
}

Family family_from_string(std::string_view name) {
  for (const auto& [f, n] : kNames) {
    if (name == n) return f;
  }
  std::string valid;
  for (const auto& entry : kNames) {
    if (!valid.empty()) valid += ", ";
    valid += entry.second;
  }
  throw InputError("unknown mesh family '" + std::string(name) + "' (valid: " + valid + ")");
}

std::vector<Family> all_families() {
  std::vector<Family> out;
  out.reserve(kNames.size());
  for (const auto& entry : kNames) out.push_back(entry.first);
  return out;
}

IndexedMesh generate(Family family, const GenerateOptions& options) {
  check_options(family, options);
  // One independent stream per family, so families do not share noise.
  gen::Rng rng(options.seed, static_cast<std::uint64_t>(family) + 1);
  IndexedMesh mesh;
  switch (family) {
    case Family::torus_knot:
      mesh = gen::torus_knot(options, rng);
      break;
    case Family::noisy_sphere:
      mesh = gen::noisy_sphere(options, rng);
      break;
    case Family::thin_slab:
      mesh = gen::thin_slab(options, rng);
      break;
    case Family::cylinder:
      mesh = gen::cylinder(options, rng);
      break;
    case Family::planar_random:
      mesh = gen::planar_random(options, rng);
      break;
    case Family::tetrahedron:
      mesh = gen::tetrahedron(options, rng);
      break;
    case Family::hemisphere:
      mesh = gen::hemisphere(options, rng);
      break;
    case Family::bumpy_torus:
      mesh = gen::bumpy_torus(options, rng);
      break;
  }
  for ([[maybe_unused]] const Triangle& t : mesh.triangles) {
    DELMESH_ASSERT(t[0] < mesh.positions.size() && t[1] < mesh.positions.size() &&
                   t[2] < mesh.positions.size());
    DELMESH_ASSERT(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
  }
  return mesh;
}

}  // namespace delmesh
