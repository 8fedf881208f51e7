// Pruning (after the refinement, with the lens rule): an added vertex on a
// crease whose removal leaves every edge locally Delaunay is removed. Its
// fans are flipped down to one face on each side within their regions, the
// vertex is unsplit, and if any edge is then not locally Delaunay it goes
// back where it was.

#include <limits>

#include "conformer.h"

namespace delmesh::detail {

// Empties the split queues; the edges of live entries (not stale, still not
// locally Delaunay) go to `live`.
void Conformer::take_live_splits(std::vector<std::uint32_t>& live) {
  live.clear();
  for (RefineQueues::Queue* q : {&queues_.splits, &queues_.forced}) {
    while (!q->empty()) {
      const QueueEntry top = q->top();
      q->pop();
      if (top.edge < m_.num_edges() && queues_.current(top) && needs_work(Edge(top.edge)))
        live.push_back(top.edge);
    }
  }
}

// m_.unsplit(into), with every array beside the mesh following its moves;
// the edge indices in `follow` follow too.
void Conformer::unsplit(Halfedge into, std::vector<std::uint32_t>& follow) {
  // Each neighbour loses its edge to the removed vertex.
  for_each_outgoing(m_, m_.tip(into), [&](Halfedge g) { mark_lost_edge(m_.tip(g)); });
  // Marked before, so that the marks move with the edges: the merged edge
  // takes the slot of one at the removed vertex.
  changed_around(m_.tip(into));
  detail::grow_to(certificate_.marks(), m_.num_edges(), std::uint8_t{1});
  const HalfedgeMesh::Moves mv = m_.unsplit(into);
  if (prov_) prov_->on_unsplit(mv, m_);
  ++ops_;
  apply_moves(pos_.raw(), mv.vertices, mv.num_vertex_moves, m_.num_vertices());
  apply_moves(constraints_.per_edge(), mv.edges, mv.num_edge_moves, m_.num_edges());
  apply_moves(queues_.stamps(), mv.edges, mv.num_edge_moves, m_.num_edges());
  apply_moves(certificate_.marks(), mv.edges, mv.num_edge_moves, m_.num_edges());
  apply_moves(regions_.labels(), mv.faces, mv.num_face_moves, m_.num_faces());
  apply_moves(lost_edge_, mv.vertices, mv.num_vertex_moves, m_.num_vertices());
  for (std::uint32_t& e : follow) {
    for (std::size_t i = 0; i < mv.num_edge_moves; ++i)
      if (e == mv.edges[i].from) {
        e = mv.edges[i].to;
        break;
      }
    if (e < m_.num_edges()) changed(Edge(e));  // the merged edge among them
  }
}

namespace {

// v's two crease edges hp (to p) and hq (to q), of one segment; false if v
// has another number of them.
bool crease_pair(const HalfedgeMesh& m, const Constraints& cons, Vertex v, Halfedge& hp,
                 Halfedge& hq) {
  const Halfedge start = m.halfedge(v);
  Halfedge g = start;
  do {
    if (cons.of(HalfedgeMesh::edge(g)) != kNone) {
      if (!hp.is_valid()) {
        hp = g;
      } else if (!hq.is_valid()) {
        hq = g;
      } else {
        return false;
      }
    }
    g = m.rotate_cw(g);
  } while (g != start);
  return hq.is_valid() && cons.of(HalfedgeMesh::edge(hp)) == cons.of(HalfedgeMesh::edge(hq));
}

}  // namespace

// Flips v's fans (walking clockwise from [v, p], the faces up to [v, q] are
// one side, the rest the other) down to one face each side, within their
// regions; the edges flipped go to prune_edges_.
bool Conformer::flatten_fans(Vertex v, Vertex pv, Vertex qv) {
  for_each_outgoing(m_, v, [&](Halfedge g) { record_input_edges(m_.tip(g)); });
  std::vector<std::uint32_t>& touched = prune_edges_;
  touched.clear();
  bool reduced = true;
  while (m_.valence(v) > 4 && reduced && !out_of_operations()) {
    reduced = false;
    const Halfedge s0 = m_.halfedge(v);
    Halfedge g = s0;
    do {
      const Edge e = HalfedgeMesh::edge(g);
      // Never the last face of a fan: that flip would join p and q through
      // v, a straight angle (rounding would decide its orientation).
      const Vertex c = m_.tip(m_.next(g)), d = m_.tip(m_.next(HalfedgeMesh::twin(g)));
      const bool joins_pq = (c == pv && d == qv) || (c == qv && d == pv);
      if (!joins_pq && constraints_.of(e) == kNone && m_.can_flip(e) &&
          regions_.flip_keeps_region(e)) {
        mark_lost_edge(m_.tail(g));
        mark_lost_edge(m_.tip(g));
        m_.flip(e);
        changed_quad(e);
        ++ops_;
        ++rep_.swaps;
        touched.push_back(e.idx());
        reduced = true;
        break;
      }
      g = m_.rotate_cw(g);
    } while (g != s0);
  }
  return m_.valence(v) == 4;
}

bool Conformer::prune_vertex(Vertex v) {
  if (m_.is_isolated(v) || m_.is_boundary(v)) return false;
  Halfedge hp, hq;
  if (!crease_pair(m_, constraints_, v, hp, hq)) return false;
  const Vertex pv = m_.tip(hp), qv = m_.tip(hq);
  const Vec3& p = pos_[pv];
  const Vec3& q = pos_[qv];
  // Without v, [p, q]'s apex in each fan is the vertex of its rim that sees
  // it at the largest angle (the region's constrained Delaunay triangle on
  // it), so the sum of the two largest angles must not exceed pi: the sum of
  // their smallest cotangents >= 0. A rounded filter: the exact tests of
  // the queues decide below.
  double min_cot[2] = {std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity()};
  std::uint32_t lab[2] = {kNone, kNone};
  int side = 0;
  Halfedge g = m_.rotate_cw(hp);
  while (true) {
    const std::uint32_t l = label(g);
    if (l == kWild || (lab[side] != kNone && l != lab[side])) return false;
    lab[side] = l;
    if (g == hq) {
      side = 1;
    } else if (g == hp) {
      break;
    } else {
      const Vec3& x = pos_[m_.tip(g)];
      const Vec3 u = p - x, w = q - x;
      min_cot[side] = std::min(min_cot[side], u.dot(w) / u.cross(w).norm());
    }
    g = m_.rotate_cw(g);
  }
  if (lab[0] == lab[1] || !(min_cot[0] + min_cot[1] >= -1e-9)) return false;

  const bool flat = flatten_fans(v, pv, qv);
  std::vector<std::uint32_t>& touched = prune_edges_;
  const Halfedge into = HalfedgeMesh::twin(hp);  // p -> v; crease edges are never flipped
  bool merged = false;
  const Vec3 x = pos_[v];
  if (flat && m_.can_unsplit(into)) {
    // The merged faces (p, q, c) and (q, p, d) turn as (p, v, c) and
    // (v, p, d) do, each seen from a point off its own plane.
    const Vec3& c = pos_[m_.tip(m_.next(into))];
    const Vec3& d = pos_[m_.tip(m_.next(hp))];
    merged = PlaneTurn(p, x, c).same(p, q, c) && PlaneTurn(x, p, d).same(q, p, d);
  }
  std::vector<std::uint32_t>& live = prune_live_;
  if (merged) {
    touched.push_back(HalfedgeMesh::edge(into).idx());
    unsplit(into, touched);
    for (const std::uint32_t e : touched) consider_quad(Edge(e));
    drain_planar();
    take_live_splits(live);
    if (live.empty()) {
      ++rep_.vertices_removed;
      return true;
    }
    // Not locally Delaunay somewhere: v goes back where it was, and the
    // regions' flips give back their triangulations (unique up to ties, so
    // every crease sees the same apex angles as before).
    split_at(Edge(touched.back()), x);
    touched.pop_back();
  } else {
    for (const std::uint32_t e : touched) consider_quad(Edge(e));
  }
  drain_planar();
  take_live_splits(live);
  for (const std::uint32_t e : live) consider(Edge(e));
  return false;
}

void Conformer::prune() {
  const std::size_t n_in = rep_.input.vertices;
  // Sweeps from the last added vertex down, each trying the vertices that
  // lost an edge since they were last tried, until one removes nothing; each
  // sweep but the last removes one or more, so they are at most the added
  // vertices in number.
  std::size_t removed;
  do {
    removed = rep_.vertices_removed;
    for (std::size_t i = m_.num_vertices(); i-- > n_in && !out_of_operations();) {
      if (!lost_edge_[i]) continue;
      lost_edge_[i] = 0;
      (void)prune_vertex(Vertex(static_cast<std::uint32_t>(i)));
    }
  } while (rep_.vertices_removed > removed && !out_of_operations());
}

}  // namespace delmesh::detail
