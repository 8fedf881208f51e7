// The power-of-two scales of src/geometry/power_scale.h: the exponent brings
// the largest coordinate to [1/2, 1) exactly, at every scale of the double
// range, and is 0 where there is nothing to scale.

#include "geometry/power_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace delmesh::detail {
namespace {

TEST(PowerScale, PointsExponentBringsTheLargestCoordinateToAHalfToOne) {
  for (const double s : {std::numeric_limits<double>::denorm_min(), 1e-310, 1e-300, 1e-20, 0.75,
                         1.0, 3.0, 1e20, 1e300, std::numeric_limits<double>::max()}) {
    SCOPED_TRACE(s);
    const std::vector<Vec3> points{{0.5 * s, -s, 0}, {0, 0.25 * s, -0.125 * s}, {0, 0, 0}};
    const int e = points_exponent(points);
    const double largest = std::ldexp(s, -e);
    EXPECT_GE(largest, 0.5);
    EXPECT_LT(largest, 1.0);
    EXPECT_EQ(std::ldexp(largest, e), s);  // exact
    EXPECT_EQ(scaled(points[0], -e).y(), -largest);
    // An index list picks the points: the others do not count.
    const std::vector<Vec3> more{{1e100 * s, 0, 0}, points[0], points[1]};
    const std::vector<std::uint32_t> picked{1, 2};
    EXPECT_EQ(points_exponent(more, picked), e);
    const int k = positions_scale({points, points});
    EXPECT_TRUE(k == 0 ? e >= -64 && e <= 64 : k == -e);
  }
  const std::vector<Vec3> none, zero{{0, 0, 0}}, inf{{1, std::numeric_limits<double>::infinity(), 0}};
  EXPECT_EQ(points_exponent(none), 0);
  EXPECT_EQ(points_exponent(zero), 0);
  EXPECT_EQ(points_exponent(inf), 0);
  EXPECT_EQ(positions_scale({zero, inf}), 0);
}

}  // namespace
}  // namespace delmesh::detail
