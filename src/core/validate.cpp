#include "delmesh/core/validate.h"

#include <fmt/format.h>

namespace delmesh {

std::string ValidationReport::to_string() const {
  std::string s;
  for (const auto& p : problems) {
    if (!s.empty()) s += '\n';
    s += p;
  }
  return s;
}

// Friend of HalfedgeMesh: reads the raw arrays so that it can check even a
// structure whose navigation would loop or go out of range.
class MeshValidator {
public:
  MeshValidator(const HalfedgeMesh& m, const ValidateOptions& opt)
      : m_(m), max_(opt.max_problems), delta_(opt.allow_delta_complex) {}

  ValidationReport run() {
    check_arrays() && check_halfedges() && check_faces() && check_vertices();
    return std::move(report_);
  }

private:
  template <class... Args>
  bool fail(fmt::format_string<Args...> f, Args&&... args) {
    if (report_.problems.size() < max_)
      report_.problems.push_back(fmt::format(f, std::forward<Args>(args)...));
    return report_.problems.size() < max_;
  }

  bool check_arrays() {
    const std::size_t nh = m_.link_.size();
    if (m_.face_.size() != nh || nh % 2 != 0) {
      fail("halfedge arrays have inconsistent sizes");
      return false;
    }
    bool ok = true;
    for (std::size_t h = 0; h < nh; ++h) {
      if (m_.link_[h].next >= nh)
        ok = fail("halfedge {}: next {} out of range", h, m_.link_[h].next) && false;
      if (m_.link_[h].tip >= m_.num_vertices())
        ok = fail("halfedge {}: tip out of range", h) && false;
      if (m_.face_[h] != Face::invalid_index && m_.face_[h] >= m_.num_faces())
        ok = fail("halfedge {}: face out of range", h) && false;
    }
    for (std::size_t v = 0; v < m_.num_vertices(); ++v)
      if (m_.vertex_halfedge_[v] != Halfedge::invalid_index && m_.vertex_halfedge_[v] >= nh)
        ok = fail("vertex {}: halfedge out of range", v) && false;
    for (std::size_t f = 0; f < m_.num_faces(); ++f)
      if (m_.face_halfedge_[f] >= nh) ok = fail("face {}: halfedge out of range", f) && false;
    return ok;
  }

  bool check_halfedges() {
    const std::size_t nh = m_.num_halfedges();
    std::vector<std::uint32_t> prev_count(nh, 0);
    for (std::size_t i = 0; i < nh; ++i) {
      const Halfedge h(static_cast<std::uint32_t>(i));
      const Halfedge n = m_.next(h);
      ++prev_count[n.idx()];
      if (m_.tail(n) != m_.tip(h))
        fail("halfedge {}: next {} does not start where it ends (tip {}, next's tail {})", i,
             n.idx(), m_.tip(h).idx(), m_.tail(n).idx());
      if (!delta_ && m_.tip(h) == m_.tail(h)) fail("edge {}: joins vertex {} to itself", i / 2, m_.tip(h).idx());
      if (m_.face(n) != m_.face(h))
        fail("halfedge {} and its next {} lie in different faces", i, n.idx());
      if (m_.is_boundary(h) && m_.is_boundary(HalfedgeMesh::twin(h)))
        fail("edge {}: has no face on either side", i / 2);
    }
    for (std::size_t i = 0; i < nh; ++i)
      if (prev_count[i] != 1) fail("halfedge {}: is the next of {} halfedges, not 1", i, prev_count[i]);
    return report_.ok();
  }

  bool check_faces() {
    for (std::size_t i = 0; i < m_.num_faces(); ++i) {
      const Face f(static_cast<std::uint32_t>(i));
      const Halfedge h = m_.halfedge(f);
      if (m_.face(h) != f) {
        fail("face {}: its halfedge {} belongs to face {}", i, h.idx(), m_.face(h).idx());
        continue;
      }
      if (m_.next(m_.next(m_.next(h))) != h) fail("face {}: is not a triangle", i);
      const auto v = m_.face_vertices(f);
      if (!delta_ && (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]))
        fail("face {}: repeats a vertex", i);
    }
    return report_.ok();
  }

  bool check_vertices() {
    const std::size_t nv = m_.num_vertices();
    std::vector<std::uint32_t> out_count(nv, 0), boundary_out(nv, 0);
    for (std::size_t i = 0; i < m_.num_halfedges(); ++i) {
      const Halfedge h(static_cast<std::uint32_t>(i));
      ++out_count[m_.tail(h).idx()];
      if (m_.is_boundary(h)) ++boundary_out[m_.tail(h).idx()];
    }
    std::vector<std::uint32_t> seen_tip(nv, Vertex::invalid_index);
    for (std::size_t i = 0; i < nv; ++i) {
      const Vertex v(static_cast<std::uint32_t>(i));
      const Halfedge start = m_.halfedge(v);
      if (!start.is_valid()) {
        if (out_count[i] != 0) fail("vertex {}: has edges but no halfedge", i);
        continue;
      }
      if (m_.tail(start) != v) {
        fail("vertex {}: its halfedge {} starts at vertex {}", i, start.idx(), m_.tail(start).idx());
        continue;
      }
      if (boundary_out[i] > 1) fail("vertex {}: non-manifold, {} boundary edges leave it", i, boundary_out[i]);
      if (boundary_out[i] == 1 && !m_.is_boundary(start))
        fail("vertex {}: on the boundary but its halfedge is not the boundary one", i);
      std::size_t count = 0;
      Halfedge h = start;
      do {
        ++count;
        const Vertex w = m_.tip(h);
        if (!delta_ && seen_tip[w.idx()] == i) fail("vertices {} and {}: joined by more than one edge", i, w.idx());
        seen_tip[w.idx()] = static_cast<std::uint32_t>(i);
        h = m_.rotate_cw(h);
      } while (h != start && count <= out_count[i]);
      if (count != out_count[i])
        fail("vertex {}: non-manifold, its {} edges form more than one fan", i, out_count[i]);
    }
    return report_.ok();
  }

  const HalfedgeMesh& m_;
  std::size_t max_;
  bool delta_;
  ValidationReport report_;
};

ValidationReport validate(const HalfedgeMesh& mesh, const ValidateOptions& options) {
  return MeshValidator(mesh, options).run();
}

}  // namespace delmesh
