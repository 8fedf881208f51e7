#pragma once
// Internal: the constraint segments of the geometry-preserving refinement
// (the region borders: creases and boundary edges), and the radius around
// each input vertex inside which only shell points are used.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory_resource>

#include "delmesh/geometry/mesh_geometry.h"

namespace delmesh::detail {

inline constexpr std::uint32_t kNone = 0xffffffffu;

// An input constraint edge [a, b]; its pieces (subedges) share it.
struct Segment {
  Vertex a, b;
  // Below these distances from a and b only shell points are used (the
  // termination argument needs non-shell points bounded away from them).
  double ra, rb;
};

class Constraints {
 public:
  Constraints(const HalfedgeMesh& m, const Positions& pos, std::pmr::memory_resource* r)
      : m_(m), pos_(pos), segment_(r), segments_(r), input_min_edge_(r) {}

  // Per edge: its segment's index, or kNone (not a split constraint).
  std::pmr::vector<std::uint32_t>& per_edge() { return segment_; }
  [[nodiscard]] const std::pmr::vector<std::uint32_t>& per_edge() const { return segment_; }
  [[nodiscard]] std::uint32_t of(Edge e) const { return segment_[e.idx()]; }
  void set(Edge e, std::uint32_t s) { segment_[e.idx()] = s; }
  // e's segment, made (e whole) if e is not a piece of one yet.
  const Segment& segment_of(Edge e);
  std::pmr::vector<Segment>& segments() { return segments_; }
  std::pmr::vector<double>& input_min_edge() { return input_min_edge_; }

  // Records v's shortest input edge before an operation changes its star.
  void record_input_edges(Vertex v) {
    if (v.idx() < input_min_edge_.size() && std::isnan(input_min_edge_[v.idx()]))
      input_min_edge_[v.idx()] = shortest_edge_at(v);
  }
  // All of them at once, in edge order: where many vertices are recorded,
  // one pass costs less than a star walk each.
  void record_all_input_edges();

 private:
  [[nodiscard]] double shortest_edge_at(Vertex v) const;
  [[nodiscard]] Segment make_segment(Vertex a, Vertex b) const;

  const HalfedgeMesh& m_;
  const Positions& pos_;
  std::pmr::vector<std::uint32_t> segment_;  // per edge: index into segments_, or kNone
  std::pmr::vector<Segment> segments_;
  // Per input vertex: its shortest input edge, recorded before the first
  // operation that changes its star (NaN until then: the star is the input's).
  std::pmr::vector<double> input_min_edge_;
};

}  // namespace delmesh::detail
