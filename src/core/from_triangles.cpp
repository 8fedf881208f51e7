// HalfedgeMesh::from_triangles: connectivity from a face list, with a
// diagnosis that names the element for every way the list can fail to be a
// manifold, consistently oriented triangle mesh.

#include <algorithm>
#include <fmt/format.h>
#include <queue>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/prefetch.h"
#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/growth.h"

namespace delmesh {
namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
constexpr std::uint32_t kNoTwin = 0x80000000u;  // flag bit in a halfedge id, see below

std::string face_str(std::span<const Triangle> t, std::size_t f) {
  return fmt::format("face {} ({}, {}, {})", f, t[f][0], t[f][1], t[f][2]);
}

// Directed halfedge d = 3f + i runs from tri[f][i] to tri[f][(i+1)%3].
struct Directed {
  std::span<const Triangle> tri;
  [[nodiscard]] std::uint32_t tail(std::size_t d) const { return tri[d / 3][d % 3]; }
  [[nodiscard]] std::uint32_t tip(std::size_t d) const { return tri[d / 3][(d % 3 + 1) % 3]; }
  [[nodiscard]] std::uint32_t opposite(std::size_t d) const { return tri[d / 3][(d % 3 + 2) % 3]; }
};

// Called only when some edge is used wrongly: finds the most specific cause.
[[noreturn]] void diagnose_edge_problem(std::span<const Triangle> tri, const Directed& dir,
                                        const std::vector<std::uint32_t>& offset,
                                        const std::vector<std::uint32_t>& out) {
  const std::size_t nd = tri.size() * 3;
  // Each vertex's outgoing halfedges as (tip, id), sorted: the searches below
  // take O(log valence), not O(valence) (a malformed fan of 50 000 triangles
  // took 34 s to diagnose with row scans). Equal tips keep increasing ids.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> rows(nd);
  for (std::size_t k = 0; k < nd; ++k) rows[k] = {dir.tip(out[k]), out[k]};
  for (std::size_t v = 0; v + 1 < offset.size(); ++v)
    std::sort(rows.begin() + offset[v], rows.begin() + offset[v + 1]);
  // fn(id) for every directed halfedge a -> b, by increasing id.
  auto for_directed = [&](std::uint32_t a, std::uint32_t b, auto&& fn) {
    const auto first = rows.begin() + offset[a], last = rows.begin() + offset[a + 1];
    for (auto it = std::lower_bound(first, last, std::pair<std::uint32_t, std::uint32_t>{b, 0});
         it != last && it->first == b; ++it)
      fn(it->second);
  };
  auto for_edge = [&](std::uint32_t a, std::uint32_t b, auto&& fn) {
    for_directed(a, b, fn);
    for_directed(b, a, fn);
  };
  // 1. Duplicate faces: two faces with the same vertex set.
  for (std::size_t d = 0; d < nd; ++d) {
    const std::uint32_t a = dir.tail(d), b = dir.tip(d), c = dir.opposite(d);
    std::size_t dup = kNone;
    for_edge(a, b, [&](std::uint32_t o) {
      if (o / 3 != d / 3 && dir.opposite(o) == c && dup == kNone) dup = o / 3;
    });
    if (dup != kNone) {
      const std::size_t f = std::min<std::size_t>(d / 3, dup), g = std::max<std::size_t>(d / 3, dup);
      throw TopologyError(fmt::format("duplicate face: {} repeats {} (same three vertices)",
                                      face_str(tri, g), face_str(tri, f)));
    }
  }
  // 2. Edges with more than two faces.
  for (std::size_t d = 0; d < nd; ++d) {
    const std::uint32_t a = dir.tail(d), b = dir.tip(d);
    std::vector<std::size_t> faces;
    for_edge(a, b, [&](std::uint32_t o) { faces.push_back(o / 3); });
    if (faces.size() > 2) {
      std::sort(faces.begin(), faces.end());
      std::string list;
      for (std::size_t i = 0; i < faces.size() && i < 6; ++i)
        list += fmt::format("{}{}", i ? ", " : "", faces[i]);
      throw TopologyError(fmt::format("non-manifold edge ({}, {}): {} faces share it (faces {})",
                                      std::min(a, b), std::max(a, b), faces.size(), list));
    }
  }
  // 3. Two faces traverse an edge in the same direction: orientation. Decide
  //    whether any re-orientation could fix it (BFS with parity over faces).
  std::size_t bad_f = kNone, bad_g = kNone;
  std::uint32_t bad_a = 0, bad_b = 0;
  for (std::size_t d = 0; d < nd && bad_f == kNone; ++d) {
    const std::uint32_t a = dir.tail(d), b = dir.tip(d);
    for_directed(a, b, [&](std::uint32_t o) {
      if (o != d && bad_f == kNone) {
        bad_f = d / 3;
        bad_g = o / 3;
        bad_a = a;
        bad_b = b;
      }
    });
  }
  if (bad_f == kNone) throw TopologyError("inconsistent edge use (internal diagnosis failed)");
  const std::size_t nf = tri.size();
  std::vector<std::int8_t> flip(nf, -1);
  bool orientable = true;
  for (std::size_t s = 0; s < nf && orientable; ++s) {
    if (flip[s] != -1) continue;
    flip[s] = 0;
    std::queue<std::size_t> q;
    q.push(s);
    while (!q.empty() && orientable) {
      const std::size_t f = q.front();
      q.pop();
      for (int i = 0; i < 3 && orientable; ++i) {
        const std::size_t d = 3 * f + static_cast<std::size_t>(i);
        const std::uint32_t a = dir.tail(d), b = dir.tip(d);
        for_edge(a, b, [&](std::uint32_t o) {
          const std::size_t g = o / 3;
          if (g == f) return;
          const bool same_dir = dir.tail(o) == a;
          const std::int8_t want = static_cast<std::int8_t>(flip[f] ^ (same_dir ? 1 : 0));
          if (flip[g] == -1) {
            flip[g] = want;
            q.push(g);
          } else if (flip[g] != want) {
            orientable = false;
          }
        });
      }
    }
  }
  if (!orientable)
    throw TopologyError(fmt::format(
        "non-orientable surface (e.g. a Moebius strip): no choice of face orientations is "
        "consistent; {} and {} disagree on edge ({}, {})",
        face_str(tri, bad_f), face_str(tri, bad_g), bad_a, bad_b));
  throw TopologyError(fmt::format(
      "faces are not consistently oriented: {} and {} both run edge {} -> {} in the same "
      "direction; the surface is orientable, so re-orienting faces would fix it",
      face_str(tri, bad_f), face_str(tri, bad_g), bad_a, bad_b));
}

}  // namespace

HalfedgeMesh HalfedgeMesh::from_triangles(std::size_t num_vertices,
                                          std::span<const Triangle> tri) {
  if (tri.empty()) throw TopologyError("the mesh has no faces");
  // Halfedge ids stay below 2^31 (the top bit is a flag while building).
  if (num_vertices >= kNone || tri.size() * 3 >= kNoTwin / 2)
    throw TopologyError("mesh too large for 32-bit indices");
  const std::size_t nf = tri.size();
  const std::size_t nd = 3 * nf;
  for (std::size_t f = 0; f < nf; ++f) {
    for (int i = 0; i < 3; ++i)
      if (tri[f][i] >= num_vertices)
        throw TopologyError(fmt::format("{}: vertex index {} out of range (the mesh has {} vertices)",
                                        face_str(tri, f), tri[f][i], num_vertices));
    if (tri[f][0] == tri[f][1] || tri[f][1] == tri[f][2] || tri[f][0] == tri[f][2])
      throw TopologyError(fmt::format("{}: a vertex is repeated in the face", face_str(tri, f)));
  }

  const Directed dir{tri};
  // Outgoing directed halfedges per vertex, CSR.
  std::vector<std::uint32_t> offset(num_vertices + 1, 0);
  for (std::size_t d = 0; d < nd; ++d) ++offset[dir.tail(d) + 1];
  for (std::size_t v = 0; v < num_vertices; ++v) offset[v + 1] += offset[v];
  std::vector<std::uint32_t> out = detail::huge_vector<std::uint32_t>(nd);
  // The tips beside the ids, so that the scans below read contiguous memory.
  std::vector<std::uint32_t> out_tip = detail::huge_vector<std::uint32_t>(nd);
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t d = 0; d < nd; ++d) {
      const std::uint32_t k = fill[dir.tail(d)]++;
      out[k] = static_cast<std::uint32_t>(d);
      out_tip[k] = dir.tip(d);
    }
  }

  // A directed edge used twice (two equal tips in one row) is a problem to
  // diagnose. The rows are checked in order, so only the twin search below
  // reads rows at random, once per edge. Long rows (a vertex of high valence,
  // e.g. the hub of a fan) are sorted by tip first, so that neither this check
  // nor the twin search is quadratic in the valence.
  constexpr std::uint32_t kLongRow = 32;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> row;  // (tip, id), for long rows
  for (std::size_t v = 0; v < num_vertices; ++v) {
    const std::uint32_t begin = offset[v], end = offset[v + 1];
    if (end - begin > kLongRow) {
      row.clear();
      for (std::uint32_t k = begin; k < end; ++k) row.emplace_back(out_tip[k], out[k]);
      std::sort(row.begin(), row.end());
      for (std::uint32_t k = begin; k < end; ++k) std::tie(out_tip[k], out[k]) = row[k - begin];
      for (std::uint32_t k = begin + 1; k < end; ++k)
        if (out_tip[k] == out_tip[k - 1]) diagnose_edge_problem(tri, dir, offset, out);
      continue;
    }
    for (std::uint32_t k = begin; k < end; ++k)
      for (std::uint32_t j = k + 1; j < end; ++j)
        if (out_tip[k] == out_tip[j]) diagnose_edge_problem(tri, dir, offset, out);
  }
  auto find_in_row = [&](std::uint32_t v, std::uint32_t tip) -> std::uint32_t {
    const std::uint32_t begin = offset[v], end = offset[v + 1];
    if (end - begin > kLongRow) {
      const std::uint32_t* first = out_tip.data() + begin;
      const std::uint32_t* last = out_tip.data() + end;
      const std::uint32_t* it = std::lower_bound(first, last, tip);
      return it != last && *it == tip ? out[begin + static_cast<std::uint32_t>(it - first)] : kNone;
    }
    for (std::uint32_t k = begin; k < end; ++k)
      if (out_tip[k] == tip) return out[k];
    return kNone;
  };

  // Match twins, searching the row of b for a -> b with a < b only.
  std::vector<std::uint32_t> twin_of = detail::huge_vector(nd, kNone);
  constexpr std::size_t kAhead = 8;  // faces: the row reads miss the cache
  for (std::size_t f = 0, d = 0; f < nf; ++f) {
    if (f + kAhead < nf)
      for (int i = 0; i < 3; ++i) detail::prefetch(&out_tip[offset[tri[f + kAhead][i]]]);
    for (int i = 0; i < 3; ++i, ++d) {
      const std::uint32_t a = tri[f][i], b = tri[f][(i + 1) % 3];
      if (a > b) continue;
      const std::uint32_t tw = find_in_row(b, a);
      if (tw != kNone) {
        twin_of[d] = tw;
        twin_of[tw] = static_cast<std::uint32_t>(d);
      }
    }
  }
  // Two faces that share two edges (as twins: the same direction was ruled
  // out above) have the same three vertices.
  std::size_t num_edges = 0;
  for (std::size_t f = 0, d = 0; f < nf; ++f, d += 3) {
    const std::uint32_t t0 = twin_of[d], t1 = twin_of[d + 1];
    if (t0 != kNone && t1 != kNone && t0 / 3 == t1 / 3)
      throw TopologyError(fmt::format("duplicate face: {} and {} have the same three vertices",
                                      face_str(tri, std::min<std::size_t>(f, t0 / 3)),
                                      face_str(tri, std::max<std::size_t>(f, t0 / 3))));
    for (std::size_t i = 0; i < 3; ++i)
      if (twin_of[d + i] == kNone || d + i < twin_of[d + i]) ++num_edges;
  }

  // The CSR is no longer needed: free it before the mesh arrays are allocated
  // (peak memory).
  std::vector<std::uint32_t>().swap(out_tip);
  std::vector<std::uint32_t>().swap(out);

  // Room for refinement to add a quarter more vertices (each split adds up
  // to 3 edges and 2 faces) without copying the arrays; capacity that is
  // never written costs address space, not memory.
  HalfedgeMesh m;
  const std::size_t room = num_vertices / 4;
  m.reserve(num_vertices + room, num_edges + 3 * room, nf + 2 * room);

  // Halfedge id of each directed halfedge d, kept in the tips' storage until
  // the tips are filled in last (2 * num_edges >= nd), so that no separate
  // array of nd ids is needed. Boundary twins get the odd slot; the top bit
  // marks a directed halfedge without a twin, so that twin_of can be freed now.
  m.link_.assign(2 * num_edges, {kNone, kNone});
  auto hid = [&](std::size_t d) -> std::uint32_t& { return m.link_[d].tip; };
  {
    std::uint32_t e = 0;
    for (std::size_t d = 0; d < nd; ++d) {
      const std::uint32_t tw = twin_of[d];
      if (tw != kNone && tw < d) continue;
      hid(d) = 2 * e | (tw == kNone ? kNoTwin : 0u);
      if (tw != kNone) hid(tw) = 2 * e + 1;
      ++e;
    }
  }
  std::vector<std::uint32_t>().swap(twin_of);
  auto has_twin = [&](std::size_t d) { return (hid(d) & kNoTwin) == 0; };
  auto id = [&](std::size_t d) { return hid(d) & ~kNoTwin; };

  m.face_.assign(2 * num_edges, kNone);
  m.vertex_halfedge_.assign(num_vertices, kNone);
  m.face_halfedge_.assign(nf, kNone);
  for (std::size_t f = 0, d = 0; f < nf; ++f) {
    for (std::size_t i = 0; i < 3; ++i, ++d) {
      const std::uint32_t h = id(d);
      m.link_[h].next = id(3 * f + (i + 1) % 3);
      m.face_[h] = static_cast<std::uint32_t>(f);
      m.vertex_halfedge_[tri[f][i]] = h;
    }
    m.face_halfedge_[f] = id(3 * f);
  }

  // Boundary loops: one outgoing boundary halfedge per boundary vertex.
  std::vector<std::uint32_t> out_boundary;  // per vertex, lazily sized
  std::size_t boundary_count = 0;
  for (std::size_t d = 0; d < nd; ++d)
    if (!has_twin(d)) ++boundary_count;
  if (boundary_count > 0) {
    out_boundary.assign(num_vertices, kNone);
    for (std::size_t d = 0; d < nd; ++d) {
      if (has_twin(d)) continue;
      const std::uint32_t hb = id(d) ^ 1u;  // runs tip(d) -> tail(d)
      const std::uint32_t from = dir.tip(d);
      if (out_boundary[from] != kNone)
        throw TopologyError(fmt::format(
            "non-manifold vertex {}: more than two boundary edges meet there (the faces around "
            "it form several fans, e.g. a bow-tie); see {}",
            from, face_str(tri, d / 3)));
      out_boundary[from] = hb;
    }
    for (std::size_t d = 0; d < nd; ++d) {
      if (has_twin(d)) continue;
      const std::uint32_t hb = id(d) ^ 1u;
      m.link_[hb].next = out_boundary[dir.tail(d)];
      m.vertex_halfedge_[dir.tip(d)] = hb;
    }
  }

  // The ids are no longer needed: now the tips, from each face's halfedges;
  // a boundary halfedge (no face) runs opposite to its twin.
  for (std::size_t f = 0; f < nf; ++f) {
    std::uint32_t h = m.face_halfedge_[f];
    for (std::size_t i = 0; i < 3; ++i, h = m.link_[h].next) {
      m.link_[h].tip = tri[f][(i + 1) % 3];
      if (m.face_[h ^ 1u] == kNone) m.link_[h ^ 1u].tip = tri[f][i];
    }
  }

  // Vertex-manifold: rotating around v must visit every outgoing halfedge.
  for (std::size_t v = 0; v < num_vertices; ++v) {
    const std::uint32_t start = m.vertex_halfedge_[v];
    if (start == kNone) continue;
    const std::size_t expected = offset[v + 1] - offset[v] +
                                 (out_boundary.empty() || out_boundary[v] == kNone ? 0 : 1);
    std::size_t count = 0;
    std::uint32_t h = start;
    do {
      ++count;
      h = m.link_[h ^ 1u].next;
    } while (h != start && count <= expected);
    if (count != expected)
      throw TopologyError(fmt::format(
          "non-manifold vertex {}: its faces form more than one fan (a pinched vertex, e.g. "
          "two cones sharing an apex)",
          v));
  }
  return m;
}

}  // namespace delmesh
