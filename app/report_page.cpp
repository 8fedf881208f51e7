// The report page's data: the layers of each side, the preview of a large
// surface, base64, and the page around the data.

#include "report_page.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include "delmesh/core/growth.h"
#include "delmesh/operators/voronoi.h"
#include "delmesh/stats/point_distance.h"
#include "delmesh/stats/surface_quality.h"

namespace delmesh::cli {

namespace {

using json = nlohmann::ordered_json;

// A double as the page's float; beyond the float range (a compared OUTPUT
// far from INPUT, whose frame the page takes) infinity, where a plain cast
// would be undefined.
float to_page_float(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (x > kMax) return std::numeric_limits<float>::infinity();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(x);
}

void push_point(std::vector<float>& out, const Vec3& p, const PageFrame& frame) {
  const Vec3 d = (p - frame.centre) * frame.scale;
  out.insert(out.end(), {to_page_float(d.x()), to_page_float(d.y()), to_page_float(d.z())});
}

template <class T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, float>) return "f32";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "u32";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "u8";
}

template <class T>
json add_optional(PageBlobs& blobs, std::optional<std::vector<T>>& v) {
  return v ? blobs.add(std::move(*v)) : json(nullptr);
}

constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// Base64 of `bytes` into `out`, which has room for 4 * ceil(n / 3) characters.
char* base64_into(std::span<const std::uint8_t> bytes, char* out) {
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t x =
        std::uint32_t{bytes[i]} << 16 | std::uint32_t{bytes[i + 1]} << 8 | bytes[i + 2];
    *out++ = kDigits[x >> 18];
    *out++ = kDigits[(x >> 12) & 63];
    *out++ = kDigits[(x >> 6) & 63];
    *out++ = kDigits[x & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const std::uint32_t x =
        std::uint32_t{bytes[i]} << 16 | (two ? std::uint32_t{bytes[i + 1]} << 8 : 0);
    *out++ = kDigits[x >> 18];
    *out++ = kDigits[(x >> 12) & 63];
    *out++ = two ? kDigits[(x >> 6) & 63] : '=';
    *out++ = '=';
  }
  return out;
}

// A face as its sorted corner indices, to compare faces of two meshes.
struct SortedFace {
  std::array<std::uint32_t, 3> v;
  bool operator==(const SortedFace&) const = default;
};
struct SortedFaceHash {
  std::size_t operator()(const SortedFace& f) const {
    return (std::uint64_t{f.v[0]} * 0x9e3779b97f4a7c15ull) ^
           (std::uint64_t{f.v[1]} * 0xc2b2ae3d27d4eb4full) ^ (std::uint64_t{f.v[2]} << 32 | f.v[2]);
  }
};
SortedFace sorted(std::array<std::uint32_t, 3> t) {
  std::sort(t.begin(), t.end());
  return {t};
}

// A preview of a surface above the face budget: vertex clustering on a
// grid (Rossignac and Borrel 1993), each cell represented by its first
// vertex, faces whose corners fall in fewer than three cells dropped. The
// grid is refined down until the face count fits.
struct Preview {
  std::vector<std::uint32_t> cluster;         // per vertex: its preview vertex
  std::vector<std::uint32_t> representative;  // per preview vertex: a mesh vertex
  std::vector<std::uint32_t> triangles;
};

Preview cluster_preview(std::span<const Triangle> tri, const Positions& pos,
                        std::size_t max_faces) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : pos.raw()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
  // A surface's occupied cells grow as the square of the resolution, about
  // two faces per cell.
  double resolution = std::sqrt(static_cast<double>(max_faces) / 2.0) * 1.5;
  for (;;) {
    Preview p;
    const double cell = extent / resolution;
    std::unordered_map<std::uint64_t, std::uint32_t> cells;
    p.cluster.resize(pos.size());
    for (std::uint32_t v = 0; v < pos.size(); ++v) {
      const Vec3 q = (pos.raw()[v] - lo) / cell;
      const auto coord = [](double x) {
        return static_cast<std::uint64_t>(std::max(0.0, x)) & 0x1fffff;
      };
      const std::uint64_t key = coord(q.x()) | coord(q.y()) << 21 | coord(q.z()) << 42;
      const auto [it, fresh] = cells.try_emplace(key, static_cast<std::uint32_t>(cells.size()));
      if (fresh) p.representative.push_back(v);
      p.cluster[v] = it->second;
    }
    std::unordered_set<SortedFace, SortedFaceHash> seen;
    for (const Triangle& t : tri) {
      const std::array<std::uint32_t, 3> c = {p.cluster[t[0]], p.cluster[t[1]], p.cluster[t[2]]};
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
      if (!seen.insert(sorted(c)).second) continue;
      p.triangles.insert(p.triangles.end(), c.begin(), c.end());
    }
    if (p.triangles.size() / 3 <= max_faces || resolution < 2) return p;
    resolution *= 0.8;
  }
}

}  // namespace

bool have_report_page() {
#ifdef DELMESH_HAVE_REPORT_PAGE
  return true;
#else
  return false;
#endif
}

const char* three_version() {
#ifdef DELMESH_HAVE_REPORT_PAGE
  return kThreeVersion;
#else
  return "";
#endif
}

template <class T>
json PageBlobs::add(std::vector<T> values) {
  auto owner = std::make_shared<const std::vector<T>>(std::move(values));
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(owner->data()),
                                            owner->size() * sizeof(T));
  const std::size_t chars = (bytes.size() + 2) / 3 * 4;
  json j = {
      {"type", type_name<T>()}, {"count", owner->size()}, {"offset", chars_}, {"chars", chars}};
  blobs_.push_back({std::move(owner), bytes});
  chars_ += chars;
  return j;
}
template json PageBlobs::add(std::vector<float>);
template json PageBlobs::add(std::vector<std::uint32_t>);
template json PageBlobs::add(std::vector<std::uint8_t>);

void PageBlobs::write(std::ostream& out) const {
  // In pieces of 48 KiB (64 KiB of text): whole groups of three bytes, so
  // that only an array's last piece is padded.
  constexpr std::size_t kPiece = 3 * 16384;
  std::vector<char> text(kPiece / 3 * 4);
  for (const Blob& b : blobs_) {
    for (std::size_t from = 0; from < b.bytes.size(); from += kPiece) {
      const char* end =
          base64_into(b.bytes.subspan(from, std::min(kPiece, b.bytes.size() - from)), text.data());
      out.write(text.data(), end - text.data());
    }
  }
}

SideCounts side_counts_of(const SideLayers& side) {
  SideCounts c;
  c.nld = side.nld.size() / 6;
  c.folded = side.folded.size() / 6;
  c.added = side.added.size() / 3;
  if (side.voronoi) c.voronoi_segments = side.voronoi->size() / 6;
  if (side.self_intersecting) c.self_intersecting = side.self_intersecting->size() / 9;
  for (const std::uint8_t k : side.added_kind) ++c.added_kinds.at(k);
  c.max_distance = side.max_distance;
  return c;
}

PageFrame page_frame(const Positions& pos) {
  PageFrame frame;
  if (pos.size() == 0) return frame;
  Vec3 lo = pos.raw()[0], hi = lo;
  for (const Vec3& p : pos.raw()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Halves: the extent of coordinates near the largest doubles is finite.
  frame.centre = lo / 2 + hi / 2;
  const double extent = (hi / 2 - lo / 2).maxCoeff();
  // At most 2^1023 (a double): a subnormal extent (2^-1030) is then near
  // 2^-7, well within the floats.
  if (extent > 0 && std::abs(std::ilogb(extent)) > kPageScaleExponent)
    frame.scale = std::ldexp(1.0, std::min(-std::ilogb(extent), 1023));
  return frame;
}

namespace {

// An edge's tests, as bits.
enum EdgeCode : std::uint8_t {
  kCotanZero = 1,      // a cotan weight of 0 (a tie)
  kCotanNegative = 2,  // not locally Delaunay
  kFolded = 4,
  kOnBoundary = 8,
};

double corner_degrees(const Vec3& at, const Vec3& u, const Vec3& v) {
  const Vec3 a = u - at, b = v - at;
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

std::uint8_t degree_bin(double deg) {
  return static_cast<std::uint8_t>(
      std::min<std::size_t>(179, static_cast<std::size_t>(std::max(0.0, deg))));
}

std::uint8_t edge_code(const HalfedgeMesh& mesh, const Positions& pos, Edge e,
                       BoundaryMode boundary) {
  const bool on_boundary = mesh.is_boundary(e);
  std::uint8_t c = on_boundary ? kOnBoundary : (is_folded_edge(mesh, pos, e) ? kFolded : 0);
  if (!(on_boundary && boundary == BoundaryMode::keep)) {  // not required to hold
    const Sign s = delaunay_edge_sign(mesh, pos, e);
    c |= s == Sign::zero ? kCotanZero : (s == Sign::negative ? kCotanNegative : 0);
  }
  return c;
}

// The side of triangle t from a to b (either way round), 0 to 2; 3 if none.
int side_of(const Triangle& t, std::uint32_t a, std::uint32_t b) {
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t u = t[k], v = t[(k + 1) % 3];
    if ((u == a && v == b) || (u == b && v == a)) return k;
  }
  return 3;
}

// The layers from the corner angles, and from the edges' tests (NLD,
// cotan sign, folds), each taking the input's where `input` is given. The
// corner angles and the edge tests run in parallel, written per corner and
// per edge; what they add to per vertex and to the segment lists is
// gathered after, in order (the page is the same for every thread count).
void angle_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                  std::span<const Triangle> tri, const SideLayers* input,
                  std::span<const std::uint8_t> unchanged) {
  side.vertices = mesh.num_vertices();
  side.faces = mesh.num_faces();
  side.min_angle = detail::huge_vector<float>(mesh.num_vertices(), 180.0f);
  const auto& p = pos.raw();
  const auto same = [&](std::size_t f) { return input && unchanged[f] != 0; };
  side.corner_angle = detail::huge_vector<float>(3 * tri.size());
  side.corner_bin = detail::huge_vector<std::uint8_t>(3 * tri.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tri.size(), 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = tri[f];
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t c = 3 * f + k;
        if (same(f)) {
          side.corner_angle[c] = input->corner_angle[c];
          side.corner_bin[c] = input->corner_bin[c];
        } else {
          const double deg = corner_degrees(p[t[k]], p[t[(k + 1) % 3]], p[t[(k + 2) % 3]]);
          side.corner_angle[c] = static_cast<float>(deg);
          side.corner_bin[c] = degree_bin(deg);
        }
      }
    }
  });
  for (std::size_t f = 0; f < tri.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t c = 3 * f + k;
      side.angle_histogram[side.corner_bin[c]]++;
      float& m = side.min_angle[tri[f][k]];
      m = std::min(m, side.corner_angle[c]);
    }
  if (input) {  // an output's: nothing takes them further
    side.corner_angle = {};
    side.corner_bin = {};
  }
}

void edge_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                 std::span<const Triangle> tri, const PageFrame& frame, BoundaryMode boundary,
                 const SideLayers* input, std::span<const std::uint8_t> unchanged) {
  side.sign = detail::huge_vector<std::uint8_t>(mesh.num_vertices(), 0);
  const auto& p = pos.raw();
  const auto same = [&](std::size_t f) { return input && unchanged[f] != 0; };
  const auto edges = static_cast<std::uint32_t>(mesh.num_edges());
  std::vector<std::uint8_t> code = detail::huge_vector<std::uint8_t>(edges);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, edges, 4096), [&](const auto& r) {
    for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
      // Between two of the input's faces (or beside one, on the boundary of
      // both) an edge's quad is the input's, and so are its tests.
      const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0), t = HalfedgeMesh::twin(h);
      const Face f = mesh.face(h), g = mesh.face(t);
      const std::uint32_t a = mesh.tail(h).idx(), b = mesh.tip(h).idx();
      if (input && (!f.is_valid() || same(f.idx())) && (!g.is_valid() || same(g.idx()))) {
        const Face any = f.is_valid() ? f : g;
        const int k = side_of(tri[any.idx()], a, b);
        if (k < 3) {
          const std::uint8_t before = input->side_code[3 * any.idx() + k];
          if (((before & kOnBoundary) != 0) == (!f.is_valid() || !g.is_valid())) {
            code[i] = before;
            continue;
          }
        }
      }
      code[i] = edge_code(mesh, pos, Edge(i), boundary);
    }
  });
  if (!input) side.side_code = detail::huge_vector<std::uint8_t>(3 * tri.size());
  for (std::uint32_t i = 0; i < edges; ++i) {
    const std::uint8_t c = code[i];
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0);
    const std::uint32_t a = mesh.tail(h).idx(), b = mesh.tip(h).idx();
    if (!input)  // for an output's reuse
      for (const Halfedge k : {h, HalfedgeMesh::twin(h)})
        if (const Face f = mesh.face(k); f.is_valid())
          side.side_code[3 * f.idx() + side_of(tri[f.idx()], a, b)] = c;
    if ((c & (kCotanZero | kCotanNegative)) == 0) continue;
    const std::uint8_t cls = c & kCotanNegative ? 2 : 1;
    side.sign[a] = std::max(side.sign[a], cls);
    side.sign[b] = std::max(side.sign[b], cls);
    if (c & kCotanNegative) {
      push_point(side.nld, p[a], frame);
      push_point(side.nld, p[b], frame);
    }
  }
  for (std::uint32_t i = 0; i < edges; ++i) {
    if (!(code[i] & kFolded)) continue;
    const Halfedge h = HalfedgeMesh::halfedge(Edge(i), 0);
    push_point(side.folded, p[mesh.tail(h).idx()], frame);
    push_point(side.folded, p[mesh.tip(h).idx()], frame);
  }
}

// Per vertex of an output over `pos`: 1 where it is an input vertex on an
// input face at its input coordinates, so on the input surface.
std::vector<std::uint8_t> vertices_on_input(std::span<const Vec3> pos,
                                            std::span<const Triangle> input_triangles,
                                            std::span<const Vec3> input_positions) {
  std::vector<std::uint8_t> on = detail::huge_vector<std::uint8_t>(pos.size());
  for (const Triangle& t : input_triangles)
    for (const std::uint32_t v : t)
      if (v < on.size() && v < input_positions.size()) on[v] = pos[v] == input_positions[v];
  return on;
}

}  // namespace

void add_edge_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                     std::span<const Triangle> tri, const PageFrame& frame, BoundaryMode boundary) {
  edge_layers(side, mesh, pos, tri, frame, boundary, nullptr, {});
}

void add_angle_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                      std::span<const Triangle> tri) {
  angle_layers(side, mesh, pos, tri, nullptr, {});
}

void add_basic_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                      std::span<const Triangle> tri, const PageFrame& frame, BoundaryMode boundary,
                      const SideLayers& input, std::span<const std::uint8_t> unchanged) {
  angle_layers(side, mesh, pos, tri, &input, unchanged);
  edge_layers(side, mesh, pos, tri, frame, boundary, &input, unchanged);
}

std::vector<std::uint8_t> unchanged_faces(std::span<const Triangle> tri, std::span<const Vec3> pos,
                                          std::span<const Triangle> input_triangles,
                                          std::span<const Vec3> input_positions) {
  const std::vector<std::uint8_t> on = vertices_on_input(pos, input_triangles, input_positions);
  const auto on_input = [&](std::uint32_t v) { return v < on.size() && on[v] != 0; };
  std::vector<std::uint8_t> out = detail::huge_vector<std::uint8_t>(tri.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tri.size(), 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f)
      out[f] = f < input_triangles.size() && tri[f] == input_triangles[f] &&
               std::all_of(tri[f].begin(), tri[f].end(), on_input);
  });
  return out;
}

void add_self_intersections(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                            const PageFrame& frame) {
  const SelfIntersectionReport r =
      self_intersections(mesh, pos, {.max_examples = std::numeric_limits<std::size_t>::max()});
  side.self_intersecting_pairs = r.intersecting_pairs;
  std::vector<std::uint32_t> faces;
  for (const auto& [f, g] : r.examples) faces.insert(faces.end(), {f.idx(), g.idx()});
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  std::vector<float> out;
  const std::vector<Triangle> tri = mesh.triangles();
  for (const std::uint32_t f : faces)
    for (const std::uint32_t v : tri[f]) push_point(out, pos.raw()[v], frame);
  side.self_intersecting = std::move(out);
}

std::size_t add_voronoi(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                        const PageFrame& frame) {
  const VoronoiDiagram d = voronoi_diagram(mesh, pos);
  std::vector<float> out;
  out.reserve(6 * (d.polyline_points - d.edge_polylines.size()));
  for (const auto& line : d.edge_polylines) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      push_point(out, line[i - 1], frame);
      push_point(out, line[i], frame);
    }
  }
  side.voronoi = std::move(out);
  return d.truncated_walks;
}

void add_output_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                       std::span<const Triangle> tri, const PageFrame& frame,
                       std::size_t input_vertices, std::span<const SurfacePoint> provenance,
                       std::span<const Vec3> input_positions,
                       std::span<const Triangle> input_triangles,
                       std::span<const std::uint8_t> unchanged, const DistanceToInput& to_input) {
  const std::size_t n = mesh.num_vertices();
  const auto& p = pos.raw();
  std::vector<std::uint8_t> kind(n, kAddedUnknown);
  for (const SurfacePoint& s : provenance)
    if (s.vertex.idx() < n) kind[s.vertex.idx()] = static_cast<std::uint8_t>(s.kind);
  // Each search starts from a vertex of the input near its point: a vertex
  // that has its input index and coordinates, and a face there, lies on the
  // input surface.
  const std::vector<std::uint8_t> on = vertices_on_input(p, input_triangles, input_positions);
  const auto on_input = [&](std::uint32_t v) { return v < on.size() && on[v] != 0; };
  std::vector<Vec3> queries;
  std::vector<std::uint32_t> hints;         // per query: an input vertex near it
  std::vector<std::uint32_t> query_vertex;  // per query: its vertex, or all ones for a face
  std::vector<std::uint32_t> query_face;
  const std::size_t most = n - std::min(n, input_vertices) + tri.size();
  detail::reserve_huge(queries, most);
  detail::reserve_huge(hints, most);
  detail::reserve_huge(query_vertex, most);
  detail::reserve_huge(query_face, most);
  for (std::size_t v = input_vertices; v < n; ++v) {
    push_point(side.added, p[v], frame);
    side.added_kind.push_back(kind[v]);
    queries.push_back(p[v]);
    query_vertex.push_back(static_cast<std::uint32_t>(v));
    query_face.push_back(std::numeric_limits<std::uint32_t>::max());
    std::optional<std::uint32_t> hint;
    const Halfedge first = mesh.halfedge(Vertex(static_cast<std::uint32_t>(v)));
    if (first.is_valid()) {
      Halfedge h = first;
      do {
        if (on_input(mesh.tip(h).idx())) hint = mesh.tip(h).idx();
        h = mesh.rotate_cw(h);
      } while (!hint && h != first);
    }
    hints.push_back(hint.value_or(kNoHint));
  }
  // A vertex with an input index but not its coordinates (a compared OUTPUT
  // that is not the input's output) is measured too.
  for (std::size_t v = 0; v < std::min(input_vertices, n); ++v) {
    const auto u = static_cast<std::uint32_t>(v);
    if (on_input(u) || !mesh.halfedge(Vertex(u)).is_valid()) continue;
    queries.push_back(p[v]);
    query_vertex.push_back(u);
    query_face.push_back(std::numeric_limits<std::uint32_t>::max());
    hints.push_back(kNoHint);
  }
  // A face the run left alone keeps its index and corners (at their input
  // coordinates), and lies on the input: distance 0. (A face moved to
  // another index is measured, at about 0: the comparison is a shortcut.)
  for (std::uint32_t f = 0; f < tri.size(); ++f) {
    if (unchanged[f] != 0) continue;
    queries.push_back((p[tri[f][0]] + p[tri[f][1]] + p[tri[f][2]]) / 3.0);
    query_vertex.push_back(std::numeric_limits<std::uint32_t>::max());
    query_face.push_back(f);
    const auto corner = std::find_if(tri[f].begin(), tri[f].end(), on_input);
    hints.push_back(corner != tri[f].end() ? *corner : kNoHint);
  }
  const std::vector<double> d = queries.empty() ? std::vector<double>() : to_input(queries, hints);
  std::vector<float> distance = detail::huge_vector<float>(n, 0.0f);
  side.max_distance = 0.0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    // The JSON's maximum from the doubles: a float overflows at 3.4e38.
    side.max_distance = std::max(side.max_distance, d[i]);
    const float value = to_page_float(d[i] * frame.scale);
    if (query_face[i] == std::numeric_limits<std::uint32_t>::max()) {
      distance[query_vertex[i]] = std::max(distance[query_vertex[i]], value);
    } else {
      for (const std::uint32_t v : tri[query_face[i]]) distance[v] = std::max(distance[v], value);
    }
  }
  side.distance = std::move(distance);
}

json side_json(const char* name, const Positions& pos, std::span<const Triangle> tri,
               const PageFrame& frame, SideLayers& side, std::size_t max_faces,
               std::vector<std::string>& notes, PageBlobs& blobs, const SharedBase* base) {
  std::vector<float> positions;
  std::vector<std::uint32_t> triangles;
  const bool decimated = tri.size() > max_faces;
  json j;
  j["vertices"] = side.vertices;
  j["faces"] = side.faces;
  j["decimated"] = decimated;
  if (!decimated && base) {
    // The output starts with the input's vertices, and a face the run did
    // not touch keeps its index: send what differs.
    detail::reserve_huge(positions, 3 * (pos.size() - base->vertices));
    for (std::size_t v = base->vertices; v < pos.size(); ++v)
      push_point(positions, pos.raw()[v], frame);
    std::vector<std::uint32_t> changed, changed_triangles, appended;
    const std::size_t common = std::min(tri.size(), base->triangles.size());
    detail::reserve_huge(changed, common);
    detail::reserve_huge(changed_triangles, 3 * common);
    for (std::size_t f = 0; f < common; ++f) {
      if (tri[f] == base->triangles[f]) continue;
      changed.push_back(static_cast<std::uint32_t>(f));
      changed_triangles.insert(changed_triangles.end(), tri[f].begin(), tri[f].end());
    }
    for (std::size_t f = common; f < tri.size(); ++f)
      appended.insert(appended.end(), tri[f].begin(), tri[f].end());
    j["shared_vertices"] = base->vertices;
    // A patch costs 16 bytes a changed face, the list 12 a face: where most
    // faces changed (a torus knot, planar-random), the list is sent.
    if (changed.size() + changed_triangles.size() + appended.size() <= 3 * tri.size()) {
      j["triangle_patch"] = {{"faces", tri.size()},
                             {"changed", blobs.add(std::move(changed))},
                             {"changed_triangles", blobs.add(std::move(changed_triangles))},
                             {"appended", blobs.add(std::move(appended))}};
    } else {
      j["triangle_patch"] = nullptr;
      detail::reserve_huge(triangles, 3 * tri.size());
      for (const Triangle& t : tri) triangles.insert(triangles.end(), t.begin(), t.end());
    }
  } else if (!decimated) {
    detail::reserve_huge(positions, 3 * pos.size());
    for (const Vec3& p : pos.raw()) push_point(positions, p, frame);
    detail::reserve_huge(triangles, 3 * tri.size());
    for (const Triangle& t : tri) triangles.insert(triangles.end(), t.begin(), t.end());
  } else {
    Preview preview = cluster_preview(tri, pos, max_faces);
    const std::size_t m = preview.representative.size();
    for (const std::uint32_t v : preview.representative) push_point(positions, pos.raw()[v], frame);
    triangles = std::move(preview.triangles);
    // Each preview vertex shows the worst of its cluster.
    std::vector<float> min_angle(m, 180.0f);
    std::vector<std::uint8_t> sign(m, 0);
    std::optional<std::vector<float>> distance;
    if (side.distance) distance.emplace(m, 0.0f);
    for (std::size_t v = 0; v < pos.size(); ++v) {
      const std::uint32_t c = preview.cluster[v];
      min_angle[c] = std::min(min_angle[c], side.min_angle[v]);
      sign[c] = std::max(sign[c], side.sign[v]);
      if (distance) (*distance)[c] = std::max((*distance)[c], (*side.distance)[v]);
    }
    side.min_angle = std::move(min_angle);
    side.sign = std::move(sign);
    side.distance = std::move(distance);
    notes.push_back(fmt::format(
        "The surface of the {} ({} faces) is shown as a preview of {} faces (vertex clustering; "
        "--max-faces {}); the NLD edges, added vertices, folded edges, self-intersecting faces "
        "and Voronoi edges are exact.",
        name, tri.size(), triangles.size() / 3, max_faces));
  }
  j["shown_faces"] = decimated ? triangles.size() / 3 : tri.size();
  j["positions"] = blobs.add(std::move(positions));
  j["triangles"] = base && !decimated && !j["triangle_patch"].is_null()
                       ? json(nullptr)
                       : blobs.add(std::move(triangles));
  j["nld"] = blobs.add(std::move(side.nld));
  j["folded"] = blobs.add(std::move(side.folded));
  j["selfint"] = add_optional(blobs, side.self_intersecting);
  j["voronoi"] = add_optional(blobs, side.voronoi);
  j["min_angle"] = blobs.add(std::move(side.min_angle));
  j["sign"] = blobs.add(std::move(side.sign));
  const bool output = side.distance.has_value();
  j["distance"] = add_optional(blobs, side.distance);
  j["angle_histogram"] = side.angle_histogram;
  if (output) {
    j["added"] = blobs.add(std::move(side.added));
    j["added_kind"] = blobs.add(std::move(side.added_kind));
    j["kind_names"] = kAddedKindNames;
  } else {
    j["added"] = nullptr;
  }
  return j;
}

void write_page(std::ostream& out, const json& data, const PageBlobs& blobs) {
#ifdef DELMESH_HAVE_REPORT_PAGE
  const std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  for (const std::string_view piece : kReportPagePrefix)
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
  // Inside <script>, "</script" would close the element and "<!--<script"
  // would keep the real end tag from closing it (a path of that name). '<'
  // occurs in JSON text only inside strings, where "\u003c" means the same.
  std::size_t from = 0;
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    out.write(text.data() + from, static_cast<std::streamsize>(at - from));
    out.write("\\u003c", 6);
    from = at + 1;
  }
  out.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
  for (const std::string_view piece : kReportPageMiddle)
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
  blobs.write(out);  // base64 has no '<'
  for (const std::string_view piece : kReportPageSuffix)
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
#else
  (void)out;
  (void)data;
  (void)blobs;
#endif
}

}  // namespace delmesh::cli
