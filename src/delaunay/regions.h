#pragma once
// Internal: the flat regions of the geometry-preserving refinement (maximal
// sets of exactly coplanar, consistently oriented faces), labelled lazily,
// and the flips that keep the surface.

#include <cstdint>
#include <memory_resource>
#include <utility>
#include <vector>

#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/geometry/predicates.h"

namespace delmesh::detail {

inline constexpr std::uint32_t kWild = 0xffffffffu;     // label of a collinear (zero-area) face
inline constexpr std::uint32_t kUnknown = 0xfffffffeu;  // an input face not labelled yet

// Orientation inside the plane of a reference triangle (a, b, c), exact: the
// sign of orient3d against a point off that plane.
class PlaneTurn {
 public:
  PlaneTurn(const Vec3& a, const Vec3& b, const Vec3& c)
      : r_(a + (b - a).cross(c - a)), s_(orient3d(a, b, c, r_)) {}
  // (x, y, z) turns as the reference does, which is not degenerate.
  [[nodiscard]] bool same(const Vec3& x, const Vec3& y, const Vec3& z) const {
    return s_ != Sign::zero && orient3d(x, y, z, r_) == s_;
  }

 private:
  Vec3 r_;
  Sign s_;
};

// Per face: its region's label. A face's region is found the first time it
// is asked for (label()), by a search from it: every operation asks for the
// faces it changes first, so the faces not asked for yet are untouched input
// faces, and the search sees the input's edges. A region is found whole the
// first time any of its faces is asked for, so this is the partition of the
// input into regions, computed only where the refinement goes.
class Regions {
 public:
  Regions(const HalfedgeMesh& m, const Positions& pos, std::pmr::memory_resource* r)
      : m_(m), pos_(pos), label_(r) {}

  // The label of h's face, found now if it is not known yet.
  std::uint32_t label(Halfedge h) { return resolve(m_.face(h).idx()); }
  std::uint32_t resolve(std::uint32_t f) {
    return label_[f] != kUnknown ? label_[f] : resolve_region(f);
  }
  // The stored label of face f (kUnknown if not asked for yet).
  [[nodiscard]] std::uint32_t stored(std::uint32_t f) const { return label_[f]; }
  void set(std::uint32_t f, std::uint32_t l) { label_[f] = l; }
  // A label for a face that is a plane of its own (after a surface swap).
  std::uint32_t fresh() { return next_label_++; }
  [[nodiscard]] std::uint32_t count() const { return next_label_; }
  std::pmr::vector<std::uint32_t>& labels() { return label_; }

  // With a tolerance: the bound on how far a label's faces lie from the input
  // surface (both ways, Hausdorff): 0 for input regions and their parts; a
  // surface swap's two new labels get its sides' larger bound plus what the
  // swap moves.
  [[nodiscard]] double error(std::uint32_t l) const {
    return l < error_.size() ? error_[l] : 0.0;
  }
  void set_error(std::uint32_t l, double bound) {
    error_.resize(next_label_, 0.0);
    error_[l] = bound;
  }
  [[nodiscard]] const std::vector<double>& errors() const { return error_; }

  // Flipping e keeps the surface: both faces in one region, or e is the
  // straight-angle edge of a collinear face (its apex lies on e).
  [[nodiscard]] bool planar_flip(Edge e);
  // Flipping e keeps its two faces a tiling of the same part of their plane.
  [[nodiscard]] bool flip_keeps_region(Edge e) const;
  // Per input edge: 1 where it is a fixed edge (MakeDelaunayOptions::
  // fixed_edges), which ends a region like a crease; empty: none.
  void set_fixed(std::vector<std::uint8_t> fixed) { fixed_ = std::move(fixed); }

 private:
  std::uint32_t resolve_region(std::uint32_t f);
  [[nodiscard]] bool joins_region(Edge e) const;

  const HalfedgeMesh& m_;
  const Positions& pos_;
  std::pmr::vector<std::uint32_t> label_;  // per face: region id, kWild or kUnknown
  std::vector<std::uint32_t> stack_;
  std::uint32_t next_label_ = 0;
  std::vector<double> error_;  // per label (see error())
  std::vector<std::uint8_t> fixed_;  // per input edge (see set_fixed)
};

}  // namespace delmesh::detail
