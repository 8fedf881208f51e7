// repair(): the steps in order (delmesh/repair/repair.h), the last ones
// (small components, compacting) and the attributes of the result.

#include "delmesh/repair/repair.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <fmt/format.h>

#include "delmesh/core/errors.h"
#include "repair/soup.h"

namespace delmesh {
namespace {

using repair_detail::kNone;
using repair_detail::Log;
using repair_detail::Soup;

void check_input(const IndexedMesh& mesh, std::span<const PolygonFan> polygons,
                 const MeshAttributes& attributes) {
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  for (std::size_t t = 0; t < nt; ++t)
    for (const std::uint32_t v : mesh.triangles[t])
      if (v >= nv)
        throw InputError(fmt::format("triangle {} uses vertex {} of {}", t, v, nv));
  std::size_t end = 0;
  for (const PolygonFan& p : polygons) {
    if (p.size < 4 || p.first < end || p.first + std::size_t{p.size} - 2 > nt)
      throw InputError(fmt::format("polygon at triangle {} of {} vertices does not fit the {} "
                                   "triangles after the previous one",
                                   p.first, p.size, nt));
    end = p.first + std::size_t{p.size} - 2;
    for (std::size_t k = 1; k + 2 < p.size; ++k) {
      const Triangle &a = mesh.triangles[p.first + k - 1], &b = mesh.triangles[p.first + k];
      if (b[0] != a[0] || b[1] != a[2])
        throw InputError(fmt::format("polygon at triangle {}: triangle {} does not continue its fan",
                                     p.first, p.first + k));
    }
  }
  for (const VertexAttribute& a : attributes.vertex)
    if (a.width() == 0 || a.values.size() != nv * a.width())
      throw InputError(fmt::format("vertex attribute '{}' does not fit {} vertices", a.name, nv));
  for (const CornerAttribute& a : attributes.corner)
    if (a.width() == 0 || a.corners.size() != nt)
      throw InputError(fmt::format("corner attribute '{}' does not fit {} triangles", a.name, nt));
  if (!attributes.face_material.empty() && attributes.face_material.size() != nt)
    throw InputError(fmt::format("face materials do not fit {} triangles", nt));
}

// Per input triangle, its input face: a polygon's triangles share one.
std::vector<std::uint32_t> faces_of_triangles(std::size_t nt, std::span<const PolygonFan> polygons) {
  std::vector<std::uint32_t> face(nt);
  std::uint32_t f = 0;
  std::size_t t = 0;
  for (const PolygonFan& p : polygons) {
    for (; t < p.first; ++t) face[t] = f++;
    for (std::size_t k = 0; k + 2 < p.size; ++k) face[t++] = f;
    ++f;
  }
  for (; t < nt; ++t) face[t] = f++;
  return face;
}

struct TriangleKey {
  std::size_t operator()(const Triangle& t) const {
    return (std::size_t{t[0]} * 0x9e3779b97f4a7c15ull) ^ (std::size_t{t[1]} * 0xc2b2ae3d27d4eb4full) ^
           std::size_t{t[2]};
  }
};

// The welded triangles, polygons triangulated, faces with a repeated vertex
// dropped.
void build_soup(const IndexedMesh& mesh, std::span<const PolygonFan> polygons,
                const std::vector<std::uint32_t>& weld, Soup& s, Log& log) {
  const auto add = [&](Triangle t, std::array<std::uint32_t, 3> corner, std::uint32_t source) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      log.report.repeated_vertex_faces.push_back(log.face_of[source]);
      return;
    }
    s.tris.push_back(t);
    s.corner.push_back(corner);
    s.source.push_back(source);
  };
  std::size_t next_polygon = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size();) {
    if (next_polygon < polygons.size() && polygons[next_polygon].first == t) {
      const PolygonFan& p = polygons[next_polygon++];
      // The loop (v0, v1, then the third corner of each fan triangle), with
      // each corner's input corner; consecutive repeats (after welding) go.
      std::vector<std::uint32_t> loop, corner;
      for (std::uint32_t k = 0; k < p.size; ++k) {
        const std::uint32_t c = k < 2 ? 3 * t + k : 3 * (t + k - 2) + 2;
        const std::uint32_t v = weld[mesh.triangles[c / 3][c % 3]];
        if (!loop.empty() && loop.back() == v) continue;
        loop.push_back(v);
        corner.push_back(c);
      }
      while (loop.size() > 1 && loop.back() == loop.front()) {
        loop.pop_back();
        corner.pop_back();
      }
      log.report.triangulated.push_back(log.face_of[t]);
      if (loop.size() < 3) {
        log.report.repeated_vertex_faces.push_back(log.face_of[t]);
      } else if (loop.size() == 3) {
        add({loop[0], loop[1], loop[2]}, {corner[0], corner[1], corner[2]}, t);
      } else {
        std::vector<Vec3> points;
        for (const std::uint32_t v : loop) points.push_back(mesh.positions[v]);
        for (const auto& e : repair_detail::ear_clip(points))
          add({loop[e[0]], loop[e[1]], loop[e[2]]}, {corner[e[0]], corner[e[1]], corner[e[2]]}, t);
      }
      t += p.size - 2;
      continue;
    }
    const Triangle& in = mesh.triangles[t];
    add({weld[in[0]], weld[in[1]], weld[in[2]]}, {3 * t, 3 * t + 1, 3 * t + 2}, t);
    ++t;
  }
  s.flipped.assign(s.tris.size(), false);
}

// Repeats of earlier faces (the same three vertices, in any order) dropped.
void drop_duplicates(Soup& s, Log& log) {
  std::unordered_set<Triangle, TriangleKey> seen;
  std::size_t out = 0;
  for (std::size_t t = 0; t < s.tris.size(); ++t) {
    Triangle key = s.tris[t];
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      log.report.duplicate_faces.push_back(log.face(s, t));
      continue;
    }
    s.tris[out] = s.tris[t];
    s.corner[out] = s.corner[t];
    s.flipped[out] = s.flipped[t];
    s.source[out] = s.source[t];
    ++out;
  }
  s.tris.resize(out);
  s.corner.resize(out);
  s.flipped.resize(out);
  s.source.resize(out);
}

// Components by shared edges (of the valid mesh `m` built from the soup);
// drops the small ones when asked, and counts.
void components(Soup& s, Log& log, const HalfedgeMesh& m, std::size_t min_faces) {
  const std::size_t nt = s.tris.size();
  std::vector<std::uint32_t> root(nt, kNone), queue;
  std::vector<std::size_t> size, boundary;
  for (std::uint32_t start = 0; start < nt; ++start) {
    if (root[start] != kNone) continue;
    root[start] = start;
    queue.assign(1, start);
    std::size_t open = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      Halfedge h = m.halfedge(Face(queue[q]));
      for (int k = 0; k < 3; ++k, h = m.next(h)) {
        const Halfedge t = HalfedgeMesh::twin(h);
        if (m.is_boundary(t)) {
          ++open;
          continue;
        }
        const std::uint32_t g = m.face(t).idx();
        if (root[g] == kNone) {
          root[g] = start;
          queue.push_back(g);
        }
      }
    }
    if (size.size() < nt) {
      size.resize(nt, 0);
      boundary.resize(nt, 0);
    }
    size[start] = queue.size();
    boundary[start] = open;
  }
  std::size_t out = 0;
  for (std::uint32_t t = 0; t < nt; ++t) {
    const std::uint32_t r = root[t];
    if (size[r] < min_faces) {
      log.report.dropped_component_faces.push_back(log.face(s, t));
      continue;
    }
    if (r == t) {
      ++log.report.components;
      log.report.closed_components += boundary[r] == 0;
    }
    s.tris[out] = s.tris[t];
    s.corner[out] = s.corner[t];
    s.flipped[out] = s.flipped[t];
    s.source[out] = s.source[t];
    ++out;
  }
  s.tris.resize(out);
  s.corner.resize(out);
  s.flipped.resize(out);
  s.source.resize(out);
}

// Renumbers the vertex copies (after the input's n) without the unused ones.
void drop_unused_copies(Soup& s, std::size_t n, const std::vector<bool>& used) {
  std::vector<std::uint32_t> index(s.positions.size());
  std::iota(index.begin(), index.end(), 0u);
  std::size_t out = n;
  for (std::size_t v = n; v < s.positions.size(); ++v) {
    if (!used[v]) continue;
    index[v] = static_cast<std::uint32_t>(out);
    s.positions[out] = s.positions[v];
    s.vertex_origin[out] = s.vertex_origin[v];
    ++out;
  }
  s.positions.resize(out);
  s.vertex_origin.resize(out);
  for (Triangle& t : s.tris)
    for (std::uint32_t& v : t) v = index[v];
}

void compact(Soup& s, RepairReport& report) {
  std::vector<std::uint32_t> index(s.positions.size(), kNone);
  for (const Triangle& t : s.tris)
    for (const std::uint32_t v : t) index[v] = 0;
  std::uint32_t n = 0;
  for (std::size_t v = 0; v < index.size(); ++v) {
    if (index[v] == kNone) {
      report.removed_vertices.push_back(s.vertex_origin[v]);
      continue;
    }
    index[v] = n;
    s.positions[n] = s.positions[v];
    s.vertex_origin[n] = s.vertex_origin[v];
    ++n;
  }
  s.positions.resize(n);
  s.vertex_origin.resize(n);
  for (Triangle& t : s.tris)
    for (std::uint32_t& v : t) v = index[v];
}

void sort_unique(std::vector<std::uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}
void sort_unique(std::vector<std::array<std::uint32_t, 2>>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// The vertex attributes whose value at some corner's input vertex differs
// from its output vertex's (a seam stored as coincident vertices, welded):
// per attribute, its name and how many output vertices merged such values.
std::vector<std::pair<std::string, std::size_t>> merged_attributes(const IndexedMesh& mesh,
                                                                   const MeshAttributes& in,
                                                                   const Soup& s) {
  std::vector<std::pair<std::string, std::size_t>> merged;
  std::vector<std::uint8_t> seen(s.positions.size());
  for (const VertexAttribute& a : in.vertex) {
    const std::size_t w = a.width();
    std::fill(seen.begin(), seen.end(), 0);
    std::size_t count = 0;
    for (std::size_t t = 0; t < s.tris.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t out = s.tris[t][k];
        const std::uint32_t from = mesh.triangles[s.corner[t][k] / 3][s.corner[t][k] % 3];
        const std::uint32_t kept = s.vertex_origin[out];
        if (from == kept || seen[out]) continue;
        if (!std::equal(a.values.begin() + std::size_t{from} * w,
                        a.values.begin() + std::size_t{from + 1} * w,
                        a.values.begin() + std::size_t{kept} * w)) {
          seen[out] = 1;
          ++count;
        }
      }
    }
    if (count > 0) merged.emplace_back(a.name, count);
  }
  return merged;
}

MeshAttributes carry(const MeshAttributes& in, const Soup& s) {
  MeshAttributes out;
  out.materials = in.materials;
  out.material_libraries = in.material_libraries;
  out.comments = in.comments;
  for (const VertexAttribute& a : in.vertex) {
    VertexAttribute b = a;
    const std::size_t w = a.width();
    b.values.resize(s.positions.size() * w);
    for (std::size_t v = 0; v < s.positions.size(); ++v)
      std::copy_n(a.values.begin() + std::size_t{s.vertex_origin[v]} * w, w, b.values.begin() + v * w);
    out.vertex.push_back(std::move(b));
  }
  for (const CornerAttribute& a : in.corner) {
    CornerAttribute b;
    b.name = a.name;
    b.kind = a.kind;
    b.channels = a.channels;
    b.type = a.type;
    b.values = a.values;
    b.corners.resize(s.tris.size());
    for (std::size_t t = 0; t < s.tris.size(); ++t)
      for (int k = 0; k < 3; ++k) b.corners[t][k] = a.corners[s.corner[t][k] / 3][s.corner[t][k] % 3];
    out.corner.push_back(std::move(b));
  }
  if (!in.face_material.empty()) {
    out.face_material.resize(s.tris.size());
    for (std::size_t t = 0; t < s.tris.size(); ++t) out.face_material[t] = in.face_material[s.source[t]];
  }
  return out;
}

// One run of the steps: the mesh, its report, and which vertices it uses.
struct Round {
  Soup s;
  RepairReport report;
  std::vector<bool> used;
};

// `weld` with each input vertex welded into the one input vertex all its
// corners in `s` ended at (a fan that took a vertex back took the corners
// welded with it too); corners at copies or at several vertices weld as
// before.
std::vector<std::uint32_t> weld_where_corners_ended(const IndexedMesh& mesh, const Soup& s,
                                                    std::vector<std::uint32_t> weld) {
  constexpr std::uint32_t kMany = kNone - 1;
  std::vector<std::uint32_t> ended(weld.size(), kNone);
  for (std::size_t t = 0; t < s.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t c = s.corner[t][k], w = mesh.triangles[c / 3][c % 3];
      const std::uint32_t o = s.tris[t][k] < weld.size() ? s.tris[t][k] : kMany;
      ended[w] = ended[w] == kNone || ended[w] == o ? o : kMany;
    }
  for (std::uint32_t v = 0; v < weld.size(); ++v)
    if (ended[v] < weld.size()) weld[v] = ended[v];
  return weld;
}

// The steps after welding (weld: each vertex's representative), up to the
// small components, into `s`; drop_unused_copies leaves `used` per vertex.
void run_steps(const IndexedMesh& mesh, std::span<const PolygonFan> polygons,
               const std::vector<std::uint32_t>& weld, const RepairOptions& options, Soup& s,
               Log& log, std::vector<bool>& used) {
  s.positions = mesh.positions;
  s.vertex_origin.resize(mesh.positions.size());
  std::iota(s.vertex_origin.begin(), s.vertex_origin.end(), 0u);
  build_soup(mesh, polygons, weld, s, log);
  // Most meshes need nothing more than that: then from_triangles, which
  // checks every topological rule, takes them as they are (fast: no sort).
  try {
    const HalfedgeMesh m = HalfedgeMesh::from_triangles(s.positions.size(), s.tris);
    if (options.orient_outward) repair_detail::orient_outward(s, m);
  } catch (const TopologyError&) {
    drop_duplicates(s, log);
    repair_detail::make_manifold(s, log, options.orient_outward);
  }
  // A removed face can leave a pinched vertex behind: once more then (flips
  // make no new degenerate face, so the second time removes nothing).
  if (repair_detail::remove_zero_area_faces(s, log))
    repair_detail::make_manifold(s, log, options.orient_outward);
  // Nothing may be left (every face had zero area or a repeated vertex).
  if (!s.tris.empty()) {
    HalfedgeMesh valid;
    try {
      valid = HalfedgeMesh::from_triangles(s.positions.size(), s.tris);
    } catch (const TopologyError& e) {  // a bug here, not bad input
      throw std::logic_error(std::string("repair left an invalid mesh: ") + e.what());
    }
    components(s, log, valid, options.min_component_faces);
  }
  // A copy whose faces were all removed later is no split.
  used.assign(s.positions.size(), false);
  for (const Triangle& t : s.tris)
    for (const std::uint32_t v : t) used[v] = true;
  drop_unused_copies(s, mesh.positions.size(), used);
}

}  // namespace

bool RepairReport::changed() const {
  return !triangulated.empty() || !welded.empty() || !repeated_vertex_faces.empty() ||
         !duplicate_faces.empty() || !zero_area_faces.empty() || !flipped_faces.empty() ||
         !nonmanifold_edges.empty() || !detached_faces.empty() || !cut_edges.empty() ||
         !split_vertices.empty() || !dropped_component_faces.empty() || !removed_vertices.empty();
}

RepairResult repair(const IndexedMesh& mesh, std::span<const PolygonFan> polygons,
                    const MeshAttributes& attributes, const RepairOptions& options) {
  check_input(mesh, polygons, attributes);
  RepairResult result;
  RepairReport& report = result.report;
  std::vector<std::uint32_t> weld = repair_detail::weld_vertices(mesh, options.weld_tolerance);
  // A weld that the splits undo (a split fan takes its input vertex back)
  // is not done: the steps run again with every vertex welded where its
  // corners ended, and if that gives the same mesh, its report (which names
  // only what the output shows) is taken. Repairing a repaired mesh so
  // mostly changes and reports nothing: its copies weld, the splits give
  // every one back, and the second round, welding none, finds it valid.
  // A round rarely undoes a weld the previous one kept; the bound is for that.
  constexpr int kWeldRounds = 4;
  const std::vector<std::uint32_t> face_of = faces_of_triangles(mesh.triangles.size(), polygons);
  const auto run = [&](const std::vector<std::uint32_t>& w) {
    Round r;
    Log round_log{r.report, face_of, &mesh};
    run_steps(mesh, polygons, w, options, r.s, round_log, r.used);
    return r;
  };
  const auto undone = [&](const Round& r) {
    for (std::uint32_t v = 0; v < weld.size(); ++v)
      if (weld[v] != v && r.used[v]) return true;
    return false;
  };
  Round kept = run(weld);
  for (int round = 2; round <= kWeldRounds && undone(kept); ++round) {
    std::vector<std::uint32_t> next = weld_where_corners_ended(mesh, kept.s, weld);
    Round again = run(next);
    // Only the report may change: without the weld a face it had made a
    // duplicate stays, say; then the first round's mesh is kept.
    if (again.s.tris != kept.s.tris || again.s.corner != kept.s.corner ||
        again.s.vertex_origin != kept.s.vertex_origin)
      break;
    kept = std::move(again);
    weld = std::move(next);
  }
  report = std::move(kept.report);
  Soup& s = kept.s;
  const Log log{report, face_of, &mesh};
  for (std::uint32_t v = 0; v < weld.size(); ++v)
    if (weld[v] != v && !kept.used[v]) report.welded.push_back({v, weld[v]});
  report.split_vertices.assign(s.vertex_origin.begin() + static_cast<std::ptrdiff_t>(mesh.positions.size()),
                               s.vertex_origin.end());
  if (options.compact) compact(s, report);

  for (std::size_t t = 0; t < s.tris.size(); ++t)
    if (s.flipped[t]) report.flipped_faces.push_back(log.face(s, t));
  for (auto* list : {&report.triangulated, &report.repeated_vertex_faces, &report.duplicate_faces,
                     &report.zero_area_faces, &report.flipped_faces, &report.detached_faces,
                     &report.split_vertices, &report.dropped_component_faces,
                     &report.removed_vertices})
    sort_unique(*list);
  sort_unique(report.nonmanifold_edges);
  sort_unique(report.cut_edges);
  std::sort(report.welded.begin(), report.welded.end());
  report.vertex_origin = s.vertex_origin;
  report.face_origin.resize(s.tris.size());
  for (std::size_t t = 0; t < s.tris.size(); ++t) report.face_origin[t] = log.face(s, t);
  report.merged_attributes = merged_attributes(mesh, attributes, s);
  result.attributes = carry(attributes, s);
  result.mesh.positions = std::move(s.positions);
  result.mesh.triangles = std::move(s.tris);
  return result;
}

}  // namespace delmesh
