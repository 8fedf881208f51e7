#pragma once
// Shared by the delaunay tests: a checked run of make_delaunay that asserts
// every postcondition that holds for every input and every option set, with
// references computed here (Heron areas in long double, test::independent_*
// for the Delaunay tests, the face list for counts), and exact planar helpers.

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "delmesh/core/validate.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/predicates.h"
#include "delmesh/stats/angle_stats.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh::test {

/// The corpus meshes under shared/meshes and shared/meshes/coarse (names
/// relative to shared/meshes, sorted; cow.obj left out), or {"none"} when
/// the folder is absent, for a parameterized suite that then skips.
inline std::vector<std::string> corpus_names() {
  std::vector<std::string> names;
  if (const auto shared = shared_dir()) {
    const auto dir = *shared / "meshes";
    for (const char* sub : {"", "coarse"}) {
      if (!std::filesystem::is_directory(dir / sub)) continue;
      for (const auto& e : std::filesystem::directory_iterator(dir / sub)) {
        const std::string ext = e.path().extension().string();
        if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") continue;
        const std::string name = e.path().filename().string();
        if (name == "cow.obj") continue;  // non-manifold (MANIFEST)
        names.push_back(std::string(sub).empty() ? name : std::string(sub) + "/" + name);
      }
    }
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) names.emplace_back("none");
  return names;
}

/// A gtest parameter name for a corpus name ("coarse/knot.off" -> "coarse_knot_off").
inline std::string corpus_param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// --- references ---------------------------------------------------------------------

/// Sum of the face areas by Kahan's stable Heron formula in long double.
inline long double heron_area(const HalfedgeMesh& m, const Positions& pos) {
  long double sum = 0;
  for (const Triangle& t : m.triangles()) {
    const Vec3 &a = pos[Vertex(t[0])], &b = pos[Vertex(t[1])], &c = pos[Vertex(t[2])];
    auto len = [](const Vec3& x, const Vec3& y) {
      long double s = 0;
      for (int i = 0; i < 3; ++i) {
        const long double d = static_cast<long double>(x[i]) - static_cast<long double>(y[i]);
        s += d * d;
      }
      return std::sqrt(s);
    };
    long double s[3] = {len(b, c), len(a, c), len(a, b)};
    std::sort(s, s + 3, [](long double x, long double y) { return x > y; });
    const long double A = s[0], B = s[1], C = s[2];
    const long double p = (A + (B + C)) * (C - (A - B)) * (C + (A - B)) * (A + (B - C));
    sum += 0.25L * std::sqrt(std::max<long double>(0, p));
  }
  return sum;
}

/// Violations the run must have removed, counted by the independent check.
inline std::size_t independent_violations(const HalfedgeMesh& m, const Positions& pos,
                                          BoundaryMode mode) {
  const IndependentCheck c = independent_check(m, pos);
  return c.nld_interior + (mode == BoundaryMode::split ? c.obtuse_boundary : 0);
}

inline std::size_t unreferenced_vertices(const IndexedMesh& in) {
  std::vector<bool> used(in.positions.size(), false);
  for (const Triangle& t : in.triangles)
    for (std::uint32_t v : t) used[v] = true;
  return static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
}

/// Moves every z by a normal deviate of `sigma` (seeded): a planar mesh
/// becomes nearly flat, no four of its points coplanar.
inline void jitter_z(IndexedMesh& m, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  for (Vec3& p : m.positions) p.z() += normal(rng);
}

// --- a checked run ----------------------------------------------------------------------

struct CheckedRun {
  MeshWithPositions m;
  MakeDelaunayReport report;
  std::vector<PassProgress> passes;     ///< the reports at the end of each pass
  std::vector<long double> pass_areas;  ///< Heron area of the mesh at each of them
  /// Reports from inside a pass (done false), with the number of passes
  /// reported done before each.
  std::vector<std::pair<PassProgress, std::size_t>> running;
  std::size_t input_edges = 0;
};

/// Builds `in`, runs make_delaunay with `options` (recording every pass; a
/// caller's on_pass is still called) and checks with gtest every property
/// that must hold for any run, converged or not:
///  - the mesh is valid, positions match it in size and are all finite, and
///    no face has two vertices at the same position or three on one line;
///  - input vertices keep their index and their exact bits, new ones are
///    appended, isolated input vertices stay isolated;
///  - the report's counts equal the mesh's, before and after; vertices_added
///    equals the splits (1 per 2-exposed, boundary or feature split, 3 per 3-
///    or 4-exposed repair) less vertices_removed (pruned; only with
///    preserve_geometry, prune and the lens rule), and the face and edge
///    growth is what the net splits make (2 faces and 3 edges per interior
///    split, 1 and 2 per boundary one);
///  - Euler characteristic, components and boundary loops are unchanged;
///  - nld_edges_before / nld_edges_remaining equal the independent check on
///    input / output, and status is converged exactly when none remain, in
///    which case check_delaunay agrees;
///  - area_before / area_after match Heron's areas, and the surface area never
///    increases from one pass to the next (relative slack 1e-12 for rounding);
///  - angles_before / angles_after equal a full pass of angle_stats over the
///    input / output (the preserving runner updates them where faces changed);
///  - the per-pass progress adds up to the report;
///  - a second run without statistics and without progress (the library's
///    default, whose final check re-tests only the edges the run changed)
///    gives the same mesh, bit for bit, and the same counts, with zero
///    statistics.
inline CheckedRun run_checked(const IndexedMesh& in, MakeDelaunayOptions options = {}) {
  MeshWithPositions plain = build(in);
  MakeDelaunayReport pr;
  {
    MakeDelaunayOptions o = options;
    o.statistics = false;
    o.on_pass = {};
    EXPECT_NO_THROW(pr = make_delaunay(plain.mesh, plain.positions, o));
  }
  options.statistics = true;
  CheckedRun run;
  run.m = build(in);
  HalfedgeMesh& mesh = run.m.mesh;
  Positions& pos = run.m.positions;
  run.input_edges = mesh.num_edges();
  const Topology topo_before = topology(mesh);
  const std::size_t nld_before = independent_violations(mesh, pos, options.boundary);
  const long double area_before = heron_area(mesh, pos);
  const AngleStats angles_in = angle_stats(mesh, pos);

  auto caller = options.on_pass;
  const std::thread::id caller_thread = std::this_thread::get_id();
  options.on_pass = [&run, caller, caller_thread](const PassProgress& p) {
    EXPECT_EQ(std::this_thread::get_id(), caller_thread) << "on_pass on another thread";
    if (p.done) {
      run.passes.push_back(p);
      run.pass_areas.push_back(heron_area(run.m.mesh, run.m.positions));
    } else {  // the other thread may be swapping: no look at the mesh
      run.running.emplace_back(p, run.passes.size());
    }
    if (caller) caller(p);
  };
  EXPECT_NO_THROW(run.report = make_delaunay(mesh, pos, options));
  const MakeDelaunayReport& r = run.report;

  // Structure and positions.
  EXPECT_EQ(validation_problems(mesh), "");
  EXPECT_EQ(pos.size(), mesh.num_vertices());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_TRUE(pos.raw()[i].allFinite()) << "vertex " << i << " = " << pos.raw()[i].transpose();
    if (!pos.raw()[i].allFinite()) break;
  }
  const std::size_t n_in = in.positions.size();
  EXPECT_GE(pos.size(), n_in);
  if (pos.size() >= n_in) {
    EXPECT_EQ(std::memcmp(pos.raw().data(), in.positions.data(), n_in * sizeof(Vec3)), 0)
        << "input vertices moved";
  }
  // make_delaunay rejects a face with two vertices at one position; its output
  // must not contain one either.
  std::size_t coincident = 0;
  for (const Triangle& t : mesh.triangles())
    coincident += pos[Vertex(t[0])] == pos[Vertex(t[1])] ||
                  pos[Vertex(t[1])] == pos[Vertex(t[2])] || pos[Vertex(t[2])] == pos[Vertex(t[0])];
  EXPECT_EQ(coincident, 0u) << "output faces with coincident vertices";
  // Nor a face of zero area (three corners on a line, exactly): no swap or
  // split makes one (docs/design.md, "Swaps that would make a zero-area face").
  std::size_t zero_area = 0;
  for (const Triangle& t : mesh.triangles())
    zero_area += collinear(pos[Vertex(t[0])], pos[Vertex(t[1])], pos[Vertex(t[2])]);
  EXPECT_EQ(zero_area, 0u) << "output faces of zero area";
  const std::size_t isolated_in = unreferenced_vertices(in);
  std::size_t isolated_out = 0;
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i)
    isolated_out += mesh.is_isolated(Vertex(static_cast<std::uint32_t>(i)));
  EXPECT_EQ(isolated_out, isolated_in);

  // Counts.
  EXPECT_EQ(r.input.vertices, n_in);
  EXPECT_EQ(r.input.faces, in.triangles.size());
  EXPECT_EQ(r.input.edges, run.input_edges);
  EXPECT_EQ(r.input.isolated_vertices, isolated_in);
  EXPECT_EQ(r.output.vertices, mesh.num_vertices());
  EXPECT_EQ(r.output.edges, mesh.num_edges());
  EXPECT_EQ(r.output.faces, mesh.num_faces());
  EXPECT_EQ(r.output.isolated_vertices, isolated_out);
  EXPECT_EQ(r.vertices_added, mesh.num_vertices() - n_in);
  const RefinementCounts& k = r.refined;
  // Pruning removes only vertices on creases (interior), each taking back
  // the two faces and three edges its split made.
  const std::size_t made = k.exposed2 + k.boundary + k.feature + 3 * (k.exposed3 + k.exposed4);
  EXPECT_EQ(r.vertices_added + r.vertices_removed, made);
  EXPECT_EQ(k.total(), k.exposed2 + k.exposed3 + k.exposed4 + k.boundary + k.feature);
  if (!options.preserve_geometry || !options.prune || options.split_rule != SplitRule::lens) {
    EXPECT_EQ(r.vertices_removed, 0u);
  }
  if (r.vertices_added >= k.boundary) {
    const std::size_t interior = r.vertices_added - k.boundary;  // net
    EXPECT_EQ(mesh.num_faces(), in.triangles.size() + 2 * interior + k.boundary);
    EXPECT_EQ(mesh.num_edges(), run.input_edges + 3 * interior + 2 * k.boundary);
  }
  if (options.boundary == BoundaryMode::keep) {
    EXPECT_EQ(k.boundary, 0u);
  }
  if (options.feature_threshold == -std::numeric_limits<double>::infinity() &&
      !options.preserve_geometry && options.fixed_edges.empty()) {
    EXPECT_EQ(k.feature, 0u);
  }
  EXPECT_EQ(topology(mesh), topo_before);

  // Delaunay status, decided by the independent check.
  const std::size_t remaining = independent_violations(mesh, pos, options.boundary);
  EXPECT_EQ(r.nld_edges_before, nld_before);
  EXPECT_EQ(r.nld_edges_remaining, remaining);
  EXPECT_EQ(r.converged(), remaining == 0) << "status " << to_string(r.status);
  EXPECT_EQ(r.status == MakeDelaunayStatus::converged, r.converged());
  const CheckReport check = check_delaunay(mesh, pos, options.boundary);
  EXPECT_EQ(check.is_delaunay, remaining == 0);
  if (options.max_passes >= 0) {
    EXPECT_LE(r.passes, options.max_passes);
  }

  // Angles.
  auto expect_same_angles = [](const AngleStats& got, const AngleStats& want, const char* what) {
    EXPECT_EQ(got.corners, want.corners) << what;
    EXPECT_EQ(got.min_deg, want.min_deg) << what;
    EXPECT_EQ(got.max_deg, want.max_deg) << what;
    EXPECT_EQ(got.pct_below_30, want.pct_below_30) << what;
    EXPECT_EQ(got.pct_above_120, want.pct_above_120) << what;
  };
  expect_same_angles(r.angles_before, angles_in, "angles_before");
  expect_same_angles(r.angles_after, angle_stats(mesh, pos), "angles_after");

  // Areas.
  const long double area_after = heron_area(mesh, pos);
  EXPECT_NEAR(r.area_before, static_cast<double>(area_before),
              1e-12 * static_cast<double>(area_before));
  EXPECT_NEAR(r.area_after, static_cast<double>(area_after),
              1e-12 * static_cast<double>(area_after));
  // Theorem 3: swaps never increase the area, splits keep it (up to the
  // rounding of the split point): both the reported running area and the
  // actual area of the mesh at every pass.
  double previous = r.area_before;
  long double previous_actual = area_before;
  for (std::size_t i = 0; i < run.passes.size(); ++i) {
    const PassProgress& p = run.passes[i];
    EXPECT_LE(p.area, previous * (1 + 1e-12)) << "reported area grew in pass " << p.pass;
    EXPECT_LE(run.pass_areas[i], previous_actual * (1 + 1e-12L)) << "area grew in pass " << p.pass;
    EXPECT_NEAR(p.area, static_cast<double>(run.pass_areas[i]), 1e-12 * r.area_before)
        << "pass " << p.pass;
    previous = p.area;
    previous_actual = run.pass_areas[i];
  }
  EXPECT_LE(r.area_after, r.area_before * (1 + 1e-12));

  // Passes add up.
  EXPECT_EQ(run.passes.size(), static_cast<std::size_t>(r.passes));
  std::size_t swaps = 0, refinements = 0, vertices = n_in;
  for (std::size_t i = 0; i < run.passes.size(); ++i) {
    const PassProgress& p = run.passes[i];
    EXPECT_EQ(p.pass, static_cast<int>(i + 1));
    EXPECT_GE(p.vertices, vertices);
    vertices = p.vertices;
    swaps += p.swaps;
    refinements += p.refinements;
  }
  EXPECT_EQ(swaps, r.swaps);
  EXPECT_EQ(refinements, k.total());
  // A report inside a pass belongs to the pass under way and counts no more
  // swaps and refinements than it ends with, nor fewer than an earlier
  // report of it.
  std::size_t last_swaps = 0, last_refinements = 0;
  int last_pass = 0;
  for (const auto& [p, done_before] : run.running) {
    EXPECT_EQ(p.pass, static_cast<int>(done_before + 1));
    if (p.pass != last_pass) last_swaps = last_refinements = 0;
    EXPECT_GE(p.swaps, last_swaps) << "pass " << p.pass;
    EXPECT_GE(p.refinements, last_refinements) << "pass " << p.pass;
    if (done_before < run.passes.size()) {
      EXPECT_LE(p.swaps, run.passes[done_before].swaps);
      EXPECT_LE(p.refinements, run.passes[done_before].refinements);
    }
    last_swaps = p.swaps;
    last_refinements = p.refinements;
    last_pass = p.pass;
  }
  if (!run.passes.empty()) {
    EXPECT_EQ(run.passes.back().vertices, mesh.num_vertices());
    EXPECT_NEAR(run.passes.back().area, r.area_after, 1e-12 * r.area_after);
  }

  // The default run: no statistics, no progress.
  EXPECT_EQ(plain.mesh.triangles(), mesh.triangles()) << "statistics changed the output";
  EXPECT_TRUE(plain.positions.raw() == pos.raw()) << "statistics changed the output";
  EXPECT_EQ(pr.status, r.status);
  EXPECT_EQ(pr.swaps, r.swaps);
  EXPECT_EQ(pr.passes, r.passes);
  EXPECT_EQ(pr.refined.total(), k.total());
  EXPECT_EQ(pr.nld_edges_before, r.nld_edges_before);
  EXPECT_EQ(pr.nld_edges_remaining, r.nld_edges_remaining);
  EXPECT_EQ(pr.angles_before.corners, 0u);
  EXPECT_EQ(pr.angles_after.corners, 0u);
  EXPECT_EQ(pr.area_before, 0.0);
  EXPECT_EQ(pr.area_after, 0.0);
  return run;
}

// --- surface preservation ----------------------------------------------------------------

// Plain-double vector helpers: this runs for every sample point against
// every nearby input face, and Eigen in a Debug build is slow.
struct D3 {
  double x, y, z;
};
inline D3 d3(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
inline D3 operator-(D3 a, D3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline D3 operator+(D3 a, D3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline D3 operator*(double s, D3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(D3 a, D3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline D3 cross(D3 a, D3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(D3 a) {
  return std::sqrt(dot(a, a));
}

/// Distance from x to segment [a, b].
inline double point_segment_distance(D3 x, D3 a, D3 b) {
  const D3 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(x - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(x - (a + t * d));
}

/// Distance from x to triangle (a, b, c): to its plane if x projects inside
/// (edge functions), otherwise to the nearest side. Written for slivers: the
/// side distances carry no cancellation, so a point on a side of a needle
/// triangle is at distance ~0.
inline double point_triangle_distance(D3 x, D3 a, D3 b, D3 c) {
  const D3 n = cross(b - a, c - a);
  const double nn = norm(n);
  if (nn > 0) {
    const double plane = dot(x - a, n) / nn;
    const D3 y = x - (plane / nn) * n;  // projection onto the plane
    if (dot(cross(b - a, y - a), n) >= 0 && dot(cross(c - b, y - b), n) >= 0 &&
        dot(cross(a - c, y - c), n) >= 0)
      return std::abs(plane);
  }
  return std::min({point_segment_distance(x, a, b), point_segment_distance(x, b, c),
                   point_segment_distance(x, c, a)});
}

/// Output faces with a sample point (vertex, centroid or edge midpoint) on no
/// input face (farther than 1e-9 of the bounding-box diagonal from all of
/// them; `relative_tolerance` sets that fraction). A face may straddle two input faces when a swap across their common
/// edge was exactly planar, hence points, not whole faces. Input faces are
/// bucketed in a uniform grid with cells of about two mean edge lengths.
inline std::size_t count_off_surface(const IndexedMesh& in, const HalfedgeMesh& out,
                                     const Positions& pos, bool report = true,
                                     double relative_tolerance = 1e-9) {
  Vec3 lo = in.positions[0], hi = in.positions[0];
  for (const Vec3& p : in.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm(), tol = relative_tolerance * diag;
  double edge_sum = 0;
  for (const Triangle& t : in.triangles)
    for (int k = 0; k < 3; ++k)
      edge_sum += (in.positions[t[k]] - in.positions[t[(k + 1) % 3]]).norm();
  const double cell =
      std::max(2 * edge_sum / (3.0 * static_cast<double>(in.triangles.size())), 1e-300);
  struct Cell {
    long long x, y, z;
  };
  auto cell_of = [&](D3 p) {
    return Cell{static_cast<long long>(std::floor((p.x - lo.x()) / cell)),
                static_cast<long long>(std::floor((p.y - lo.y()) / cell)),
                static_cast<long long>(std::floor((p.z - lo.z()) / cell))};
  };
  auto key = [](long long x, long long y, long long z) {
    return (x * 1000003LL + y) * 1000033LL + z;
  };
  std::vector<std::array<D3, 3>> faces;
  std::unordered_map<long long, std::vector<std::uint32_t>> grid;
  for (std::uint32_t f = 0; f < in.triangles.size(); ++f) {
    const Triangle& t = in.triangles[f];
    faces.push_back({d3(in.positions[t[0]]), d3(in.positions[t[1]]), d3(in.positions[t[2]])});
    Vec3 flo = in.positions[t[0]], fhi = flo;
    for (std::uint32_t v : t) {
      flo = flo.cwiseMin(in.positions[v]);
      fhi = fhi.cwiseMax(in.positions[v]);
    }
    const Cell c0 = cell_of(d3(flo) - D3{2 * tol, 2 * tol, 2 * tol}),
               c1 = cell_of(d3(fhi) + D3{2 * tol, 2 * tol, 2 * tol});
    for (long long x = c0.x; x <= c1.x; ++x)
      for (long long y = c0.y; y <= c1.y; ++y)
        for (long long z = c0.z; z <= c1.z; ++z) grid[key(x, y, z)].push_back(f);
  }
  auto on_input = [&](D3 x) {
    const Cell c = cell_of(x);
    const auto it = grid.find(key(c.x, c.y, c.z));
    if (it == grid.end()) return false;
    for (std::uint32_t f : it->second)
      if (point_triangle_distance(x, faces[f][0], faces[f][1], faces[f][2]) <= tol) return true;
    return false;
  };
  std::size_t off_surface = 0;
  for (const Triangle& t : out.triangles()) {
    const D3 a = d3(pos[Vertex(t[0])]), b = d3(pos[Vertex(t[1])]), c = d3(pos[Vertex(t[2])]);
    for (const D3& x :
         {a, b, c, (1.0 / 3) * (a + b + c), 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)}) {
      if (on_input(x)) continue;
      if (++off_surface <= 5 && report) {
        ADD_FAILURE() << "output face (" << t[0] << ", " << t[1] << ", " << t[2] << "): point ("
                      << x.x << ", " << x.y << ", " << x.z
                      << ") is on no input face: the surface moved";
      }
      break;
    }
  }
  return off_surface;
}

inline void expect_surface_preserved(const IndexedMesh& in, const HalfedgeMesh& out,
                                     const Positions& pos) {
  EXPECT_EQ(count_off_surface(in, out, pos), 0u);
  const MeshWithPositions input = build(in);
  const long double a_in = heron_area(input.mesh, input.positions), a_out = heron_area(out, pos);
  EXPECT_NEAR(static_cast<double>(a_out), static_cast<double>(a_in),
              1e-9 * static_cast<double>(a_in));
}

// --- exact planar helpers --------------------------------------------------------------

/// Exact sign of the 2D orientation of (a, b, c) (x, y only).
inline int orient2d_exact(const Vec3& a, const Vec3& b, const Vec3& c) {
  const mpq_class ax(a.x()), ay(a.y());
  const mpq_class det = (mpq_class(b.x()) - ax) * (mpq_class(c.y()) - ay) -
                        (mpq_class(b.y()) - ay) * (mpq_class(c.x()) - ax);
  return sgn(det);
}

/// Sign of the in-circle determinant: +1 if d is strictly inside the circle
/// through the counter-clockwise triangle (a, b, c), 0 on it, -1 outside.
/// A double evaluation decides when it is far from zero (a loose relative
/// threshold of 1e-10 of the permanent, far above the rounding error), GMP
/// otherwise.
inline int incircle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  {
    const double adx = a.x() - d.x(), ady = a.y() - d.y(), bdx = b.x() - d.x(), bdy = b.y() - d.y(),
                 cdx = c.x() - d.x(), cdy = c.y() - d.y();
    const double al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
    const double det =
        al * (bdx * cdy - bdy * cdx) + bl * (cdx * ady - cdy * adx) + cl * (adx * bdy - ady * bdx);
    const double perm = al * (std::abs(bdx * cdy) + std::abs(bdy * cdx)) +
                        bl * (std::abs(cdx * ady) + std::abs(cdy * adx)) +
                        cl * (std::abs(adx * bdy) + std::abs(ady * bdx));
    if (std::abs(det) > 1e-10 * perm) return det > 0 ? 1 : -1;
  }
  const mpq_class dx(d.x()), dy(d.y());
  const mpq_class adx = mpq_class(a.x()) - dx, ady = mpq_class(a.y()) - dy;
  const mpq_class bdx = mpq_class(b.x()) - dx, bdy = mpq_class(b.y()) - dy;
  const mpq_class cdx = mpq_class(c.x()) - dx, cdy = mpq_class(c.y()) - dy;
  const mpq_class al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy,
                  cl = cdx * cdx + cdy * cdy;
  const mpq_class det =
      al * (bdx * cdy - bdy * cdx) + bl * (cdx * ady - cdy * adx) + cl * (adx * bdy - ady * bdx);
  return sgn(det);
}

/// Twice the exact signed area of all faces (planar, x and y only).
inline mpq_class exact_signed_area2(const HalfedgeMesh& m, const Positions& pos) {
  mpq_class sum = 0;
  for (const Triangle& t : m.triangles()) {
    const Vec3 &a = pos[Vertex(t[0])], &b = pos[Vertex(t[1])], &c = pos[Vertex(t[2])];
    const mpq_class ax(a.x()), ay(a.y());
    sum += (mpq_class(b.x()) - ax) * (mpq_class(c.y()) - ay) -
           (mpq_class(b.y()) - ay) * (mpq_class(c.x()) - ax);
  }
  return sum;
}

/// Random flips of strictly convex quads (exact 2D orientation): turns any
/// planar triangulation into a random, typically far from Delaunay, one.
inline IndexedMesh scramble_planar(const IndexedMesh& in, std::uint64_t seed, int flips) {
  MeshWithPositions m = build(in);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(m.mesh.num_edges() - 1));
  for (int i = 0; i < flips; ++i) {
    const Edge e(pick(rng));
    if (!m.mesh.can_flip(e)) continue;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0), t = HalfedgeMesh::twin(h);
    const Vec3 &p = m.positions[m.mesh.tail(h)], &q = m.positions[m.mesh.tip(h)];
    const Vec3 &u = m.positions[m.mesh.tip(m.mesh.next(h))],
               &v = m.positions[m.mesh.tip(m.mesh.next(t))];
    // The new triangles (u, v, q) and (v, u, p) must be strictly counter-clockwise.
    if (orient2d_exact(u, v, q) > 0 && orient2d_exact(v, u, p) > 0) m.mesh.flip(e);
  }
  return {m.positions.raw(), m.mesh.triangles()};
}

/// A triangulation of the convex hull of `pts` (z = 0, in general position:
/// no three collinear) by an x-sorted sweep: each point is joined to every hull
/// edge it sees, which makes long slivers. All triangles counter-clockwise.
inline IndexedMesh sweep_triangulation(std::vector<Vec3> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  IndexedMesh out;
  out.positions = pts;
  // Hull as a counter-clockwise cycle of indices.
  std::vector<std::uint32_t> hull;
  if (orient2d_exact(pts[0], pts[1], pts[2]) > 0) {
    hull = {0, 1, 2};
  } else {
    hull = {0, 2, 1};
  }
  out.triangles.push_back({hull[0], hull[1], hull[2]});
  for (std::uint32_t i = 3; i < pts.size(); ++i) {
    const std::size_t n = hull.size();
    std::vector<bool> visible(n);
    for (std::size_t k = 0; k < n; ++k)
      visible[k] = orient2d_exact(pts[hull[k]], pts[hull[(k + 1) % n]], pts[i]) < 0;
    // The visible edges form one cyclic run; find its start.
    std::size_t start = 0;
    while (!(visible[start] && !visible[(start + n - 1) % n])) ++start;
    std::size_t count = 0;
    while (visible[(start + count) % n]) {
      const std::size_t k = (start + count) % n;
      out.triangles.push_back({hull[(k + 1) % n], hull[k], i});
      ++count;
    }
    // Replace the hull vertices strictly inside the visible run by i.
    std::vector<std::uint32_t> next;
    for (std::size_t j = 0; j <= n - count; ++j) next.push_back(hull[(start + count + j) % n]);
    next.push_back(i);
    hull = next;
  }
  return out;
}

}  // namespace delmesh::test
