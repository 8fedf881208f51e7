#pragma once
// Internal: make_delaunay's scaling of the coordinates for the run.

#include <cmath>

#include "delmesh/geometry/mesh_geometry.h"
#include "geometry/power_scale.h"

namespace delmesh::detail {

// Coordinates far from 1 are scaled by a power of two for the run and back
// after it: the predicates are exact at any scale, but the split points and
// the statistics use squared lengths and cross products, which overflow
// (coordinates near 1e200) or underflow (near 1e-200) in doubles. Scaling by
// 2^k changes no decision or split point otherwise (docs/design.md). Only a
// scaling that is exact for every coordinate, and so gives the input back bit
// for bit, is applied.
class RunScale {
 public:
  explicit RunScale(Positions& pos) : pos_(pos), k_(positions_scale({pos.raw()})) {
    scale_positions(pos_.raw(), k_);
  }
  RunScale(const RunScale&) = delete;
  RunScale& operator=(const RunScale&) = delete;
  // Also when the run throws: the input comes back as it was.
  ~RunScale() { scale_positions(pos_.raw(), -k_); }
  [[nodiscard]] bool active() const { return k_ != 0; }
  /// The run's coordinates are the input's times 2^exponent().
  [[nodiscard]] int exponent() const { return k_; }
  /// True when the scaling back gives the positions from `first` on as they
  /// are now (always for the input's; a split point may fall below the
  /// doubles' full precision in the input's units: subnormal coordinates).
  [[nodiscard]] bool exact_back(std::size_t first) const {
    for (std::size_t v = first; v < pos_.size(); ++v)
      for (int i = 0; i < 3; ++i) {
        const double x = pos_.raw()[v][i];
        if (std::ldexp(std::ldexp(x, -k_), k_) != x) return false;
      }
    return true;
  }
  /// An area measured on the scaled mesh, in the input's units.
  [[nodiscard]] double area(double a) const { return std::ldexp(a, -2 * k_); }

 private:
  Positions& pos_;
  int k_ = 0;
};

}  // namespace delmesh::detail
