#pragma once
/// \file
/// HalfedgeMesh: connectivity of a manifold, consistently oriented triangle
/// mesh with or without boundary. Geometry (positions, lengths) lives beside it
/// in VertexData / EdgeData, so extrinsic and intrinsic code share one mesh.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "delmesh/core/assert.h"
#include "delmesh/core/handles.h"
#include "delmesh/core/indexed_mesh.h"

namespace delmesh {

namespace detail {
struct MeshAccess;  // src/core/prefetch.h: cache hints on the arrays
}  // namespace detail

/// Index-based halfedge structure, an array per field (next and tip of a
/// halfedge side by side, since they are read together). The two halfedges
/// of an edge e are 2e and 2e+1, so twin(h) = h ^ 1 and edge(h) = h / 2. A
/// boundary halfedge has no face; boundary halfedges are linked by next()
/// into one loop per hole. A boundary vertex's outgoing halfedge
/// (halfedge(Vertex)) is its boundary halfedge, so is_boundary(Vertex) is
/// O(1). Isolated (unreferenced) vertices are allowed and have an invalid
/// outgoing halfedge.
///
/// Invariants (checked by validate()): twin/next/prev consistency, every
/// interior face is a triangle, edge- and vertex-manifold, no two edges join
/// the same pair of vertices, consistent orientation.
class HalfedgeMesh {
public:
  HalfedgeMesh() = default;
  /// Copies get the storage a built mesh has: arrays of 4 MiB or more on
  /// transparent huge pages where the system offers them (docs/design.md,
  /// "Page faults"). Moves keep the storage they take.
  HalfedgeMesh(const HalfedgeMesh& other);
  HalfedgeMesh& operator=(const HalfedgeMesh& other);
  HalfedgeMesh(HalfedgeMesh&&) noexcept = default;
  HalfedgeMesh& operator=(HalfedgeMesh&&) noexcept = default;
  ~HalfedgeMesh() = default;

  /// Builds connectivity for `num_vertices` vertices from `triangles`.
  /// Vertex i of the result is index i of the input; face f is triangle f.
  /// \throws TopologyError naming the face, edge or vertex when the triangles
  ///   are not a manifold, consistently oriented mesh: an index out of range, a
  ///   vertex repeated in a face, an edge with more than two faces, a duplicate
  ///   face, a pinched (non-manifold) vertex, inconsistent orientation (with a
  ///   note whether re-orienting could fix it) or a non-orientable surface.
  static HalfedgeMesh from_triangles(std::size_t num_vertices,
                                     std::span<const Triangle> triangles);

  // --- sizes -------------------------------------------------------------
  [[nodiscard]] std::size_t num_vertices() const { return vertex_halfedge_.size(); }
  [[nodiscard]] std::size_t num_halfedges() const { return link_.size(); }
  [[nodiscard]] std::size_t num_edges() const { return link_.size() / 2; }
  [[nodiscard]] std::size_t num_faces() const { return face_halfedge_.size(); }

  // --- navigation --------------------------------------------------------
  [[nodiscard]] Halfedge next(Halfedge h) const { return Halfedge(link_[h.idx()].next); }
  [[nodiscard]] static Halfedge twin(Halfedge h) { return Halfedge(h.idx() ^ 1u); }
  /// Previous halfedge in h's loop: O(1) on a face, O(valence) on a boundary.
  [[nodiscard]] Halfedge prev(Halfedge h) const;
  /// The vertex h points at.
  [[nodiscard]] Vertex tip(Halfedge h) const { return Vertex(link_[h.idx()].tip); }
  /// The vertex h leaves from.
  [[nodiscard]] Vertex tail(Halfedge h) const { return tip(twin(h)); }
  /// The face left of h; invalid for a boundary halfedge.
  [[nodiscard]] Face face(Halfedge h) const { return Face(face_[h.idx()]); }
  [[nodiscard]] static Edge edge(Halfedge h) { return Edge(h.idx() >> 1); }
  /// Halfedge i (0 or 1) of e; halfedge(e, 0) is the canonical one.
  [[nodiscard]] static Halfedge halfedge(Edge e, int i = 0) {
    return Halfedge(2 * e.idx() + static_cast<std::uint32_t>(i));
  }
  /// An outgoing halfedge of v; the boundary one if v is on the boundary;
  /// invalid if v is isolated.
  [[nodiscard]] Halfedge halfedge(Vertex v) const { return Halfedge(vertex_halfedge_[v.idx()]); }
  /// A halfedge of f.
  [[nodiscard]] Halfedge halfedge(Face f) const { return Halfedge(face_halfedge_[f.idx()]); }

  /// Next outgoing halfedge around tail(h), clockwise: next(twin(h)).
  [[nodiscard]] Halfedge rotate_cw(Halfedge h) const { return next(twin(h)); }
  /// Next outgoing halfedge around tail(h), counter-clockwise. O(1) inside a
  /// face; on a boundary vertex, rotating past the boundary is O(valence).
  [[nodiscard]] Halfedge rotate_ccw(Halfedge h) const { return twin(prev(h)); }

  // --- queries -----------------------------------------------------------
  [[nodiscard]] bool is_boundary(Halfedge h) const { return !face(h).is_valid(); }
  [[nodiscard]] bool is_boundary(Edge e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  [[nodiscard]] bool is_boundary(Vertex v) const {
    const Halfedge h = halfedge(v);
    return h.is_valid() && is_boundary(h);
  }
  [[nodiscard]] bool is_isolated(Vertex v) const { return !halfedge(v).is_valid(); }
  /// Number of edges at v (0 for an isolated vertex).
  [[nodiscard]] std::size_t valence(Vertex v) const;
  /// The halfedge from a to b, or an invalid handle if there is none. O(valence).
  [[nodiscard]] Halfedge find_halfedge(Vertex a, Vertex b) const;
  /// The three vertices of f in orientation order.
  [[nodiscard]] std::array<Vertex, 3> face_vertices(Face f) const;

  // --- mutations ---------------------------------------------------------
  /// True if e is an interior edge whose flip keeps the mesh valid: the two
  /// opposite vertices differ and are not already joined by an edge.
  [[nodiscard]] bool can_flip(Edge e) const;

  /// Replaces interior edge e = [a, b] with faces (a, b, c), (b, a, d) by the
  /// edge [c, d] with faces (c, d, b) and (d, c, a). The edge keeps its index;
  /// both faces keep their indices; no element is created or deleted.
  /// \pre can_flip(e) (asserted).
  ///
  ///     |     c               c     |
  ///     |    / \             /|\    |
  ///     |   a---b    ->     a | b   |
  ///     |    \ /             \|/    |
  ///     |     d               d     |
  void flip(Edge e);

  /// True if e is an interior edge whose two sides are different faces: the
  /// condition for a flip in a Delta-complex (intrinsic triangulations), where
  /// the flipped edge may join two already joined vertices or a vertex to
  /// itself (Definition 2).
  [[nodiscard]] bool can_flip_topologically(Edge e) const;

  /// flip() without the simplicial-complex checks: the result may have
  /// several edges between two vertices or an edge from a vertex to itself.
  /// For intrinsic triangulations; validate such a mesh with
  /// ValidateOptions::allow_delta_complex.
  /// \pre can_flip_topologically(e) (asserted).
  void flip_unchecked(Edge e);

  /// Splits edge e = [a, b] (a = tail(halfedge(e, 0))) at a new vertex m,
  /// appended with index num_vertices(). Every face at e is split in two.
  /// halfedge(e, 0) keeps its index and now runs a -> m; the new edge [m, b]
  /// and the new edges to the opposite vertices, and one new face per split
  /// face, are appended. Works for interior and boundary edges.
  /// \returns the halfedge a -> m, pointing at the new vertex.
  ///
  ///     |     c               c     |
  ///     |    / \             /|\    |
  ///     |   a---b    ->     a-m-b   |
  ///     |    \ /             \|/    |
  ///     |     d               d     |
  Halfedge split(Edge e);

  /// The index moves unsplit() made. A removed element's index is taken by
  /// the element last in its array, so every other index is kept; arrays kept
  /// beside the mesh (positions, per-edge or per-face attributes) follow with
  /// apply_moves(), in the order given.
  struct Moves {
    struct Move {
      std::uint32_t from, to;
    };
    std::array<Move, 1> vertices{};
    std::array<Move, 3> edges{};
    std::array<Move, 2> faces{};
    std::uint8_t num_vertex_moves = 0, num_edge_moves = 0, num_face_moves = 0;
  };

  /// True if unsplit(h) applies: m = tip(h) has exactly the star a split of
  /// an edge [a, b] leaves (a = tail(h); valence 4 with four faces, or
  /// valence 3 on the boundary with [a, m] and [m, b] boundary edges), a and
  /// b are not joined by an edge, and the two opposite vertices differ.
  [[nodiscard]] bool can_unsplit(Halfedge h) const;

  /// The inverse of split(): removes m = tip(h) from the edge [a, m, b]
  /// (a = tail(h)). Edge(h) becomes [a, b] (h runs a -> b); the faces of h
  /// and of its twin become the merged faces (a, b, c) and (b, a, d); m, the
  /// edges [m, b], [m, c] and [m, d] and the faces (m, b, c) and (b, m, d)
  /// are removed (on the boundary, one side's of each), and the last vertex,
  /// edges and faces take their indices. So every element keeps its index
  /// except the last ones, edge(h) and its faces included when they are
  /// last: follow them through the returned Moves. O(valence) of the
  /// vertices involved. Positions are not looked at: the caller decides that
  /// the merged faces are what it wants.
  /// \pre can_unsplit(h) (asserted).
  Moves unsplit(Halfedge h);

  /// Appends an isolated vertex (no halfedge) and returns it.
  Vertex add_isolated_vertex();

  /// Reserves storage for the given totals (vertices, edges, faces).
  void reserve(std::size_t vertices, std::size_t edges, std::size_t faces);



  /// The faces as a triangle list, in face order.
  [[nodiscard]] std::vector<Triangle> triangles() const;

private:
  friend struct detail::MeshAccess;
  friend class MeshValidator;

  Halfedge new_edge(Vertex a, Vertex b);  // returns a -> b
  Face new_face();
  // unsplit(): the element last in its array takes index `to`.
  void move_edge(std::uint32_t from, std::uint32_t to);
  void move_face(std::uint32_t from, std::uint32_t to);
  void move_vertex(std::uint32_t from, std::uint32_t to);
  void set_next(Halfedge h, Halfedge n) { link_[h.idx()].next = n.idx(); }
  void set_tip(Halfedge h, Vertex v) { link_[h.idx()].tip = v.idx(); }
  void set_face(Halfedge h, Face f) { face_[h.idx()] = f.idx(); }
  void set_vertex_halfedge(Vertex v, Halfedge h) { vertex_halfedge_[v.idx()] = h.idx(); }
  void set_face_halfedge(Face f, Halfedge h) { face_halfedge_[f.idx()] = h.idx(); }

  // next and tip side by side: navigation reads both (tip(next(h))), and a
  // swap's halfedges are scattered, so one cache line per halfedge instead
  // of two.
  struct Link {
    std::uint32_t next;
    std::uint32_t tip;
  };
  std::vector<Link> link_;                      // per halfedge
  std::vector<std::uint32_t> face_;             // per halfedge (invalid on boundary)
  std::vector<std::uint32_t> vertex_halfedge_;  // per vertex (outgoing)
  std::vector<std::uint32_t> face_halfedge_;    // per face
};

/// Applies the index moves of HalfedgeMesh::unsplit() to an attribute array
/// `a` kept beside the mesh: pass the member of Moves for its kind (vertices,
/// edges or faces), that member's count and the mesh's new count of them.
template <class Array, std::size_t N>
void apply_moves(Array& a, const std::array<HalfedgeMesh::Moves::Move, N>& moves, std::size_t count,
                 std::size_t new_size) {
  for (std::size_t i = 0; i < count; ++i) a[moves[i].to] = a[moves[i].from];
  a.resize(new_size);
}

}  // namespace delmesh
