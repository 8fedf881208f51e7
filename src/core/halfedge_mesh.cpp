#include "delmesh/core/halfedge_mesh.h"

#include "delmesh/core/growth.h"

#include <algorithm>
#include <functional>

namespace delmesh {

Halfedge HalfedgeMesh::prev(Halfedge h) const {
  if (!is_boundary(h)) return next(next(h));
  // The boundary halfedge entering tail(h) is the twin of the outgoing
  // halfedge of tail(h) whose twin has no face.
  Halfedge o = h;
  do {
    const Halfedge in = twin(o);
    if (in != h && is_boundary(in)) return in;
    o = rotate_cw(o);
  } while (o != h);
  DELMESH_ASSERT(false && "boundary halfedge without predecessor");
  return {};
}

std::size_t HalfedgeMesh::valence(Vertex v) const {
  const Halfedge start = halfedge(v);
  if (!start.is_valid()) return 0;
  std::size_t n = 0;
  Halfedge h = start;
  do {
    ++n;
    h = rotate_cw(h);
  } while (h != start);
  return n;
}

Halfedge HalfedgeMesh::find_halfedge(Vertex a, Vertex b) const {
  const Halfedge start = halfedge(a);
  if (!start.is_valid()) return {};
  Halfedge h = start;
  do {
    if (tip(h) == b) return h;
    h = rotate_cw(h);
  } while (h != start);
  return {};
}

std::array<Vertex, 3> HalfedgeMesh::face_vertices(Face f) const {
  const Halfedge h = halfedge(f);
  return {tail(h), tip(h), tip(next(h))};
}

bool HalfedgeMesh::can_flip(Edge e) const {
  const Halfedge h = halfedge(e, 0);
  const Halfedge t = twin(h);
  if (is_boundary(h) || is_boundary(t)) return false;
  const Halfedge bc = next(h);
  const Vertex d = tip(next(t));
  if (tip(bc) == d) return false;
  // Is d a neighbour of c? The walk around c starts at c -> a, which is at
  // hand, rather than at c's own halfedge, one dependent load further.
  const Halfedge start = next(bc);
  Halfedge g = start;
  do {
    if (tip(g) == d) return false;
    g = rotate_cw(g);
  } while (g != start);
  return true;
}

bool HalfedgeMesh::can_flip_topologically(Edge e) const {
  const Halfedge h = halfedge(e, 0);
  const Halfedge t = twin(h);
  return !is_boundary(h) && !is_boundary(t) && face(h) != face(t);
}

void HalfedgeMesh::flip(Edge e) {
  DELMESH_ASSERT(can_flip(e));
  flip_unchecked(e);
}

void HalfedgeMesh::flip_unchecked(Edge e) {
  DELMESH_ASSERT(can_flip_topologically(e));
  const Halfedge h = halfedge(e, 0);  // a -> b in face (a, b, c)
  const Halfedge t = twin(h);         // b -> a in face (b, a, d)
  const Halfedge h1 = next(h);        // b -> c
  const Halfedge h2 = next(h1);       // c -> a
  const Halfedge t1 = next(t);        // a -> d
  const Halfedge t2 = next(t1);       // d -> b
  const Vertex a = tip(t), b = tip(h), c = tip(h1), d = tip(t1);
  const Face f0 = face(h), f1 = face(t);

  if (halfedge(a) == h) set_vertex_halfedge(a, t1);
  if (halfedge(b) == t) set_vertex_halfedge(b, h1);

  // f0 = (c, d, b): h (c->d), t2 (d->b), h1 (b->c)
  set_tip(h, d);
  set_next(h, t2);
  set_next(t2, h1);
  set_next(h1, h);
  set_face(t2, f0);
  // f1 = (d, c, a): t (d->c), h2 (c->a), t1 (a->d)
  set_tip(t, c);
  set_next(t, h2);
  set_next(h2, t1);
  set_next(t1, t);
  set_face(h2, f1);
  set_face_halfedge(f0, h);
  set_face_halfedge(f1, t);
}

Halfedge HalfedgeMesh::new_edge(Vertex a, Vertex b) {
  const auto h = static_cast<std::uint32_t>(link_.size());
  detail::reserve_more(link_, 2);
  detail::reserve_more(face_, 2);
  link_.push_back({Halfedge::invalid_index, b.idx()});
  link_.push_back({Halfedge::invalid_index, a.idx()});
  face_.push_back(Face::invalid_index);
  face_.push_back(Face::invalid_index);
  return Halfedge(h);
}

Face HalfedgeMesh::new_face() {
  detail::reserve_more(face_halfedge_);
  face_halfedge_.push_back(Halfedge::invalid_index);
  return Face(static_cast<std::uint32_t>(face_halfedge_.size() - 1));
}

Vertex HalfedgeMesh::add_isolated_vertex() {
  detail::reserve_more(vertex_halfedge_);
  vertex_halfedge_.push_back(Halfedge::invalid_index);
  return Vertex(static_cast<std::uint32_t>(vertex_halfedge_.size() - 1));
}

Halfedge HalfedgeMesh::split(Edge e) {
  const Halfedge h = halfedge(e, 0);  // a -> b
  const Halfedge t = twin(h);         // b -> a
  const Vertex b = tip(h);
  const bool h_boundary = is_boundary(h);
  const bool t_boundary = is_boundary(t);
  DELMESH_ASSERT(!(h_boundary && t_boundary));
  // Needed before any change: the boundary predecessor of t.
  const Halfedge t_prev = t_boundary ? prev(t) : Halfedge();

  const Vertex m = add_isolated_vertex();
  const Halfedge n0 = new_edge(m, b);  // m -> b
  const Halfedge n1 = twin(n0);        // b -> m
  set_tip(h, m);                       // h: a -> m
  // t becomes m -> a: its tip (a) is unchanged.

  if (!h_boundary) {
    const Halfedge h1 = next(h);   // b -> c
    const Halfedge h2 = next(h1);  // c -> a
    const Vertex c = tip(h1);
    const Face f0 = face(h);
    const Halfedge k0 = new_edge(m, c);  // m -> c
    const Halfedge k1 = twin(k0);        // c -> m
    const Face g0 = new_face();
    // f0 = (a, m, c): h, k0, h2
    set_next(h, k0);
    set_next(k0, h2);
    set_next(h2, h);
    set_face(k0, f0);
    set_face_halfedge(f0, h);
    // g0 = (m, b, c): n0, h1, k1
    set_next(n0, h1);
    set_next(h1, k1);
    set_next(k1, n0);
    set_face(n0, g0);
    set_face(h1, g0);
    set_face(k1, g0);
    set_face_halfedge(g0, n0);
  } else {
    // Boundary loop: ... -> h (a->m) -> n0 (m->b) -> old next(h).
    set_next(n0, next(h));
    set_next(h, n0);
  }

  if (!t_boundary) {
    const Halfedge t1 = next(t);   // a -> d
    const Halfedge t2 = next(t1);  // d -> b
    const Vertex d = tip(t1);
    const Face f1 = face(t);
    const Halfedge l0 = new_edge(m, d);  // m -> d
    const Halfedge l1 = twin(l0);        // d -> m
    const Face g1 = new_face();
    // f1 = (m, a, d): t, t1, l1
    set_next(t, t1);
    set_next(t1, l1);
    set_next(l1, t);
    set_face(l1, f1);
    set_face_halfedge(f1, t);
    // g1 = (b, m, d): n1, l0, t2
    set_next(n1, l0);
    set_next(l0, t2);
    set_next(t2, n1);
    set_face(n1, g1);
    set_face(l0, g1);
    set_face(t2, g1);
    set_face_halfedge(g1, n1);
  } else {
    // Boundary loop: t_prev (x->b) -> n1 (b->m) -> t (m->a) -> old next(t).
    set_next(t_prev, n1);
    set_next(n1, t);
  }

  if (h_boundary) {
    set_vertex_halfedge(m, n0);
  } else if (t_boundary) {
    set_vertex_halfedge(m, t);
  } else {
    set_vertex_halfedge(m, n0);
  }
  if (halfedge(b) == t) set_vertex_halfedge(b, n1);
  return h;
}

bool HalfedgeMesh::can_unsplit(Halfedge h) const {
  if (!h.is_valid() || h.idx() >= num_halfedges()) return false;
  const Halfedge t = twin(h);
  const bool above = !is_boundary(h), below = !is_boundary(t);
  if (!above && !below) return false;
  const Vertex a = tail(h), m = tip(h);
  if (valence(m) != (above && below ? 4u : 3u)) return false;
  // m -> b: two steps around m from m -> a, on either side.
  Halfedge n0;
  Vertex c, d;
  if (above) {
    const Halfedge k0 = next(h);
    c = tip(k0);
    n0 = next(twin(k0));
    if (is_boundary(twin(k0))) return false;
  }
  if (below) {
    const Halfedge l1 = next(next(t));  // d -> m
    d = tail(l1);
    const Halfedge n1 = prev(twin(l1));  // b -> m, in (b, m, d)
    if (is_boundary(twin(l1))) return false;
    if (above && twin(n1) != n0) return false;
    n0 = twin(n1);
  }
  const Vertex b = tip(n0);
  if (b == a || find_halfedge(a, b).is_valid()) return false;
  if (above && below && c == d) return false;
  // On the boundary, [m, b] is the other boundary edge.
  if (!above && !is_boundary(n0)) return false;
  if (!below && !is_boundary(twin(n0))) return false;
  return true;
}

HalfedgeMesh::Moves HalfedgeMesh::unsplit(Halfedge h) {
  DELMESH_ASSERT(can_unsplit(h));
  // split()'s names: h = a -> m, t = m -> a; faces (a, m, c), (m, b, c)
  // above and (b, m, d), (m, a, d) below; a side without faces is a boundary.
  const Halfedge t = twin(h);
  const bool above = !is_boundary(h), below = !is_boundary(t);
  const Vertex m = tip(h);
  Halfedge k0, h1, h2;  // m -> c, b -> c, c -> a
  Halfedge n0;          // m -> b
  Halfedge l0, t1, t2;  // m -> d, a -> d, d -> b
  if (above) {
    k0 = next(h);
    h2 = next(k0);
    n0 = next(twin(k0));
    h1 = next(n0);
  }
  if (below) {
    t1 = next(t);
    l0 = twin(next(t1));
    t2 = next(l0);
    if (!above) n0 = twin(next(t2));
  }
  const Halfedge n1 = twin(n0);
  const Vertex b = tip(n0);
  // Boundary neighbours before anything changes.
  const Halfedge before_n1 = above && !below ? prev(n1) : Halfedge();
  const Halfedge after_n0 = !above ? next(n0) : Halfedge();

  set_tip(h, b);  // h: a -> b; t: b -> a
  if (above) {
    const Face f0 = face(h);
    set_next(h, h1);
    set_next(h1, h2);
    set_next(h2, h);
    set_face(h1, f0);
    set_face_halfedge(f0, h);
    if (halfedge(tip(k0)) == twin(k0)) set_vertex_halfedge(tip(k0), h2);
  } else {
    set_next(h, after_n0);
  }
  if (below) {
    const Face f1 = face(t);
    set_next(t, t1);
    set_next(t1, t2);
    set_next(t2, t);
    set_face(t2, f1);
    set_face_halfedge(f1, t);
    if (halfedge(tip(l0)) == twin(l0)) set_vertex_halfedge(tip(l0), t2);
  } else {
    set_next(before_n1, t);
  }
  if (halfedge(b) == n1) set_vertex_halfedge(b, t);

  // The removed elements, now unreferenced; each is replaced by the last.
  Moves moves;
  std::array<std::uint32_t, 3> edges{};
  std::size_t ne = 0;
  edges[ne++] = edge(n0).idx();
  if (above) edges[ne++] = edge(k0).idx();
  if (below) edges[ne++] = edge(l0).idx();
  std::array<std::uint32_t, 2> faces{};
  std::size_t nf = 0;
  if (above) faces[nf++] = face(twin(k0)).idx();
  if (below) faces[nf++] = face(l0).idx();
  std::sort(edges.begin(), edges.begin() + ne, std::greater<>());
  std::sort(faces.begin(), faces.begin() + nf, std::greater<>());
  for (std::size_t i = 0; i < ne; ++i) {
    const auto last = static_cast<std::uint32_t>(num_edges() - 1);
    if (edges[i] != last) {
      move_edge(last, edges[i]);
      moves.edges[moves.num_edge_moves++] = {last, edges[i]};
    }
    link_.resize(link_.size() - 2);
    face_.resize(face_.size() - 2);
  }
  for (std::size_t i = 0; i < nf; ++i) {
    const auto last = static_cast<std::uint32_t>(num_faces() - 1);
    if (faces[i] != last) {
      move_face(last, faces[i]);
      moves.faces[moves.num_face_moves++] = {last, faces[i]};
    }
    face_halfedge_.pop_back();
  }
  const auto last = static_cast<std::uint32_t>(num_vertices() - 1);
  if (m.idx() != last) {
    move_vertex(last, m.idx());
    moves.vertices[moves.num_vertex_moves++] = {last, m.idx()};
  }
  vertex_halfedge_.pop_back();
  return moves;
}

void HalfedgeMesh::move_edge(std::uint32_t from, std::uint32_t to) {
  // Who points at the two halfedges, found before anything moves.
  std::array<Halfedge, 2> before{};
  for (int i = 0; i < 2; ++i) before[i] = prev(Halfedge(2 * from + i));
  for (std::uint32_t i = 0; i < 2; ++i) {
    const Halfedge o(2 * from + i), n(2 * to + i);
    link_[n.idx()] = link_[o.idx()];
    face_[n.idx()] = face_[o.idx()];
  }
  for (std::uint32_t i = 0; i < 2; ++i) {
    const Halfedge o(2 * from + i), n(2 * to + i);
    // The predecessor may be the edge's other halfedge (a dangling edge).
    Halfedge p = before[i];
    if (edge(p).idx() == from) p = Halfedge(2 * to + (p.idx() & 1u));
    set_next(p, n);
    const Vertex v = tail(n);
    if (halfedge(v) == o) set_vertex_halfedge(v, n);
    if (!is_boundary(n) && halfedge(face(n)) == o) set_face_halfedge(face(n), n);
  }
}

void HalfedgeMesh::move_face(std::uint32_t from, std::uint32_t to) {
  face_halfedge_[to] = face_halfedge_[from];
  Halfedge g = halfedge(Face(to));
  for (int k = 0; k < 3; ++k, g = next(g)) set_face(g, Face(to));
}

void HalfedgeMesh::move_vertex(std::uint32_t from, std::uint32_t to) {
  vertex_halfedge_[to] = vertex_halfedge_[from];
  const Halfedge start = halfedge(Vertex(to));
  if (!start.is_valid()) return;
  Halfedge g = start;
  do {
    set_tip(twin(g), Vertex(to));
    g = rotate_cw(g);
  } while (g != start);
}

HalfedgeMesh::HalfedgeMesh(const HalfedgeMesh& other) { *this = other; }

HalfedgeMesh& HalfedgeMesh::operator=(const HalfedgeMesh& other) {
  if (this == &other) return *this;
  HalfedgeMesh copy;  // built apart, so that a failed allocation leaves *this as it was
  // With the source's capacity: a copy of a built mesh keeps the room for
  // refinement, so its first split does not copy every array again.
  copy.link_ = detail::huge_copy(other.link_, other.link_.capacity());
  copy.face_ = detail::huge_copy(other.face_, other.face_.capacity());
  copy.vertex_halfedge_ =
      detail::huge_copy(other.vertex_halfedge_, other.vertex_halfedge_.capacity());
  copy.face_halfedge_ = detail::huge_copy(other.face_halfedge_, other.face_halfedge_.capacity());
  return *this = std::move(copy);
}

void HalfedgeMesh::reserve(std::size_t vertices, std::size_t edges, std::size_t faces) {
  detail::reserve_huge(vertex_halfedge_, vertices);
  detail::reserve_huge(link_, 2 * edges);
  detail::reserve_huge(face_, 2 * edges);
  detail::reserve_huge(face_halfedge_, faces);
}

std::vector<Triangle> HalfedgeMesh::triangles() const {
  std::vector<Triangle> out = detail::huge_vector<Triangle>(num_faces());
  for (std::size_t f = 0; f < num_faces(); ++f) {
    const auto v = face_vertices(Face(static_cast<std::uint32_t>(f)));
    out[f] = {v[0].idx(), v[1].idx(), v[2].idx()};
  }
  return out;
}

}  // namespace delmesh
