#include "delmesh/stats/point_distance.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "delmesh/core/errors.h"

namespace delmesh {
namespace {

// The unit square in the plane z = 0, as two triangles.
const std::vector<Vec3> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<Triangle> kSquareFaces = {{0, 1, 2}, {0, 2, 3}};

TEST(DistancesToSurface, MatchesTheClosedFormForTheUnitSquare) {
  // Above the inside: the height; beside it: the distance to the nearest
  // side or corner, worked out by hand.
  const std::vector<Vec3> points = {{0.5, 0.5, 0.25}, {0.2, 0.9, -2.0}, {2.0, 0.5, 0.0},
                                    {2.0, 2.0, 1.0}, {0.3, 0.3, 0.0}};
  const std::vector<double> d = distances_to_surface(points, kSquare, kSquareFaces);
  ASSERT_EQ(d.size(), points.size());
  EXPECT_NEAR(d[0], 0.25, 1e-15);
  EXPECT_NEAR(d[1], 2.0, 1e-15);
  EXPECT_NEAR(d[2], 1.0, 1e-15);
  EXPECT_NEAR(d[3], std::sqrt(3.0), 1e-15);
  EXPECT_EQ(d[4], 0.0);
}

TEST(DistancesToSurface, SkipsCollinearTrianglesAndRefusesOnlyThose) {
  std::vector<Vec3> pos = kSquare;
  pos.push_back({2, 0, 0});
  std::vector<Triangle> tri = kSquareFaces;
  tri.push_back({0, 1, 4});  // collinear: the segment [0, 2] on the x axis
  const std::vector<Vec3> far_along = {{2.0, 0.0, 0.0}};
  // Measured to the square (its corner (1, 0, 0)), not to the skipped segment.
  EXPECT_NEAR(distances_to_surface(far_along, pos, tri)[0], 1.0, 1e-15);
  EXPECT_THROW((void)distances_to_surface(far_along, pos, std::vector<Triangle>{{0, 1, 4}}),
               InputError);
  EXPECT_THROW((void)distances_to_surface(far_along, pos, std::vector<Triangle>{{0, 1, 9}}),
               InputError);
  EXPECT_TRUE(distances_to_surface({}, pos, std::vector<Triangle>{}).empty());
}

}  // namespace
}  // namespace delmesh
