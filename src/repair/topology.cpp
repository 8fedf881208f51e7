// Making the soup a manifold, consistently oriented mesh (repair): at most
// two faces per edge, consistent orientation per component (outward when
// closed), one fan of faces per vertex. The rule throughout: the earlier
// face (input order) keeps what it had, a later one is detached or reversed.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "delmesh/geometry/predicates.h"
#include "repair/soup.h"

namespace delmesh::repair_detail {
namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t{a} << 32) | b : (std::uint64_t{b} << 32) | a;
}

// Side k of triangle t runs from corner k to corner k + 1.
struct Side {
  std::uint64_t key;
  std::uint32_t tri;
  std::uint32_t slot;
};

// Two faces joined across the edge [a, b].
struct Join {
  std::uint32_t t1, t2, a, b;
  bool cut = false;
};

std::vector<Side> sides_of(const Soup& s) {
  std::vector<Side> sides;
  sides.reserve(3 * s.tris.size());
  for (std::uint32_t t = 0; t < s.tris.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k)
      sides.push_back({edge_key(s.tris[t][k], s.tris[t][(k + 1) % 3]), t, k});
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : x.tri < y.tri;
  });
  return sides;
}

std::uint32_t tail(const Soup& s, const Side& x) { return s.tris[x.tri][x.slot]; }

// The ends of side x as the input had them (before welding), smaller first.
std::array<std::uint32_t, 2> input_ends(const Soup& s, const Log& log, const Side& x) {
  const auto input = [&](std::uint32_t k) {
    const std::uint32_t c = s.corner[x.tri][k % 3];
    return log.input->triangles[c / 3][c % 3];
  };
  const std::uint32_t a = input(x.slot), b = input(x.slot + 1);
  return {std::min(a, b), std::max(a, b)};
}

// Of the sides [begin, end) of one edge: the two that stay joined (the first
// two running opposite ways that the input joined already, else the first
// two running opposite ways, else the first two). The others are detached.
// Preferring the input's join keeps a repaired mesh's pairs when its copies
// are welded again.
std::pair<std::size_t, std::size_t> kept_pair(const Soup& s, const Log& log,
                                              const std::vector<Side>& sides, std::size_t begin,
                                              std::size_t end) {
  std::pair<std::size_t, std::size_t> opposite{end, end};
  for (std::size_t i = begin; i < end; ++i)
    for (std::size_t j = i + 1; j < end; ++j) {
      if (tail(s, sides[i]) == tail(s, sides[j])) continue;
      if (input_ends(s, log, sides[i]) == input_ends(s, log, sides[j])) return {i, j};
      if (opposite.first == end) opposite = {i, j};
    }
  return opposite.first != end ? opposite : std::pair<std::size_t, std::size_t>{begin, begin + 1};
}

int corner_of(const Soup& s, std::uint32_t t, std::uint32_t v) {
  return s.tris[t][0] == v ? 0 : (s.tris[t][1] == v ? 1 : 2);
}

bool runs(const Soup& s, std::uint32_t t, std::uint32_t a, std::uint32_t b) {
  const int k = corner_of(s, t, a);
  return s.tris[t][(k + 1) % 3] == b;
}

std::array<std::uint32_t, 2> origin_edge(const Soup& s, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t x = s.vertex_origin[a], y = s.vertex_origin[b];
  return {std::min(x, y), std::max(x, y)};
}

// Joins across every edge of at most two faces, and the kept pair of every
// other edge (the rest are recorded as detached).
std::vector<Join> find_joins(const Soup& s, Log& log) {
  const std::vector<Side> sides = sides_of(s);
  std::vector<Join> joins;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i >= 2) {
      const auto [x, y] = kept_pair(s, log, sides, i, j);
      const std::uint32_t a = tail(s, sides[x]), b = s.tris[sides[x].tri][(sides[x].slot + 1) % 3];
      joins.push_back({sides[x].tri, sides[y].tri, a, b});
      if (j - i > 2) {
        log.report.nonmanifold_edges.push_back(origin_edge(s, a, b));
        for (std::size_t k = i; k < j; ++k)
          if (k != x && k != y) log.report.detached_faces.push_back(log.face(s, sides[k].tri));
      }
    }
    i = j;
  }
  return joins;
}

// Consistent orientation by a breadth-first walk over the joins; a join that
// contradicts the walk (a non-orientable component) is cut. Each component
// keeps the orientation most of its faces have; closed ones are then turned
// outward if asked.
void orient(Soup& s, Log& log, std::vector<Join>& joins, bool outward) {
  const std::size_t nt = s.tris.size();
  std::vector<std::uint32_t> begin(nt + 1, 0), list(2 * joins.size());
  for (const Join& j : joins) {
    ++begin[j.t1 + 1];
    ++begin[j.t2 + 1];
  }
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::uint32_t i = 0; i < joins.size(); ++i) {
    list[fill[joins[i].t1]++] = i;
    list[fill[joins[i].t2]++] = i;
  }
  std::vector<std::uint8_t> seen(nt, 0), turn(nt, 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t root = 0; root < nt; ++root) {
    if (seen[root]) continue;
    queue.assign(1, root);
    seen[root] = 1;
    std::size_t turned = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t t = queue[q];
      for (std::uint32_t k = begin[t]; k < begin[t + 1]; ++k) {
        Join& j = joins[list[k]];
        if (j.cut) continue;
        const std::uint32_t u = j.t1 == t ? j.t2 : j.t1;
        // Joined faces must run the edge in opposite directions.
        const bool same = runs(s, j.t1, j.a, j.b) == runs(s, j.t2, j.a, j.b);
        const std::uint8_t want = turn[t] ^ static_cast<std::uint8_t>(same);
        if (!seen[u]) {
          seen[u] = 1;
          turn[u] = want;
          turned += want;
          queue.push_back(u);
        } else if (turn[u] != want) {
          j.cut = true;
          log.report.cut_edges.push_back(origin_edge(s, j.a, j.b));
        }
      }
    }
    const bool invert = 2 * turned > queue.size();
    bool closed = true;
    for (const std::uint32_t t : queue) {
      if (invert) turn[t] ^= 1;
      if (turn[t]) s.reverse(t);
      std::size_t joined = 0;
      for (std::uint32_t k = begin[t]; k < begin[t + 1]; ++k) joined += !joins[list[k]].cut;
      closed = closed && joined == 3;
    }
    if (outward && closed) {
      std::vector<Triangle> faces;
      faces.reserve(queue.size());
      for (const std::uint32_t t : queue) faces.push_back(s.tris[t]);
      if (volume_sign(s.positions, faces) == Sign::negative)
        for (const std::uint32_t t : queue) s.reverse(t);
    }
  }
}

// One vertex per fan: corners joined across an uncut join share a fan. The
// vertex stays with the first fan that had it in the input; another fan takes
// back the input vertex its first corner had if that was welded into this one
// (a weld that only made a pinch is undone), else gets a copy.
void split_fans(Soup& s, Log& log, const std::vector<Join>& joins) {
  const std::size_t nt = s.tris.size();
  UnionFind fans(3 * nt);
  for (const Join& j : joins) {
    if (j.cut) continue;
    for (const std::uint32_t v : {j.a, j.b})
      fans.unite(3 * j.t1 + corner_of(s, j.t1, v), 3 * j.t2 + corner_of(s, j.t2, v));
  }
  const auto input_vertex = [&](std::uint32_t c) {
    const std::uint32_t corner = s.corner[c / 3][c % 3];
    return log.input->triangles[corner / 3][corner % 3];
  };
  // Fans (by root) with a corner that had their vertex in the input, and
  // vertices with such a fan.
  std::vector<bool> home(3 * nt, false), has_home(s.positions.size(), false);
  for (std::uint32_t c = 0; c < 3 * nt; ++c) {
    const std::uint32_t v = s.tris[c / 3][c % 3];
    if (input_vertex(c) == v) home[fans.find(c)] = has_home[v] = true;
  }
  std::vector<std::uint32_t> vertex_of(3 * nt, kNone);
  std::vector<bool> taken(s.positions.size(), false);
  for (std::uint32_t c = 0; c < 3 * nt; ++c) {
    const std::uint32_t r = fans.find(c);
    std::uint32_t& v = s.tris[c / 3][c % 3];
    if (vertex_of[r] == kNone) {
      const std::uint32_t own = input_vertex(c);
      if (!taken[v] && (home[r] || !has_home[v])) {
        taken[v] = true;
        vertex_of[r] = v;
      } else if (own != v && !taken[own] && s.positions[own] == s.positions[v]) {
        taken[own] = true;
        vertex_of[r] = own;
      } else {
        log.report.split_vertices.push_back(s.vertex_origin[v]);
        vertex_of[r] = s.add_copy(v);
      }
    }
    v = vertex_of[r];
  }
}

// Faces still sharing an edge beyond its pair (or a pair running one way):
// such a face gets copies of the edge's ends. Returns whether any did.
bool detach_leftovers(Soup& s, Log& log) {
  const std::vector<Side> sides = sides_of(s);
  bool any = false;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    const bool one_way = j - i == 2 && tail(s, sides[i]) == tail(s, sides[i + 1]);
    if (j - i > 2 || one_way) {
      const auto [x, y] = kept_pair(s, log, sides, i, j);
      for (std::size_t k = i; k < j; ++k) {
        if (!one_way && (k == x || k == y)) continue;
        if (one_way && k == i) continue;
        Triangle& t = s.tris[sides[k].tri];
        const std::uint32_t slot = sides[k].slot;
        log.report.detached_faces.push_back(log.face(s, sides[k].tri));
        t[slot] = s.add_copy(t[slot]);
        t[(slot + 1) % 3] = s.add_copy(t[(slot + 1) % 3]);
        any = true;
      }
    }
    i = j;
  }
  return any;
}

}  // namespace

void orient_outward(Soup& s, const HalfedgeMesh& m) {
  std::vector<std::uint8_t> seen(m.num_faces(), 0);
  std::vector<std::uint32_t> queue;
  std::vector<Triangle> faces;
  for (std::uint32_t root = 0; root < m.num_faces(); ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.assign(1, root);
    bool closed = true;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      Halfedge h = m.halfedge(Face(queue[q]));
      for (int k = 0; k < 3; ++k, h = m.next(h)) {
        const Halfedge t = HalfedgeMesh::twin(h);
        if (m.is_boundary(t)) {
          closed = false;
          continue;
        }
        const std::uint32_t g = m.face(t).idx();
        if (!seen[g]) {
          seen[g] = 1;
          queue.push_back(g);
        }
      }
    }
    if (!closed) continue;
    faces.clear();
    for (const std::uint32_t f : queue) faces.push_back(s.tris[f]);
    if (volume_sign(s.positions, faces) == Sign::negative)
      for (const std::uint32_t f : queue) s.reverse(f);
  }
}

void make_manifold(Soup& soup, Log& log, bool orient_outward) {
  // Each round that detaches gives some face fresh vertices, which it then
  // shares with no other face: at most 3 rounds per face, in practice one.
  do {
    std::vector<Join> joins = find_joins(soup, log);
    orient(soup, log, joins, orient_outward);
    split_fans(soup, log, joins);
  } while (detach_leftovers(soup, log));
}

}  // namespace delmesh::repair_detail
