#pragma once
// Internal: the certificate behind the final check of both runners without
// statistics (docs/design.md, "Verification"). A byte per edge, 0 only where
// the last exact test since the edge's faces last changed found it locally
// Delaunay. Positions never change during a run and an edge's verdict
// depends only on its two faces, so such an edge is still LD: the check
// re-tests only the marked ones and finds what a full scan would.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "delmesh/core/growth.h"
#include "delmesh/core/halfedge_mesh.h"

namespace delmesh::detail {

class EdgeCertificate {
 public:
  /// After the first scan: its NLD edges marked, every other certified.
  void start(std::size_t num_edges, const std::vector<std::uint32_t>& nld, std::size_t reserve) {
    reserve_huge(marks_, reserve);
    marks_.assign(num_edges, 0);
    for (const std::uint32_t e : nld) marks_[e] = 1;
  }
  /// e's faces changed (a flip, a split, an unsplit): `num_edges` is the
  /// mesh's count now (new edges are marked).
  void changed(Edge e, std::size_t num_edges) {
    if (marks_.size() <= e.idx()) grow_to(marks_, num_edges, std::uint8_t{1});
    marks_[e.idx()] = 1;
  }
  /// An exact test just found e locally Delaunay in the current mesh.
  void certified(Edge e) {
    if (e.idx() < marks_.size()) marks_[e.idx()] = 0;
  }
  /// Every edge that needs work, by increasing index, testing only the
  /// marked ones (and any past the marks); those found LD are certified.
  template <class NeedsWork>
  std::vector<std::uint32_t> check(std::size_t num_edges, NeedsWork&& needs_work) {
    std::vector<std::uint32_t> nld;
    const std::size_t known = std::min(num_edges, marks_.size());
    for (std::size_t i = 0; i < num_edges; ++i) {
      if (i < known && marks_[i] == 0) continue;
      const Edge e(static_cast<std::uint32_t>(i));
      if (needs_work(e)) {
        nld.push_back(e.idx());
        changed(e, num_edges);
      } else {
        certified(e);
      }
    }
    return nld;
  }
  /// The marks themselves, for arrays that follow a mesh's moves.
  std::vector<std::uint8_t>& marks() { return marks_; }

 private:
  std::vector<std::uint8_t> marks_;
};

}  // namespace delmesh::detail
