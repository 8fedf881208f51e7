// delmesh_soak: generated meshes by the thousand through make_delaunay
// (default, preserve_geometry, a feature threshold) and repair (on meshes
// damaged on purpose), every output verified; each case in a child process
// with a wall-clock limit, so that a crash or a run that does not end is
// counted and named, not fatal. scripts/soak_cases.sh runs it; the numbers go to
// docs/reliability.md.
//
//   delmesh_soak [--cases N] [--seed S] [--first K] [--timeout SECONDS]
//                [--modes make,preserve,feature,repair]
//
// Case k (from --first) uses family k % 8 and the k-th mode of the list in
// turn; everything else (size, noise, near-ties, scale, damage) comes from a
// random stream seeded by (seed, k), so `--first k --cases 1` replays case k.
// A case's exit: 0 converged and verified, 3 stopped at a budget (verified
// valid), 1 a verification failed (the message says what); a signal is a
// crash, SIGALRM (the limit) a run that did not end. Exit status: 0 if no
// case failed, crashed or timed out.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/validate.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/repair/repair.h"

namespace {

using delmesh::HalfedgeMesh;
using delmesh::IndexedMesh;
using delmesh::Vec3;

class Rng {  // splitmix64
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }

 private:
  std::uint64_t s_;
};

enum class Mode { make, preserve, feature, repair };
const char* name(Mode m) {
  switch (m) {
    case Mode::make:
      return "make";
    case Mode::preserve:
      return "preserve";
    case Mode::feature:
      return "feature";
    default:
      return "repair";
  }
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "  %s\n", what);
  std::fflush(stderr);
  std::_Exit(1);
}

double ulps(double x, int n) {
  for (; n > 0; --n) x = std::nextafter(x, HUGE_VAL);
  for (; n < 0; ++n) x = std::nextafter(x, -HUGE_VAL);
  return x;
}

// Near-ties: the far vertex of a random edge's quad moved onto the circle
// through the other three (co-circular) or onto their plane (coplanar),
// then a few ulps off; and random vertices a few ulps off.
void near_ties(IndexedMesh& m, Rng& rng, std::size_t count) {
  HalfedgeMesh h = HalfedgeMesh::from_triangles(m.positions.size(), m.triangles);
  for (std::size_t q = 0; q < count; ++q) {
    const delmesh::Edge e(static_cast<std::uint32_t>(rng.below(h.num_edges())));
    if (h.is_boundary(e)) continue;
    const delmesh::Halfedge he = HalfedgeMesh::halfedge(e, static_cast<int>(rng.below(2)));
    const Vec3 a = m.positions[h.tail(he).idx()], b = m.positions[h.tip(he).idx()];
    const Vec3 c = m.positions[h.tip(h.next(he)).idx()];
    Vec3& d = m.positions[h.tip(h.next(HalfedgeMesh::twin(he))).idx()];
    const Vec3 ab = b - a, ac = c - a, n = ab.cross(ac);
    const double n2 = n.squaredNorm();
    if (!(n2 > 0) || !std::isfinite(n2)) continue;
    const Vec3 unit = n / std::sqrt(n2);
    Vec3 t = d - unit * unit.dot(d - a);
    if (rng.below(2) == 0) {
      const Vec3 centre =
          a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2 * n2);
      const Vec3 out = t - centre;
      if (!(out.squaredNorm() > 0)) continue;
      t = centre + out.normalized() * (a - centre).norm();
    }
    if (!t.allFinite()) continue;
    d = t;
    const std::size_t k = rng.below(3);
    d[k] = ulps(d[k], static_cast<int>(rng.below(9)) - 4);
  }
  for (std::size_t q = 0; q < count; ++q) {
    Vec3& p = m.positions[rng.below(m.positions.size())];
    const std::size_t k = rng.below(3);
    p[k] = ulps(p[k], static_cast<int>(rng.below(7)) - 3);
  }
}

// Wild scales: a power of two (exact), or a factor and an offset that are not.
// What the case did, for --verbose.
std::string describe;

void rescale(IndexedMesh& m, Rng& rng) {
  const std::size_t kind = rng.below(4);
  describe += " scale kind " + std::to_string(kind);
  switch (kind) {
    case 0: {
      const int e = static_cast<int>(rng.below(1201)) - 600;  // 2^-600 .. 2^600
      for (Vec3& p : m.positions) p *= std::ldexp(1.0, e);
      break;
    }
    case 1: {
      const double f =
          std::pow(10.0, static_cast<double>(rng.below(41)) - 20) * (1 + rng.uniform());
      const Vec3 o(rng.uniform() * 1e3, -rng.uniform() * 1e6, 0.5);
      for (Vec3& p : m.positions) p = p * f + o * f;
      break;
    }
    default:
      break;  // unit size, half of the time
  }
}

// A soup with damage: faces flipped, faces duplicated, triangle pairs merged
// into quads (polygons), vertices pinched (two vertices of a closed mesh made
// one).
struct Soup {
  IndexedMesh mesh;
  std::vector<delmesh::PolygonFan> polygons;
  std::size_t faces = 0;  // as the input counts them (a polygon is one)
};

Soup damage(const IndexedMesh& m, Rng& rng, std::map<std::string, std::size_t>& damages) {
  std::vector<std::vector<std::uint32_t>> faces;
  for (const auto& t : m.triangles) faces.push_back({t[0], t[1], t[2]});
  const std::size_t n = faces.size();
  const std::size_t flips = rng.below(n / 8 + 1), dups = rng.below(n / 16 + 1),
                    quads = rng.below(n / 8 + 1), pinches = rng.below(3);
  for (std::size_t q = 0; q < flips; ++q) {
    auto& f = faces[rng.below(faces.size())];
    std::reverse(f.begin(), f.end());
  }
  for (std::size_t q = 0; q < pinches; ++q) {
    // vertex w's uses become v's: a pinched vertex (or edges with 3+ faces
    // where they share neighbours)
    const auto v = static_cast<std::uint32_t>(rng.below(m.positions.size()));
    const auto w = static_cast<std::uint32_t>(rng.below(m.positions.size()));
    if (v == w) continue;
    for (auto& f : faces)
      for (auto& i : f)
        if (i == w) i = v;
  }
  // Quads: a triangle merged with its neighbour across an edge (found in a
  // map of directed edges of the current faces).
  std::size_t merged = 0;
  for (std::size_t q = 0; q < quads; ++q) {
    const std::size_t fi = rng.below(faces.size());
    if (faces[fi].size() != 3) continue;
    const std::size_t k = rng.below(3);
    const std::uint32_t a = faces[fi][k], b = faces[fi][(k + 1) % 3], c = faces[fi][(k + 2) % 3];
    for (std::size_t gi = 0; gi < faces.size(); ++gi) {
      auto& g = faces[gi];
      if (gi == fi || g.size() != 3) continue;
      for (std::size_t j = 0; j < 3; ++j) {
        if (g[j] != b || g[(j + 1) % 3] != a) continue;
        faces[fi] = {a, g[(j + 2) % 3], b, c};
        faces.erase(faces.begin() + static_cast<std::ptrdiff_t>(gi));
        ++merged;
        goto next_quad;
      }
    }
  next_quad:;
  }
  for (std::size_t q = 0; q < dups; ++q) {
    std::vector<std::uint32_t> g = faces[rng.below(faces.size())];
    std::rotate(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(rng.below(g.size())), g.end());
    faces.push_back(std::move(g));
  }
  describe += " damage: flips " + std::to_string(flips) + " duplicates " + std::to_string(dups) +
              " quads " + std::to_string(merged) + " pinches " + std::to_string(pinches);
  damages["flipped"] += flips;
  damages["duplicated"] += dups;
  damages["quads"] += merged;
  damages["pinched"] += pinches;
  // Shuffle a little, so that polygons are not all first.
  for (std::size_t q = 0; q < faces.size() / 4; ++q)
    std::swap(faces[rng.below(faces.size())], faces[rng.below(faces.size())]);
  Soup s;
  s.mesh.positions = m.positions;
  for (const auto& f : faces) {
    if (f.size() > 3)
      s.polygons.push_back({static_cast<std::uint32_t>(s.mesh.triangles.size()),
                            static_cast<std::uint32_t>(f.size())});
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      s.mesh.triangles.push_back({f[0], f[k], f[k + 1]});
  }
  s.faces = faces.size();
  return s;
}

// How a run that stopped ended (to_string of its status), for the parent.
const char* stop_status = "";

bool same_bits(const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

// make_delaunay and the checks: valid, input vertices bit-exact, Delaunay by
// the independent check when converged. Returns the exit code.
// Coordinates beyond 2^+-64 that no power of two scales exactly: the
// geometry-preserving refinement refuses them (make_delaunay.h).
bool unscalable(const std::vector<Vec3>& input) {
  double largest = 0;
  for (const Vec3& p : input) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  int e = 0;
  (void)std::frexp(largest, &e);
  if (!(largest > 0) || (e >= -64 && e <= 64)) return false;
  for (const Vec3& p : input)
    for (int i = 0; i < 3; ++i)
      if (std::ldexp(std::ldexp(p[i], -e), e) != p[i]) return true;
  return false;
}

int run_make(HalfedgeMesh& mesh, const std::vector<Vec3>& input,
             const delmesh::MakeDelaunayOptions& o) {
  delmesh::Positions pos(input);
  delmesh::MakeDelaunayReport rep;
  const bool refinement = o.preserve_geometry || o.feature_threshold > -1e300;
  if (refinement && unscalable(input)) {
    try {
      (void)delmesh::make_delaunay(mesh, pos, o);
    } catch (const delmesh::InputError&) {
      return 6;  // the documented refusal
    }
    fail("the refinement ran at coordinates it cannot scale");
  }
  try {
    rep = delmesh::make_delaunay(mesh, pos, o);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "  make_delaunay threw: %s\n", e.what());
    fail("make_delaunay refused a generated (or repaired) mesh");
  }
  if (!delmesh::validate(mesh).ok()) fail("the output fails validate()");
  if (pos.size() != mesh.num_vertices()) fail("positions and vertices differ in number");
  for (std::size_t i = 0; i < input.size(); ++i)
    if (!same_bits(pos[delmesh::Vertex(static_cast<std::uint32_t>(i))], input[i]))
      fail("an input vertex moved");
  if (!rep.converged()) {
    stop_status = delmesh::to_string(rep.status);
    return 3;
  }
  if (!delmesh::check_delaunay(mesh, pos, o.boundary).is_delaunay)
    fail("converged, but the independent check finds an edge not Delaunay");
  return 0;
}

int run_case(std::uint64_t seed, std::size_t k, Mode mode,
             std::map<std::string, std::size_t>& info) {
  Rng rng(seed * 0x100000001b3ull + k);
  const auto families = delmesh::all_families();
  const delmesh::Family family = families[k % families.size()];
  delmesh::GenerateOptions g;
  g.seed = rng.next();
  g.target_faces = 40 + rng.below(rng.below(4) == 0 ? 6000 : 1200);
  const std::size_t noise_kind = rng.below(4);
  g.noise = noise_kind == 0 ? 0.0 : noise_kind == 1 ? rng.uniform() : -1.0;
  IndexedMesh m = delmesh::generate(family, g);
  const std::size_t ties = rng.below(3) == 0 ? 0 : rng.below(m.triangles.size() / 4 + 2);
  near_ties(m, rng, ties);
  rescale(m, rng);
  info["faces"] = m.triangles.size();
  describe += " faces " + std::to_string(m.triangles.size()) + " near-ties " +
              std::to_string(ties) + " noise " + std::to_string(g.noise);
  // DELMESH_SOAK_DUMP=file: the case's generated input (before any damage),
  // for the CLI or a viewer.
  if (const char* dump = std::getenv("DELMESH_SOAK_DUMP"))
    delmesh::write_mesh(dump, m.positions, m.triangles);

  delmesh::MakeDelaunayOptions o;
  if (rng.below(2)) o.boundary = delmesh::BoundaryMode::keep;
  if (mode == Mode::preserve) o.preserve_geometry = true;
  if (mode == Mode::feature) o.feature_threshold = -1 + 2 * rng.uniform();
  if (std::getenv("DELMESH_SOAK_VERBOSE"))
    std::fprintf(stderr, "case %zu:%s boundary %s threshold %.17g\n", k, describe.c_str(),
                 o.boundary == delmesh::BoundaryMode::keep ? "keep" : "split", o.feature_threshold);
  if (mode != Mode::repair) {
    HalfedgeMesh mesh = HalfedgeMesh::from_triangles(m.positions.size(), m.triangles);
    // Near-ties may have made a face of zero area: then InputError is the
    // documented answer, not a failure.
    for (const auto& t : m.triangles)
      if (delmesh::collinear(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]])) return 4;
    return run_make(mesh, m.positions, o);
  }

  const Soup s = damage(m, rng, info);
  delmesh::RepairOptions ro;
  ro.compact = rng.below(4) == 0;
  delmesh::RepairResult r;
  try {
    r = delmesh::repair(s.mesh, s.polygons, {}, ro);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "  repair threw: %s\n", e.what());
    fail("repair refused a damaged generated mesh");
  }
  const IndexedMesh& out = r.mesh;
  const std::size_t nv = out.positions.size();
  if (r.report.vertex_origin.size() != nv) fail("vertex_origin: not one entry per vertex");
  if (r.report.face_origin.size() != out.triangles.size())
    fail("face_origin: not one entry per face");
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t o2 = r.report.vertex_origin[v];
    if (o2 >= s.mesh.positions.size()) fail("a vertex_origin entry names no input vertex");
    if (!ro.compact && v < s.mesh.positions.size() && o2 != v)
      fail("an input vertex lost its index");
    if (!same_bits(out.positions[v], s.mesh.positions[o2]))
      fail("a vertex is not at its origin's exact position");
  }
  for (const std::uint32_t f : r.report.face_origin)
    if (f >= s.faces) fail("a face_origin entry names no input face");
  for (const auto& t : out.triangles) {
    for (const std::uint32_t i : t)
      if (i >= nv) fail("an output index is out of range");
    if (delmesh::collinear(out.positions[t[0]], out.positions[t[1]], out.positions[t[2]]))
      fail("an output face has zero area");
  }
  if (std::getenv("DELMESH_SOAK_VERBOSE"))
    std::fprintf(stderr, "case %zu:%s -> %zu faces\n", k, describe.c_str(), out.triangles.size());
  // Nothing left is a documented outcome (repair.h); counted apart.
  if (out.triangles.empty()) return 5;
  HalfedgeMesh mesh;
  try {
    mesh = HalfedgeMesh::from_triangles(nv, out.triangles);
  } catch (const delmesh::Error& e) {
    std::fprintf(stderr, "  from_triangles: %s\n", e.what());
    fail("from_triangles refused repair's output");
  }
  if (!delmesh::validate(mesh).ok()) fail("repair's output fails validate()");
  return run_make(mesh, out.positions, o);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t cases = 10000, first = 0;
  std::uint64_t seed = 1;
  unsigned timeout = 60;
  std::vector<Mode> modes{Mode::make, Mode::preserve, Mode::feature, Mode::repair};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "delmesh_soak: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--cases")
      cases = std::stoull(value());
    else if (a == "--first")
      first = std::stoull(value());
    else if (a == "--seed")
      seed = std::stoull(value());
    else if (a == "--timeout")
      timeout = static_cast<unsigned>(std::stoul(value()));
    else if (a == "--modes") {
      modes.clear();
      const std::string list = value();
      for (const char* m : {"make", "preserve", "feature", "repair"})
        if (list.find(m) != std::string::npos)
          modes.push_back(m[0] == 'm'   ? Mode::make
                          : m[0] == 'p' ? Mode::preserve
                          : m[0] == 'f' ? Mode::feature
                                        : Mode::repair);
      if (modes.empty()) {
        std::fprintf(stderr, "delmesh_soak: no mode in --modes\n");
        return 2;
      }
    } else {
      std::fprintf(
          stderr,
          "usage: delmesh_soak [--cases N] [--seed S] [--first K] [--timeout S] [--modes LIST]\n");
      return 2;
    }
  }
  struct Tally {
    std::size_t cases = 0, converged = 0, stopped = 0, zero_area = 0, empty = 0, refused = 0,
                failed = 0,
                crashed = 0, timed_out = 0, faces = 0;
    double seconds = 0, slowest = 0;
  };
  std::map<std::string, Tally> tally;
  std::vector<std::string> findings;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = first; k < first + cases; ++k) {
    const Mode mode = modes[(k / 8) % modes.size()];
    int fds[2];
    if (pipe(fds) != 0) {
      std::perror("pipe");
      return 1;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    const auto c0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
      std::perror("fork");
      return 1;
    }
    if (pid == 0) {
      close(fds[0]);
      alarm(timeout);
      std::map<std::string, std::size_t> info;
      int code = 0;
      try {
        code = run_case(seed, k, mode, info);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "  exception: %s\n", e.what());
        code = 1;
      }
      char msg[64] = {};
      std::snprintf(msg, sizeof msg, "%zu %s", info["faces"], stop_status);
      (void)!write(fds[1], msg, sizeof msg);
      std::_Exit(code);
    }
    close(fds[1]);
    char msg[64] = {};
    (void)!read(fds[0], msg, sizeof msg - 1);
    char* rest = nullptr;
    const std::size_t faces = std::strtoull(msg, &rest, 10);
    const std::string why = rest != nullptr && *rest == ' ' ? rest + 1 : "";
    close(fds[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    Tally& t = tally[name(mode)];
    ++t.cases;
    t.faces += faces;
    t.seconds += secs;
    t.slowest = std::max(t.slowest, secs);
    const std::string id = "case " + std::to_string(k) + " (" + name(mode) + ", " +
                           delmesh::to_string(delmesh::all_families()[k % 8]) + ")";
    if (WIFSIGNALED(st)) {
      if (WTERMSIG(st) == SIGALRM) {
        ++t.timed_out;
        findings.push_back(id + ": over " + std::to_string(timeout) + " s");
      } else {
        ++t.crashed;
        findings.push_back(id + ": signal " + std::to_string(WTERMSIG(st)));
      }
    } else {
      switch (WEXITSTATUS(st)) {
        case 0:
          ++t.converged;
          break;
        case 3:
          ++t.stopped;
          findings.push_back(id + ": stopped, " + why);
          break;
        case 4:
          ++t.zero_area;
          break;
        case 5:
          ++t.empty;
          findings.push_back(id + ": repair left no face");
          break;
        case 6:
          ++t.refused;
          break;
        default:
          ++t.failed;
          findings.push_back(id + ": verification failed");
          break;
      }
    }
    if ((k - first + 1) % 1000 == 0)
      std::fprintf(stderr, "delmesh_soak: %zu cases\n", k - first + 1);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("seed %llu, cases %zu..%zu, limit %u s per case, %.1f s in all\n",
              static_cast<unsigned long long>(seed), first, first + cases - 1, timeout, total);
  std::printf(
      "| mode | cases | converged | stopped | zero-area input | nothing left | range refused | failed | "
      "crashed | timed out | faces (mean) | s (mean) | s (slowest) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool bad = false;
  for (const auto& [m, t] : tally) {
    std::printf(
        "| %s | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %.0f | %.4f | %.2f |\n", m.c_str(),
        t.cases, t.converged, t.stopped, t.zero_area, t.empty, t.refused, t.failed, t.crashed,
        t.timed_out,
        static_cast<double>(t.faces) / static_cast<double>(std::max<std::size_t>(1, t.cases)),
        t.seconds / static_cast<double>(std::max<std::size_t>(1, t.cases)), t.slowest);
    bad = bad || t.failed || t.crashed || t.timed_out;
  }
  for (const std::string& f : findings) std::printf("- %s\n", f.c_str());
  return bad ? 1 : 0;
}
