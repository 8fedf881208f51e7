// Property tests of the procedural generators. Every check is computed here
// from the raw IndexedMesh with small independent helpers (no HalfedgeMesh, no
// library predicates): topology from sorted edge lists, angles from atan2.

#include "delmesh/generate/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/core/errors.h"

namespace delmesh {
namespace {

constexpr int kSeeds = 50;
constexpr double kPi = 3.14159265358979323846;

using Edge = std::pair<std::uint32_t, std::uint32_t>;  // (min, max)

Edge undirected(std::uint32_t a, std::uint32_t b) {
  return {std::min(a, b), std::max(a, b)};
}

// Edge -> faces, from the triangle list.
struct Topology {
  std::map<Edge, std::vector<std::size_t>> faces_of_edge;
  std::map<Edge, int> directed_count;  // (a, b) as it appears in faces
  std::vector<std::set<std::uint32_t>> neighbours;
  std::vector<std::vector<std::size_t>> faces_of_vertex;

  explicit Topology(const IndexedMesh& m)
      : neighbours(m.positions.size()), faces_of_vertex(m.positions.size()) {
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Triangle& f = m.triangles[t];
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t a = f[static_cast<std::size_t>(i)];
        const std::uint32_t b = f[static_cast<std::size_t>((i + 1) % 3)];
        faces_of_edge[undirected(a, b)].push_back(t);
        ++directed_count[{a, b}];
        neighbours[a].insert(b);
        neighbours[b].insert(a);
        faces_of_vertex[a].push_back(t);
      }
    }
  }
  bool has_edge(std::uint32_t a, std::uint32_t b) const {
    return faces_of_edge.count(undirected(a, b)) != 0;
  }
  std::size_t valence(std::uint32_t v) const { return neighbours[v].size(); }
};

std::uint32_t third(const Triangle& f, std::uint32_t a, std::uint32_t b) {
  for (std::uint32_t v : f) {
    if (v != a && v != b) return v;
  }
  return a;
}

// Angle at `apex` in triangle (apex, a, b), in radians.
double angle(const IndexedMesh& m, std::uint32_t apex, std::uint32_t a, std::uint32_t b) {
  const Vec3 u = m.positions[a] - m.positions[apex];
  const Vec3 v = m.positions[b] - m.positions[apex];
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

struct InteriorEdge {
  Edge edge;
  std::uint32_t c, d;  // opposite vertices
  double angle_sum;
};

std::vector<InteriorEdge> interior_edges(const IndexedMesh& m, const Topology& topo) {
  std::vector<InteriorEdge> out;
  for (const auto& [e, faces] : topo.faces_of_edge) {
    if (faces.size() != 2) continue;
    const std::uint32_t c = third(m.triangles[faces[0]], e.first, e.second);
    const std::uint32_t d = third(m.triangles[faces[1]], e.first, e.second);
    out.push_back({e, c, d, angle(m, c, e.first, e.second) + angle(m, d, e.first, e.second)});
  }
  return out;
}

bool is_nld(const InteriorEdge& e) {
  return e.angle_sum > kPi + 1e-9;
}

bool has_face(const Topology& topo, const IndexedMesh& m, std::array<std::uint32_t, 3> verts) {
  std::sort(verts.begin(), verts.end());
  const auto it = topo.faces_of_edge.find(undirected(verts[0], verts[1]));
  if (it == topo.faces_of_edge.end()) return false;
  for (std::size_t t : it->second) {
    std::array<std::uint32_t, 3> f = m.triangles[t];
    std::sort(f.begin(), f.end());
    if (f == verts) return true;
  }
  return false;
}

// Number of faces of the swap tet (p, q, c, d) of an unswappable edge that are
// mesh faces: 2, 3 or 4 ("2-exposed" ...).
int exposure(const Topology& topo, const IndexedMesh& m, const InteriorEdge& e) {
  return 2 + (has_face(topo, m, {e.c, e.d, e.edge.first}) ? 1 : 0) +
         (has_face(topo, m, {e.c, e.d, e.edge.second}) ? 1 : 0);
}

std::size_t boundary_loops(const Topology& topo) {
  // Boundary half-edges (a -> b) whose twin (b -> a) is absent; in a manifold
  // each boundary vertex has exactly one outgoing boundary half-edge.
  std::map<std::uint32_t, std::uint32_t> next;
  for (const auto& [d, count] : topo.directed_count) {
    if (topo.faces_of_edge.at(undirected(d.first, d.second)).size() == 1) {
      EXPECT_EQ(next.count(d.first), 0u) << "two boundary edges leave vertex " << d.first;
      next[d.first] = d.second;
    }
  }
  std::set<std::uint32_t> seen;
  std::size_t loops = 0;
  for (const auto& [start, unused] : next) {
    if (seen.count(start)) continue;
    ++loops;
    std::uint32_t v = start;
    while (!seen.count(v)) {
      seen.insert(v);
      const auto it = next.find(v);
      if (it == next.end()) {
        ADD_FAILURE() << "open boundary chain at " << v;
        break;
      }
      v = it->second;
    }
  }
  return loops;
}

// The faces around v form a single fan (connected through edges at v).
bool vertex_is_manifold(const IndexedMesh& m, const Topology& topo, std::uint32_t v) {
  const auto& faces = topo.faces_of_vertex[v];
  if (faces.empty()) return false;
  std::vector<std::size_t> parent(faces.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::uint32_t, std::size_t> by_other;  // other endpoint of an edge at v -> face slot
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (std::uint32_t w : m.triangles[faces[i]]) {
      if (w == v) continue;
      const auto [it, inserted] = by_other.emplace(w, i);
      if (!inserted) parent[find(i)] = find(it->second);
    }
  }
  std::size_t roots = 0;
  for (std::size_t i = 0; i < faces.size(); ++i) roots += find(i) == i ? 1 : 0;
  return roots == 1;
}

struct Expected {
  Family family;
  long long euler;
  std::size_t loops;
  bool closed;
};

// Names the test instances' parameter in failure messages.
[[maybe_unused]] void PrintTo(const Expected& ex, std::ostream* os) {  // NOLINT: gtest's name
  *os << to_string(ex.family);
}

const std::vector<Expected>& expectations() {
  static const std::vector<Expected> e{
      {Family::torus_knot, 0, 0, true},     {Family::noisy_sphere, 2, 0, true},
      {Family::thin_slab, 2, 0, true},      {Family::cylinder, 0, 2, false},
      {Family::planar_random, 1, 1, false}, {Family::tetrahedron, 2, 0, true},
      {Family::hemisphere, 1, 1, false},    {Family::bumpy_torus, 0, 0, true},
  };
  return e;
}

// Every structural invariant the generators promise.
void check_mesh(const IndexedMesh& m, const Expected& ex) {
  const std::size_t n = m.positions.size();
  ASSERT_GT(m.triangles.size(), 0u);
  for (const Vec3& p : m.positions) {
    ASSERT_TRUE(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
  }
  std::vector<char> referenced(n, 0);
  for (const Triangle& t : m.triangles) {
    for (std::uint32_t v : t) {
      ASSERT_LT(v, n);
      referenced[v] = 1;
    }
    ASSERT_NE(t[0], t[1]);
    ASSERT_NE(t[1], t[2]);
    ASSERT_NE(t[2], t[0]);
  }
  for (std::size_t v = 0; v < n; ++v) ASSERT_TRUE(referenced[v]) << "unreferenced vertex " << v;

  // No two faces on the same vertex set.
  std::vector<std::array<std::uint32_t, 3>> sorted_faces;
  for (const Triangle& t : m.triangles) {
    std::array<std::uint32_t, 3> s = t;
    std::sort(s.begin(), s.end());
    sorted_faces.push_back(s);
  }
  std::sort(sorted_faces.begin(), sorted_faces.end());
  ASSERT_EQ(std::adjacent_find(sorted_faces.begin(), sorted_faces.end()), sorted_faces.end());

  // No coincident positions.
  std::vector<std::array<double, 3>> pts;
  for (const Vec3& p : m.positions) pts.push_back({p.x(), p.y(), p.z()});
  std::sort(pts.begin(), pts.end());
  ASSERT_EQ(std::adjacent_find(pts.begin(), pts.end()), pts.end());

  // No zero-area face: the cross product is not (relatively) negligible.
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const double longest =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    ASSERT_GT((b - a).cross(c - a).norm(), 1e-15 * longest);
  }

  const Topology topo(m);
  for (const auto& [e, faces] : topo.faces_of_edge) {
    ASSERT_TRUE(faces.size() == 1 || faces.size() == 2)
        << "edge (" << e.first << ", " << e.second << ") has " << faces.size() << " faces";
  }
  for (const auto& [d, count] : topo.directed_count) {
    ASSERT_EQ(count, 1) << "directed edge (" << d.first << ", " << d.second << ") repeated";
  }
  const long long euler = static_cast<long long>(n) -
                          static_cast<long long>(topo.faces_of_edge.size()) +
                          static_cast<long long>(m.triangles.size());
  EXPECT_EQ(euler, ex.euler);
  EXPECT_EQ(boundary_loops(topo), ex.loops);
  for (std::uint32_t v = 0; v < n; ++v) {
    ASSERT_TRUE(vertex_is_manifold(m, topo, v)) << "vertex " << v << " is not a single fan";
  }
  if (ex.closed) {  // outward: positive enclosed volume
    double volume = 0.0;
    for (const Triangle& t : m.triangles) {
      volume += m.positions[t[0]].dot(m.positions[t[1]].cross(m.positions[t[2]])) / 6.0;
    }
    EXPECT_GT(volume, 0.0);
  }
}

bool same_bits(const IndexedMesh& a, const IndexedMesh& b) {
  if (a.positions.size() != b.positions.size() || a.triangles != b.triangles) return false;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = a.positions[i][k], y = b.positions[i][k];
      std::uint64_t bx, by;  // bits, so that -0.0 != 0.0 and NaN == NaN
      std::memcpy(&bx, &x, sizeof bx);
      std::memcpy(&by, &y, sizeof by);
      if (bx != by) return false;
    }
  }
  return true;
}

// FNV-1a over the bits of every coordinate and index, byte order fixed by
// shifts (the same value on little- and big-endian machines).
std::uint64_t fingerprint(const IndexedMesh& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t word, int bytes) {
    for (int i = 0; i < bytes; ++i) {
      h ^= (word >> (8 * i)) & 0xFF;
      h *= 1099511628211ull;
    }
  };
  for (const Vec3& p : m.positions) {
    for (int k = 0; k < 3; ++k) {
      const double x = p[k];
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      mix(bits, 8);
    }
  }
  for (const Triangle& t : m.triangles) {
    for (std::uint32_t v : t) mix(v, 4);
  }
  return h;
}

GenerateOptions seeded(std::uint64_t seed) {
  GenerateOptions o;
  o.seed = seed;
  return o;
}

class EveryFamily : public ::testing::TestWithParam<Expected> {};

TEST_P(EveryFamily, ManifoldOrientedAndClean) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    check_mesh(generate(GetParam().family, seeded(seed)), GetParam());
    if (HasFatalFailure()) return;
  }
}

TEST_P(EveryFamily, DeterministicPerSeed) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh a = generate(GetParam().family, seeded(seed));
    const IndexedMesh b = generate(GetParam().family, seeded(seed));
    EXPECT_TRUE(same_bits(a, b));
    const IndexedMesh c = generate(GetParam().family, seeded(seed + 1000));
    EXPECT_FALSE(same_bits(a, c)) << "seed does not change the output";
  }
}

TEST_P(EveryFamily, NoNoiseStillValid) {
  GenerateOptions o;
  o.noise = 0.0;
  check_mesh(generate(GetParam().family, o), GetParam());
}

TEST_P(EveryFamily, TargetFaces) {
  for (std::size_t target : {2'000u, 20'000u}) {
    GenerateOptions o;
    o.target_faces = target;
    const IndexedMesh m = generate(GetParam().family, o);
    if (GetParam().family == Family::tetrahedron) {  // fixed size: ignores the target
      EXPECT_EQ(m.triangles.size(), 4u);
      continue;
    }
    EXPECT_NEAR(static_cast<double>(m.triangles.size()), static_cast<double>(target),
                0.06 * static_cast<double>(target));
    if (target == 2'000u) check_mesh(m, GetParam());
  }
}

INSTANTIATE_TEST_SUITE_P(Generate, EveryFamily, ::testing::ValuesIn(expectations()),
                         [](const ::testing::TestParamInfo<Expected>& param_info) {
                           std::string name = to_string(param_info.param.family);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Generate, SmallResolutions) {
  for (const Expected& ex : expectations()) {
    SCOPED_TRACE(to_string(ex.family));
    GenerateOptions o;
    o.resolution = ex.family == Family::hemisphere ? 2 : 3;
    o.resolution2 = 3;
    if (ex.family == Family::noisy_sphere) o.resolution = 1;
    if (ex.family == Family::thin_slab) o.resolution = 2;
    if (ex.family == Family::torus_knot) o.resolution = 16;
    check_mesh(generate(ex.family, o), ex);
  }
}

// The same bits on every platform and compiler: fingerprints of fixed
// outputs. A deliberate change of a generator updates these numbers.
TEST(Generate, GoldenFingerprints) {
  const std::vector<std::pair<Family, std::uint64_t>> defaults{
      {Family::torus_knot, 0x05dfd380ca6ba4d1ull},    {Family::noisy_sphere, 0xc27b4b58297f68f2ull},
      {Family::thin_slab, 0x10a07903e4151051ull},     {Family::cylinder, 0x0a550b8a88c97e39ull},
      {Family::planar_random, 0x5136efae0e53a02cull}, {Family::tetrahedron, 0x8ae875970408d420ull},
      {Family::hemisphere, 0x72abaa182771aedeull},    {Family::bumpy_torus, 0x75ca514508656365ull},
  };
  for (const auto& [family, expected] : defaults) {
    const std::uint64_t got = fingerprint(generate(family));
    EXPECT_EQ(got, expected) << to_string(family) << ": 0x" << std::hex << got;
  }
  GenerateOptions big;
  big.seed = 7;
  big.target_faces = 20'000;
  const std::vector<std::pair<Family, std::uint64_t>> targets{
      {Family::torus_knot, 0x32d8309d6aef605cull},
      {Family::noisy_sphere, 0xe5633663b50b3cecull},
      {Family::planar_random, 0xd5cf64b6fb5b468eull},
      {Family::bumpy_torus, 0x057d4185abefd653ull}};
  for (const auto& [family, expected] : targets) {
    const std::uint64_t got = fingerprint(generate(family, big));
    EXPECT_EQ(got, expected) << to_string(family) << " (20000 faces): 0x" << std::hex << got;
  }
}

// --- family names -----------------------------------------------------------

TEST(Generate, NamesRoundTrip) {
  const std::vector<std::string> names{"torus-knot", "noisy-sphere",  "thin-slab",
                                       "cylinder",   "planar-random", "tetrahedron",
                                       "hemisphere", "bumpy-torus"};
  const std::vector<Family> families = all_families();
  ASSERT_EQ(families.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(to_string(families[i]), names[i]);
    EXPECT_EQ(family_from_string(names[i]), families[i]);
  }
}

TEST(Generate, UnknownNameListsValidOnes) {
  for (const char* bad : {"", "torus_knot", "Torus-Knot", "sphere", "torus-knot "}) {
    try {
      family_from_string(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      for (Family f : all_families()) EXPECT_NE(what.find(to_string(f)), std::string::npos) << what;
    }
  }
}

TEST(Generate, RejectsBadOptions) {
  auto with = [](auto edit) {
    GenerateOptions o;
    edit(o);
    return o;
  };
  EXPECT_THROW(generate(Family::torus_knot, with([](auto& o) { o.resolution = -1; })), InputError);
  EXPECT_THROW(generate(Family::torus_knot, with([](auto& o) { o.resolution2 = 2; })), InputError);
  EXPECT_THROW(generate(Family::torus_knot, with([](auto& o) { o.resolution = 15; })), InputError);
  EXPECT_THROW(generate(Family::cylinder, with([](auto& o) { o.resolution = 2; })), InputError);
  EXPECT_THROW(generate(Family::thin_slab, with([](auto& o) { o.resolution = 1; })), InputError);
  EXPECT_THROW(generate(Family::noisy_sphere, with([](auto& o) { o.noise = 1.5; })), InputError);
  EXPECT_THROW(generate(Family::noisy_sphere, with([](auto& o) { o.noise = std::nan(""); })),
               InputError);
  EXPECT_THROW(
      generate(Family::planar_random, with([](auto& o) { o.target_faces = 1'000'000'000; })),
      InputError);
}

// --- the special properties, per family ---------------------------------------

TEST(TorusKnot, DefaultHasNldAndTwoExposedEdges) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::torus_knot, seeded(seed));
    const Topology topo(m);
    std::size_t nld = 0, unswappable = 0, two_exposed = 0;
    const auto edges = interior_edges(m, topo);
    for (const InteriorEdge& e : edges) {
      if (!is_nld(e)) continue;
      ++nld;
      if (topo.has_edge(e.c, e.d)) {
        ++unswappable;
        two_exposed += exposure(topo, m, e) == 2 ? 1 : 0;
      }
    }
    EXPECT_GT(nld, edges.size() / 5) << "a good share of the edges should be NLD";
    EXPECT_GT(unswappable, 0u);
    EXPECT_GT(two_exposed, 0u);
    EXPECT_NEAR(static_cast<double>(m.positions.size()), 400.0, 40.0);
  }
}

TEST(TorusKnot, NoNecksNoUnswappableEdges) {
  GenerateOptions o;
  o.necks = 0;
  const IndexedMesh m = generate(Family::torus_knot, o);
  const Topology topo(m);
  for (const InteriorEdge& e : interior_edges(m, topo)) {
    if (is_nld(e)) {
      EXPECT_FALSE(topo.has_edge(e.c, e.d));
    }
  }
}

TEST(NoisySphere, SpikeIsThreeExposedNld) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::noisy_sphere, seeded(seed));
    const Topology topo(m);
    std::size_t three_exposed = 0;
    for (const InteriorEdge& e : interior_edges(m, topo)) {
      if (!is_nld(e)) continue;
      for (std::uint32_t v : {e.edge.first, e.edge.second}) {
        // v of valence 3 whose neighbours are the other end and both apexes:
        // v belongs to the swap tet of e as its valence-three vertex.
        const std::uint32_t other = v == e.edge.first ? e.edge.second : e.edge.first;
        if (topo.valence(v) == 3 &&
            topo.neighbours[v] == std::set<std::uint32_t>{other, e.c, e.d}) {
          EXPECT_TRUE(topo.has_edge(e.c, e.d));
          EXPECT_EQ(exposure(topo, m, e), 3);
          ++three_exposed;
        }
      }
    }
    EXPECT_GT(three_exposed, 0u);
  }
}

TEST(NoisySphere, NoSpikesNoValenceThree) {
  GenerateOptions o;
  o.spikes = 0;
  const IndexedMesh m = generate(Family::noisy_sphere, o);
  const Topology topo(m);
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) EXPECT_GE(topo.valence(v), 5u);
}

TEST(ThinSlab, HasTwoExposedNldEdges) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::thin_slab, seeded(seed));
    const Topology topo(m);
    std::size_t two_exposed = 0;
    for (const InteriorEdge& e : interior_edges(m, topo)) {
      if (is_nld(e) && topo.has_edge(e.c, e.d) && exposure(topo, m, e) == 2) ++two_exposed;
    }
    EXPECT_GT(two_exposed, 0u);
  }
}

TEST(Cylinder, HasNldEdges) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::cylinder, seeded(seed));
    const Topology topo(m);
    std::size_t nld = 0;
    for (const InteriorEdge& e : interior_edges(m, topo)) nld += is_nld(e) ? 1 : 0;
    // Every interior diamond: (rings - 2) * sectors axial edges.
    EXPECT_GE(nld, 6u * 16u);
  }
}

TEST(PlanarRandom, PositiveTrianglesNotDelaunay) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::planar_random, seeded(seed));
    for (const Vec3& p : m.positions) {
      ASSERT_EQ(p.z(), 0.0);
      ASSERT_TRUE(p.x() >= 0.0 && p.x() <= 1.0 && p.y() >= 0.0 && p.y() <= 1.0);
    }
    for (const Triangle& t : m.triangles) {
      const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
      // Exact for these coordinates (multiples of 2^-24 in [0, 1]).
      ASSERT_GT((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()), 0.0);
    }
    const Topology topo(m);
    std::size_t nld = 0, boundary = 0;
    for (const InteriorEdge& e : interior_edges(m, topo)) nld += is_nld(e) ? 1 : 0;
    for (const auto& [e, faces] : topo.faces_of_edge) boundary += faces.size() == 1 ? 1 : 0;
    EXPECT_GT(nld, 0u);
    EXPECT_EQ(boundary, 4u);  // the sides of the square
  }
}

TEST(PlanarRandom, MillionFacesQuickly) {
  GenerateOptions o;
  o.target_faces = 1'000'000;
  const auto start = std::chrono::steady_clock::now();
  const IndexedMesh m = generate(Family::planar_random, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NEAR(static_cast<double>(m.triangles.size()), 1e6, 10.0);
  EXPECT_LT(seconds, 30.0);  // a few seconds optimized; generous for Debug and sanitizers
  std::size_t positive = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    positive += (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()) > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(positive, m.triangles.size());
}

TEST(Tetrahedron, FourExposedNldEdge) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::tetrahedron, seeded(seed));
    ASSERT_EQ(m.positions.size(), 4u);
    const Topology topo(m);
    std::size_t nld = 0;
    for (const InteriorEdge& e : interior_edges(m, topo)) {
      if (!is_nld(e)) continue;
      ++nld;
      EXPECT_EQ(exposure(topo, m, e), 4);
    }
    EXPECT_GT(nld, 0u);
  }
}

TEST(Hemisphere, ObtuseBoundaryAngles) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IndexedMesh m = generate(Family::hemisphere, seeded(seed));
    const Topology topo(m);
    std::size_t obtuse = 0;
    for (const auto& [e, faces] : topo.faces_of_edge) {
      if (faces.size() != 1) continue;
      const std::uint32_t c = third(m.triangles[faces[0]], e.first, e.second);
      obtuse += angle(m, c, e.first, e.second) > kPi / 2 + 1e-9 ? 1 : 0;
      EXPECT_NEAR(m.positions[e.first].z(), 0.0, 1e-12);
    }
    EXPECT_GT(obtuse, 0u);
    for (const Vec3& p : m.positions) EXPECT_GE(p.z(), -1e-12);
  }
}

}  // namespace
}  // namespace delmesh
