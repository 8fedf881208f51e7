#include "delmesh/stats/distance.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "delmesh/core/errors.h"
#include "geometry/power_scale.h"

namespace delmesh {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<CgalTriangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr std::size_t kAutoMinSamples = 100000;
constexpr std::size_t kAutoMaxSamples = 10000000;
constexpr std::size_t kAutoSamplesPerFace = 10;
constexpr std::size_t kMaxEdgeSamplesPerEdge = 10;
// Samples per parallel task: large enough to amortize scheduling, small
// enough for two cores to balance. Partial results are combined in block
// order, so the sums do not depend on the thread schedule.
constexpr std::size_t kBlock = 2048;
// Blocks between two calls of DistanceOptions::on_progress: 2^17 samples,
// a fraction of a second.
constexpr std::size_t kRound = 64;

// --- deterministic random numbers ------------------------------------------

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ull;

// splitmix64's output function (Steele, Lea, Flood 2014).
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The k-th output of the splitmix64 sequence seeded with `key`: random access,
// so that sample i gets the same numbers whichever thread draws it.
double uniform01(std::uint64_t key, std::uint64_t k) {
  return static_cast<double>(mix64(key + (k + 1) * kGolden) >> 11) * 0x1.0p-53;  // [0, 1)
}

// --- input checks ----------------------------------------------------------

void check_input(std::span<const Vec3> pos, std::span<const Triangle> tri, const char* name) {
  if (tri.empty()) throw InputError(fmt::format("mesh {}: no triangle", name));
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (!pos[i].allFinite()) {
      throw InputError(fmt::format("mesh {}: vertex {} has a non-finite coordinate", name, i));
    }
  }
  for (std::size_t f = 0; f < tri.size(); ++f) {
    for (const std::uint32_t v : tri[f]) {
      if (v >= pos.size()) {
        throw InputError(
            fmt::format("mesh {}: triangle {} uses vertex {}, but there are {} vertices", name, f,
                        v, pos.size()));
      }
    }
  }
}

// --- sampling (Metro: vertices, edges, faces) ------------------------------

// The samples of one surface as a random-access sequence: vertex samples,
// then edge samples, then face samples. point(i) depends only on i, the mesh
// and the key.
class SurfaceSampler {
 public:
  SurfaceSampler(std::span<const Vec3> pos, std::span<const Triangle> tri,
                 const DistanceOptions& options, std::uint64_t key)
      : pos_(pos), tri_(tri), key_(key) {
    face_samples_ = options.samples;
    if (face_samples_ == 0) {
      face_samples_ =
          std::min(std::max(kAutoSamplesPerFace * tri.size(), kAutoMinSamples), kAutoMaxSamples);
    }
    collect_vertices();
    if (!options.vertices) vertices_.clear();
    cumulative_area_.resize(tri.size());
    double area = 0.0;
    for (std::size_t f = 0; f < tri.size(); ++f) {
      const Vec3& a = pos[tri[f][0]];
      area += 0.5 * (pos[tri[f][1]] - a).cross(pos[tri[f][2]] - a).norm();
      cumulative_area_[f] = area;
      if (cumulative_area_[f] > (f == 0 ? 0.0 : cumulative_area_[f - 1])) last_positive_face_ = f;
    }
    area_ = area;
    if (options.edges && area_ > 0.0) collect_edges();
  }

  [[nodiscard]] std::size_t vertex_samples() const { return vertices_.size(); }
  [[nodiscard]] std::size_t edge_samples() const { return edge_first_.back(); }
  [[nodiscard]] std::size_t face_samples() const { return face_samples_; }
  [[nodiscard]] std::size_t size() const {
    return vertex_samples() + edge_samples() + face_samples();
  }
  [[nodiscard]] const std::vector<std::uint32_t>& used_vertices() const { return used_; }

  [[nodiscard]] Vec3 point(std::size_t i) const {
    if (i < vertices_.size()) return pos_[vertices_[i]];
    i -= vertices_.size();
    if (i < edge_samples()) return edge_point(i);
    return face_point(i - edge_samples());
  }

 private:
  void collect_vertices() {
    std::vector<bool> used(pos_.size(), false);
    for (const Triangle& t : tri_) {
      for (const std::uint32_t v : t) used[v] = true;
    }
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (used[v]) used_.push_back(static_cast<std::uint32_t>(v));
    }
    vertices_ = used_;
  }

  // Every edge once, as (smaller, larger) vertex index, with points strictly
  // inside it, evenly spaced. The linear density is the square root of the
  // areal density of the face samples, so edge and face samples are equally
  // spaced (Metro); the fractional parts carry over from edge to edge (in key
  // order), so short edges of a fine mesh still get their share and the total
  // is floor(total edge length * density). Edges with no sample are dropped.
  void collect_edges() {
    std::vector<std::uint64_t> keys;
    keys.reserve(3 * tri_.size());
    for (const Triangle& t : tri_) {
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t a = t[k];
        const std::uint64_t b = t[(k + 1) % 3];
        if (a != b) keys.push_back(std::min(a, b) << 32 | std::max(a, b));
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

    double density = std::sqrt(static_cast<double>(face_samples_) / area_);
    // A needle-like mesh (long edges, tiny area) would get huge edge counts.
    // A mesh of fair triangles gets about 2 sqrt(edges * samples), which is
    // below this bound.
    const double limit =
        static_cast<double>(std::max(face_samples_, kMaxEdgeSamplesPerEdge * keys.size()));
    double total_length = 0.0;
    for (const std::uint64_t key : keys) total_length += edge_vector(key).norm();
    if (total_length * density > limit) density = limit / total_length;
    double wanted = 0.0;  // samples due so far, with the fraction
    for (const std::uint64_t key : keys) {
      wanted += edge_vector(key).norm() * density;
      const auto due = static_cast<std::uint64_t>(std::floor(wanted));
      if (due == edge_first_.back()) continue;
      edges_.push_back(key);
      edge_first_.push_back(due);
    }
  }

  [[nodiscard]] Vec3 edge_vector(std::uint64_t key) const {
    return pos_[key & 0xffffffffu] - pos_[key >> 32];
  }

  [[nodiscard]] Vec3 edge_point(std::size_t i) const {
    const auto it = std::upper_bound(edge_first_.begin(), edge_first_.end(), i);
    const auto e = static_cast<std::size_t>(it - edge_first_.begin()) - 1;
    const std::uint64_t n = edge_first_[e + 1] - edge_first_[e];
    const std::uint64_t k = i - edge_first_[e];
    const double t = static_cast<double>(k + 1) / static_cast<double>(n + 1);
    const Vec3& a = pos_[edges_[e] >> 32];
    const Vec3& b = pos_[edges_[e] & 0xffffffffu];
    return (1.0 - t) * a + t * b;
  }

  // Sample i lies in the i-th of face_samples_ equal slices of the cumulative
  // area (stratified), at a uniformly random point of the face it falls in.
  [[nodiscard]] Vec3 face_point(std::size_t i) const {
    const double n = static_cast<double>(face_samples_);
    std::size_t f = 0;
    if (area_ > 0.0) {
      const double slice = (static_cast<double>(i) + uniform01(key_, 3 * i)) / n * area_;
      const auto it = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), slice);
      f = std::min(static_cast<std::size_t>(it - cumulative_area_.begin()), last_positive_face_);
    } else {  // zero area: every face the same share
      f = std::min(
          static_cast<std::size_t>(static_cast<double>(i) / n * static_cast<double>(tri_.size())),
          tri_.size() - 1);
    }
    // Uniform in the triangle: the square root makes the density area-uniform.
    const double s = std::sqrt(uniform01(key_, 3 * i + 1));
    const double r = uniform01(key_, 3 * i + 2);
    const Triangle& t = tri_[f];
    return (1.0 - s) * pos_[t[0]] + (s * (1.0 - r)) * pos_[t[1]] + (s * r) * pos_[t[2]];
  }

  std::span<const Vec3> pos_;
  std::span<const Triangle> tri_;
  std::uint64_t key_;
  std::size_t face_samples_ = 0;
  std::vector<std::uint32_t> used_;              // vertices used by a face
  std::vector<std::uint32_t> vertices_;          // vertex samples (used_, or none)
  std::vector<std::uint64_t> edges_;             // sampled edges, (a << 32 | b)
  std::vector<std::uint64_t> edge_first_ = {0};  // prefix sums of edge sample counts
  std::vector<double> cumulative_area_;
  std::size_t last_positive_face_ = 0;
  double area_ = 0.0;
};

// --- closest points ----------------------------------------------------------

Point to_point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

// The triangles of a mesh for the AABB tree. A triangle whose supporting plane
// is degenerate (collinear or coincident corners) is stored as its longest
// edge (p, q, q), ordered so that CGAL's segment fallback, which picks a side
// by its largest signed coordinate difference, picks [p, q].
std::vector<CgalTriangle> tree_triangles(std::span<const Vec3> pos, std::span<const Triangle> tri) {
  std::vector<CgalTriangle> out;
  out.reserve(tri.size());
  for (const Triangle& t : tri) {
    const Point a = to_point(pos[t[0]]);
    const Point b = to_point(pos[t[1]]);
    const Point c = to_point(pos[t[2]]);
    CgalTriangle triangle(a, b, c);
    if (triangle.supporting_plane().is_degenerate()) {
      std::array<Point, 3> v = {a, b, c};
      int longest = 0;
      double longest_sq = -1.0;
      for (int k = 0; k < 3; ++k) {
        const double sq = CGAL::squared_distance(v[k], v[(k + 1) % 3]);
        if (sq > longest_sq) {
          longest_sq = sq;
          longest = k;
        }
      }
      Point p = v[longest];
      Point q = v[(longest + 1) % 3];
      const auto d = q - p;
      if (std::max({d.x(), d.y(), d.z()}) <= 0.0) std::swap(p, q);
      triangle = CgalTriangle(p, q, q);
    }
    out.push_back(triangle);
  }
  return out;
}

struct Partial {
  double max = 0.0;
  double sum = 0.0;
  double sum_sq = 0.0;
};

struct Sums {
  double max = 0.0;
  double sum = 0.0;
  double sum_sq = 0.0;
  std::size_t count = 0;
};

// DistanceOptions::on_progress, with the samples of both directions.
struct Progress {
  const std::function<void(std::size_t, std::size_t)>& hook;
  std::size_t done = 0, total = 0;
};

// Distances from every sample of `sampler` to the surface in `tree`; the
// blocks in rounds of kRound, the hook called after each, if there is one.
Sums query(const SurfaceSampler& sampler, const Tree& tree, Progress& progress) {
  const std::size_t n = sampler.size();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<Partial> partials(blocks);
  const std::size_t round = progress.hook ? kRound : std::max<std::size_t>(blocks, 1);
  for (std::size_t first = 0; first < blocks; first += round) {
    const std::size_t last = std::min(blocks, first + round);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last), [&](const auto& range) {
      for (std::size_t b = range.begin(); b != range.end(); ++b) {
        Partial part;
        const std::size_t end = std::min(n, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < end; ++i) {
          const Point p = to_point(sampler.point(i));
          // The search starts from the nearest triangle corner found in the
          // tree's kd-tree (accelerate_distance_queries). Starting from the
          // previous sample's closest point instead was about 2x slower on the
          // horse: samples in face order are not close enough to each other.
          const Point c = tree.closest_point(p);
          const double sq = CGAL::squared_distance(p, c);
          const double d = std::sqrt(sq);
          part.max = std::max(part.max, d);
          part.sum += d;
          part.sum_sq += sq;
        }
        partials[b] = part;
      }
    });
    if (progress.hook) progress.hook(progress.done + std::min(n, last * kBlock), progress.total);
  }
  progress.done += n;
  Sums sums;
  for (const Partial& p : partials) {  // block order: deterministic
    sums.max = std::max(sums.max, p.max);
    sums.sum += p.sum;
    sums.sum_sq += p.sum_sq;
  }
  sums.count = n;
  return sums;
}

OneSidedDistance one_sided(const SurfaceSampler& sampler, const Sums& sums) {
  OneSidedDistance out;
  out.max = sums.max;
  const auto n = static_cast<double>(sums.count);
  out.mean = sums.count > 0 ? sums.sum / n : 0.0;
  out.rms = sums.count > 0 ? std::sqrt(sums.sum_sq / n) : 0.0;
  out.samples = sums.count;
  out.vertex_samples = sampler.vertex_samples();
  out.edge_samples = sampler.edge_samples();
  out.face_samples = sampler.face_samples();
  return out;
}

double bbox_diagonal(std::span<const Vec3> pos, const std::vector<std::uint32_t>& used) {
  Eigen::AlignedBox3d box;
  for (const std::uint32_t v : used) box.extend(pos[v]);
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

double percent(double value, double diagonal) {
  return diagonal > 0.0 ? 100.0 * value / diagonal : 0.0;
}

DistanceReport unscaled_distance(std::span<const Vec3> pos_a, std::span<const Triangle> tri_a,
                                 std::span<const Vec3> pos_b, std::span<const Triangle> tri_b,
                                 const DistanceOptions& options) {
  const auto start = std::chrono::steady_clock::now();

  // Independent streams per direction, both derived from the seed.
  const std::uint64_t key = mix64(options.seed);
  const SurfaceSampler samples_a(pos_a, tri_a, options, mix64(key ^ 0x0a0a0a0a0a0a0a0aull));
  const SurfaceSampler samples_b(pos_b, tri_b, options, mix64(key ^ 0x0b0b0b0b0b0b0b0bull));

  const std::vector<CgalTriangle> triangles_a = tree_triangles(pos_a, tri_a);
  const std::vector<CgalTriangle> triangles_b = tree_triangles(pos_b, tri_b);
  Tree tree_a(triangles_a.begin(), triangles_a.end());
  Tree tree_b(triangles_b.begin(), triangles_b.end());
  // Build both trees and their kd-trees of hints before the parallel
  // queries, which then only read them. The kd-tree is built lazily by its
  // first search (with a racy check), hence one query here.
  const auto prepare = [](Tree& tree, const std::vector<CgalTriangle>& triangles) {
    tree.build();
    tree.accelerate_distance_queries();
    (void)tree.closest_point(triangles.front().vertex(0));
  };
  tbb::parallel_invoke([&] { prepare(tree_a, triangles_a); },
                       [&] { prepare(tree_b, triangles_b); });

  Progress progress{options.on_progress, 0, samples_a.size() + samples_b.size()};
  const Sums forward = query(samples_a, tree_b, progress);
  const Sums backward = query(samples_b, tree_a, progress);

  DistanceReport report;
  report.forward = one_sided(samples_a, forward);
  report.backward = one_sided(samples_b, backward);
  report.hausdorff = std::max(forward.max, backward.max);
  report.bbox_diagonal = bbox_diagonal(pos_a, samples_a.used_vertices());
  const auto total = static_cast<double>(forward.count + backward.count);
  report.mean = (forward.sum + backward.sum) / total;
  report.rms = std::sqrt((forward.sum_sq + backward.sum_sq) / total);
  report.hausdorff_pct = percent(report.hausdorff, report.bbox_diagonal);
  report.mean_pct = percent(report.mean, report.bbox_diagonal);
  report.rms_pct = percent(report.rms, report.bbox_diagonal);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace

DistanceReport mesh_distance(std::span<const Vec3> pos_a, std::span<const Triangle> tri_a,
                             std::span<const Vec3> pos_b, std::span<const Triangle> tri_b,
                             const DistanceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_input(pos_a, tri_a, "A");
  check_input(pos_b, tri_b, "B");
  // Coordinates near 1e200 or 1e-200 overflow or underflow the areas and the
  // squared distances: both meshes are measured scaled by one power of two
  // and the lengths scaled back; the percentages do not change. The scaling
  // need not give every coordinate back exactly (a measurement, not a
  // decision), so a mesh that spans 1e-300 to 1e300 is measured too.
  const int k = detail::positions_scale({pos_a, pos_b}, /*exact=*/false);
  if (k == 0) return unscaled_distance(pos_a, tri_a, pos_b, tri_b, options);
  std::vector<Vec3> a(pos_a.begin(), pos_a.end()), b(pos_b.begin(), pos_b.end());
  detail::scale_positions(a, k);
  detail::scale_positions(b, k);
  DistanceReport r = unscaled_distance(a, tri_a, b, tri_b, options);
  for (double* x :
       {&r.forward.max, &r.forward.mean, &r.forward.rms, &r.backward.max, &r.backward.mean,
        &r.backward.rms, &r.hausdorff, &r.bbox_diagonal, &r.mean, &r.rms})
    *x = std::ldexp(*x, -k);
  if (!std::isfinite(r.bbox_diagonal) || !std::isfinite(r.hausdorff)) {
    throw InputError(fmt::format(
        "the meshes span more than the double range (bounding-box diagonal {:.3g} of A, "
        "distance {:.3g}): no length can be reported; scale them down",
        r.bbox_diagonal, r.hausdorff));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

DistanceReport mesh_distance(const HalfedgeMesh& mesh_a, const Positions& pos_a,
                             const HalfedgeMesh& mesh_b, const Positions& pos_b,
                             const DistanceOptions& options) {
  // validate_position_count's rule and message, naming the mesh.
  const auto check = [](const char* name, const HalfedgeMesh& mesh, const Positions& pos) {
    if (pos.size() != mesh.num_vertices())
      throw InputError(fmt::format("mesh {}: {} positions for {} vertices", name, pos.size(),
                                   mesh.num_vertices()));
  };
  check("A", mesh_a, pos_a);
  check("B", mesh_b, pos_b);
  const std::vector<Triangle> tri_a = mesh_a.triangles();
  const std::vector<Triangle> tri_b = mesh_b.triangles();
  return mesh_distance(pos_a.raw(), tri_a, pos_b.raw(), tri_b, options);
}

}  // namespace delmesh
