#pragma once
// Internal: the compensated (Kahan) sum of the area totals, shared by
// surface_area and the scans' face statistics.

#include <cmath>

namespace delmesh::detail {

struct CompensatedSum {
  double sum = 0.0, comp = 0.0;

  void add(double x) {
    if (!std::isfinite(x + sum)) {  // beyond the double range: +inf, not NaN
      sum += x;
      return;
    }
    const double y = x - comp;
    const double t = sum + y;
    comp = (t - sum) - y;
    sum = t;
  }
  /// Adds another sum (of other terms), its compensation included.
  void add(const CompensatedSum& o) {
    add(o.sum);
    add(-o.comp);
  }
};

}  // namespace delmesh::detail
