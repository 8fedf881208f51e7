// The report page's data: the layers of each side, the preview of a large
// surface, base64, and the page around the data.

#include "report_page.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "delmesh/operators/voronoi.h"
#include "delmesh/stats/point_distance.h"
#include "delmesh/stats/surface_quality.h"

namespace delmesh::cli {

namespace {

using json = nlohmann::ordered_json;

void push_point(std::vector<float>& out, const Vec3& p, const Vec3& centre) {
  const Vec3 d = p - centre;
  out.insert(out.end(), {static_cast<float>(d.x()), static_cast<float>(d.y()),
                         static_cast<float>(d.z())});
}

template <class T>
json encode(std::span<const T> values, const char* type) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
  json j = {{"type", type}, {"count", values.size()}};
  j["data"] = base64({bytes, values.size() * sizeof(T)});  // moved, not copied from a list
  return j;
}
json encode(const std::vector<float>& v) { return encode<float>(v, "f32"); }
json encode(const std::vector<std::uint32_t>& v) { return encode<std::uint32_t>(v, "u32"); }
json encode(const std::vector<std::uint8_t>& v) { return encode<std::uint8_t>(v, "u8"); }
template <class T>
json encode(const std::optional<std::vector<T>>& v) {
  return v ? encode(*v) : json(nullptr);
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
  std::vector<std::uint32_t> cluster;  // per vertex: its preview vertex
  std::vector<std::uint32_t> representative;  // per preview vertex: a mesh vertex
  std::vector<std::uint32_t> triangles;
};

Preview cluster_preview(const std::vector<Triangle>& tri, const Positions& pos,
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
      const auto coord = [](double x) { return static_cast<std::uint64_t>(std::max(0.0, x)) & 0x1fffff; };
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

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t x = std::uint32_t{bytes[i]} << 16 | std::uint32_t{bytes[i + 1]} << 8 |
                            bytes[i + 2];
    out += kDigits[x >> 18];
    out += kDigits[(x >> 12) & 63];
    out += kDigits[(x >> 6) & 63];
    out += kDigits[x & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const std::uint32_t x = std::uint32_t{bytes[i]} << 16 | (two ? std::uint32_t{bytes[i + 1]} << 8 : 0);
    out += kDigits[x >> 18];
    out += kDigits[(x >> 12) & 63];
    out += two ? kDigits[(x >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Vec3 page_centre(const Positions& pos) {
  if (pos.size() == 0) return Vec3::Zero();
  Vec3 lo = pos.raw()[0], hi = lo;
  for (const Vec3& p : pos.raw()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

void add_basic_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                      const Vec3& centre, BoundaryMode boundary) {
  side.vertices = mesh.num_vertices();
  side.faces = mesh.num_faces();
  side.min_angle.assign(mesh.num_vertices(), 180.0f);
  side.sign.assign(mesh.num_vertices(), 0);
  const auto& p = pos.raw();
  for (const Triangle& t : mesh.triangles()) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = p[t[(k + 1) % 3]] - p[t[k]];
      const Vec3 b = p[t[(k + 2) % 3]] - p[t[k]];
      const double deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
      side.angle_histogram[std::min<std::size_t>(179, static_cast<std::size_t>(std::max(0.0, deg)))]++;
      float& m = side.min_angle[t[k]];
      m = std::min(m, static_cast<float>(deg));
    }
  }
  for (std::uint32_t i = 0; i < mesh.num_edges(); ++i) {
    const Edge e(i);
    const bool on_boundary = mesh.is_boundary(e);
    if (on_boundary && boundary == BoundaryMode::keep) continue;  // not required to hold
    const Sign s = delaunay_edge_sign(mesh, pos, e);
    if (s == Sign::positive) continue;
    const std::uint8_t cls = s == Sign::zero ? 1 : 2;
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    for (const Vertex v : {mesh.tail(h), mesh.tip(h)})
      side.sign[v.idx()] = std::max(side.sign[v.idx()], cls);
    if (s == Sign::negative) {
      push_point(side.nld, p[mesh.tail(h).idx()], centre);
      push_point(side.nld, p[mesh.tip(h).idx()], centre);
    }
  }
  for (const Edge e : folded_edges(mesh, pos)) {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    push_point(side.folded, p[mesh.tail(h).idx()], centre);
    push_point(side.folded, p[mesh.tip(h).idx()], centre);
  }
}

void add_self_intersections(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                            const Vec3& centre) {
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
    for (const std::uint32_t v : tri[f]) push_point(out, pos.raw()[v], centre);
  side.self_intersecting = std::move(out);
}

void add_voronoi(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                 const Vec3& centre) {
  const VoronoiDiagram d = voronoi_diagram(mesh, pos);
  std::vector<float> out;
  out.reserve(6 * (d.polyline_points - d.edge_polylines.size()));
  for (const auto& line : d.edge_polylines) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      push_point(out, line[i - 1], centre);
      push_point(out, line[i], centre);
    }
  }
  side.voronoi = std::move(out);
}

void add_output_layers(SideLayers& side, const HalfedgeMesh& mesh, const Positions& pos,
                       const Vec3& centre, std::size_t input_vertices,
                       std::span<const SurfacePoint> provenance,
                       std::span<const Vec3> input_positions,
                       std::span<const Triangle> input_triangles) {
  const std::size_t n = mesh.num_vertices();
  std::vector<std::uint8_t> kind(n, kAddedUnknown);
  for (const SurfacePoint& s : provenance)
    if (s.vertex.idx() < n) kind[s.vertex.idx()] = static_cast<std::uint8_t>(s.kind);
  std::vector<Vec3> queries;
  std::vector<std::uint32_t> query_vertex;  // per query: its vertex, or all ones for a face
  std::vector<std::uint32_t> query_face;
  for (std::size_t v = input_vertices; v < n; ++v) {
    push_point(side.added, pos.raw()[v], centre);
    side.added_kind.push_back(kind[v]);
    queries.push_back(pos.raw()[v]);
    query_vertex.push_back(static_cast<std::uint32_t>(v));
    query_face.push_back(std::numeric_limits<std::uint32_t>::max());
  }
  // A face the run left alone keeps its index and corners, and lies on the
  // input: distance 0. (A face moved to another index is measured, at
  // about 0: the comparison is only a shortcut.)
  const std::vector<Triangle> tri = mesh.triangles();
  for (std::uint32_t f = 0; f < tri.size(); ++f) {
    if (f < input_triangles.size() && tri[f] == input_triangles[f]) continue;
    const auto& p = pos.raw();
    queries.push_back((p[tri[f][0]] + p[tri[f][1]] + p[tri[f][2]]) / 3.0);
    query_vertex.push_back(std::numeric_limits<std::uint32_t>::max());
    query_face.push_back(f);
  }
  const std::vector<double> d = distances_to_surface(queries, input_positions, input_triangles);
  std::vector<float> distance(n, 0.0f);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto value = static_cast<float>(d[i]);
    if (query_face[i] == std::numeric_limits<std::uint32_t>::max()) {
      distance[query_vertex[i]] = std::max(distance[query_vertex[i]], value);
    } else {
      for (const std::uint32_t v : tri[query_face[i]]) distance[v] = std::max(distance[v], value);
    }
  }
  side.distance = std::move(distance);
}

json side_json(const char* name, const HalfedgeMesh& mesh, const Positions& pos,
               const Vec3& centre, const SideLayers& side, std::size_t max_faces,
               std::vector<std::string>& notes, const SharedBase* base) {
  const std::vector<Triangle> tri = mesh.triangles();
  std::vector<float> positions;
  std::vector<std::uint32_t> triangles;
  std::vector<float> min_angle = side.min_angle;
  std::vector<std::uint8_t> sign = side.sign;
  std::optional<std::vector<float>> distance = side.distance;
  const bool decimated = tri.size() > max_faces;
  json j;
  if (!decimated && base) {
    // The output starts with the input's vertices, and a face the run did
    // not touch keeps its index: send what differs.
    positions.reserve(3 * (pos.size() - base->vertices));
    for (std::size_t v = base->vertices; v < pos.size(); ++v)
      push_point(positions, pos.raw()[v], centre);
    std::vector<std::uint32_t> changed, changed_triangles, appended;
    const std::size_t common = std::min(tri.size(), base->triangles.size());
    for (std::size_t f = 0; f < common; ++f) {
      if (tri[f] == base->triangles[f]) continue;
      changed.push_back(static_cast<std::uint32_t>(f));
      changed_triangles.insert(changed_triangles.end(), tri[f].begin(), tri[f].end());
    }
    for (std::size_t f = common; f < tri.size(); ++f)
      appended.insert(appended.end(), tri[f].begin(), tri[f].end());
    j["shared_vertices"] = base->vertices;
    j["triangle_patch"] = {{"faces", tri.size()},
                           {"changed", encode(changed)},
                           {"changed_triangles", encode(changed_triangles)},
                           {"appended", encode(appended)}};
  } else if (!decimated) {
    positions.reserve(3 * pos.size());
    for (const Vec3& p : pos.raw()) push_point(positions, p, centre);
    triangles.reserve(3 * tri.size());
    for (const Triangle& t : tri) triangles.insert(triangles.end(), t.begin(), t.end());
  } else {
    Preview preview = cluster_preview(tri, pos, max_faces);
    const std::size_t m = preview.representative.size();
    for (const std::uint32_t v : preview.representative) push_point(positions, pos.raw()[v], centre);
    triangles = std::move(preview.triangles);
    // Each preview vertex shows the worst of its cluster.
    min_angle.assign(m, 180.0f);
    sign.assign(m, 0);
    if (distance) distance->assign(m, 0.0f);
    for (std::size_t v = 0; v < pos.size(); ++v) {
      const std::uint32_t c = preview.cluster[v];
      min_angle[c] = std::min(min_angle[c], side.min_angle[v]);
      sign[c] = std::max(sign[c], side.sign[v]);
      if (distance) (*distance)[c] = std::max((*distance)[c], (*side.distance)[v]);
    }
  }
  if (decimated)
    notes.push_back(fmt::format(
        "The surface of the {} ({} faces) is shown as a preview of {} faces (vertex clustering; "
        "--max-faces {}); the NLD edges, added vertices, folded edges, self-intersecting faces "
        "and Voronoi edges are exact.",
        name, tri.size(),
        triangles.size() / 3, max_faces));
  j["vertices"] = side.vertices;
  j["faces"] = side.faces;
  j["decimated"] = decimated;
  j["shown_faces"] = decimated ? triangles.size() / 3 : tri.size();
  j["positions"] = encode(positions);
  j["triangles"] = base && !decimated ? json(nullptr) : encode(triangles);
  j["nld"] = encode(side.nld);
  j["folded"] = encode(side.folded);
  j["selfint"] = encode(side.self_intersecting);
  j["voronoi"] = encode(side.voronoi);
  j["min_angle"] = encode(min_angle);
  j["sign"] = encode(sign);
  j["distance"] = encode(distance);
  j["angle_histogram"] = side.angle_histogram;
  if (side.distance) {
    j["added"] = encode(side.added);
    j["added_kind"] = encode(side.added_kind);
    j["kind_names"] = kAddedKindNames;
  } else {
    j["added"] = nullptr;
  }
  return j;
}

void write_page(std::ostream& out, const json& data) {
#ifdef DELMESH_HAVE_REPORT_PAGE
  const std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  for (const std::string_view piece : kReportPagePrefix)
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
  // Inside <script>, "</" could close the element (a path named "</script>"):
  // JSON reads "<\/" as the same two characters.
  std::size_t from = 0;
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 1)) {
    out.write(text.data() + from, static_cast<std::streamsize>(at + 1 - from));
    out.put('\\');
    from = at + 1;
  }
  out.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
  for (const std::string_view piece : kReportPageSuffix)
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
#else
  (void)out;
  (void)data;
#endif
}

}  // namespace delmesh::cli
