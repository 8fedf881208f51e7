// The constraint segments and the input edge lengths their radii come from.

#include "constraints.h"

#include <algorithm>

namespace delmesh::detail {
namespace {

// Fraction of the shortest input edge at a vertex inside which only shell
// points are used (docs/design.md, "Preserving the geometry").
constexpr double kFreeRadius = 0.09375;

// A squared length whose square root is the length to full precision (no
// under- or overflow in the square); outside, lengths are computed scaled.
inline bool square_in_range(double sq) { return sq > 1e-290 && sq < 1e290; }

}  // namespace

const Segment& Constraints::segment_of(Edge e) {
  if (segment_[e.idx()] == kNone) {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    segment_[e.idx()] = static_cast<std::uint32_t>(segments_.size());
    segments_.push_back(make_segment(m_.tail(h), m_.tip(h)));
  }
  return segments_[segment_[e.idx()]];
}

void Constraints::record_all_input_edges() {
  // In place (a fresh array costs a page fault per 4 KiB): the smallest
  // squares first, then what shortest_edge_at returns, the square root of
  // the same smallest square. Out of range, and for isolated vertices, NaN:
  // record_input_edges computes those as before.
  auto& r = input_min_edge_;
  std::fill(r.begin(), r.end(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m_.num_edges(); ++i) {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(static_cast<std::uint32_t>(i)), 0);
    const Vertex a = m_.tail(h), b = m_.tip(h);
    const double sq = (pos_[b] - pos_[a]).squaredNorm();
    r[a.idx()] = std::min(r[a.idx()], sq);
    r[b.idx()] = std::min(r[b.idx()], sq);
  }
  for (double& x : r)
    x = square_in_range(x) ? std::sqrt(x) : std::numeric_limits<double>::quiet_NaN();
}

double Constraints::shortest_edge_at(Vertex v) const {
  // One square root: it is monotone, so this is the shortest of the norms.
  double shortest = std::numeric_limits<double>::infinity();
  Halfedge arg;
  const Halfedge start = m_.halfedge(v);
  Halfedge h = start;
  do {
    const double sq = (pos_[m_.tip(h)] - pos_[v]).squaredNorm();
    if (sq < shortest) {
      shortest = sq;
      arg = h;
    }
    h = m_.rotate_cw(h);
  } while (h != start);
  if (square_in_range(shortest)) return std::sqrt(shortest);
  // The square under- or overflows: the length, computed scaled (exact).
  return edge_length(m_, pos_, HalfedgeMesh::edge(arg));
}

Segment Constraints::make_segment(Vertex a, Vertex b) const {
  // An input vertex's radius comes from its shortest input edge; a new
  // vertex's from its shortest edge now.
  auto radius = [&](Vertex v) {
    const bool recorded = v.idx() < input_min_edge_.size() && !std::isnan(input_min_edge_[v.idx()]);
    return kFreeRadius * (recorded ? input_min_edge_[v.idx()] : shortest_edge_at(v));
  };
  return {a, b, radius(a), radius(b)};
}

}  // namespace delmesh::detail
