// from_triangles must refuse every face list that is not a manifold,
// consistently oriented triangle mesh, naming the element.

#include <gtest/gtest.h>

#include <array>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/validate.h"

namespace delmesh {
namespace {

std::string error_of(std::size_t nv, std::vector<Triangle> t) {
  try {
    (void)HalfedgeMesh::from_triangles(nv, t);
  } catch (const TopologyError& e) {
    return e.what();
  }
  return "";
}

const std::vector<Triangle> kTet = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};

TEST(FromTriangles, AcceptsTetrahedron) {
  const auto m = HalfedgeMesh::from_triangles(4, kTet);
  EXPECT_TRUE(validate(m).ok());
}

TEST(FromTriangles, RejectsNoFaces) { EXPECT_NE(error_of(3, {}).find("no faces"), std::string::npos); }

TEST(FromTriangles, RejectsIndexOutOfRange) {
  const auto msg = error_of(4, {{0, 1, 7}});
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 0"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsRepeatedVertex) {
  auto t = kTet;
  t.push_back({1, 2, 2});
  const auto msg = error_of(4, t);
  EXPECT_NE(msg.find("repeated"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 4"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsDuplicateFaceSameOrientation) {
  auto t = kTet;
  t.push_back(t[3]);
  const auto msg = error_of(4, t);
  EXPECT_NE(msg.find("duplicate face"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsDuplicateFaceOppositeOrientation) {
  const auto msg = error_of(3, {{0, 1, 2}, {0, 2, 1}});
  EXPECT_NE(msg.find("duplicate face"), std::string::npos) << msg;
}

// The same, after a valid component, and with the pair's faces named.
TEST(FromTriangles, RejectsDuplicateFaceOppositeOrientationNamingBoth) {
  auto t = kTet;
  t.push_back({5, 4, 6});
  t.push_back({4, 5, 6});
  const auto msg = error_of(7, t);
  EXPECT_NE(msg.find("duplicate face"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 4 (5, 4, 6)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 5 (4, 5, 6)"), std::string::npos) << msg;
}

// A bipyramid over an n-gon: apexes of valence n, so their rows of outgoing
// halfedges are long (sorted and binary-searched while building). With the
// apexes numbered last, every twin search of a rim-to-apex edge reads one.
std::vector<Triangle> bipyramid(std::uint32_t n, std::uint32_t top, std::uint32_t bottom,
                                std::uint32_t first_rim) {
  std::vector<Triangle> t;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t a = first_rim + i, b = first_rim + (i + 1) % n;
    t.push_back({top, a, b});
    t.push_back({bottom, b, a});
  }
  return t;
}

TEST(FromTriangles, AcceptsVerticesOfHighValence) {
  constexpr std::uint32_t n = 1000;
  for (const auto& [top, bottom, rim] : {std::array<std::uint32_t, 3>{n, n + 1, 0},
                                         std::array<std::uint32_t, 3>{0, 1, 2}}) {
    const auto m = HalfedgeMesh::from_triangles(n + 2, bipyramid(n, top, bottom, rim));
    EXPECT_TRUE(validate(m).ok()) << validate(m).to_string();
    EXPECT_EQ(m.num_edges(), 3 * n);
    EXPECT_EQ(m.valence(Vertex(top)), n);
    EXPECT_EQ(m.valence(Vertex(bottom)), n);
    EXPECT_EQ(m.valence(Vertex(rim)), 4u);
  }
}

TEST(FromTriangles, RejectsDuplicateFaceAtVertexOfHighValence) {
  constexpr std::uint32_t n = 1000;
  auto t = bipyramid(n, n, n + 1, 0);
  t.push_back({n, 1, 0});  // (n, 0, 1) reversed: 0 -> n is used twice
  const auto msg = error_of(n + 2, t);
  EXPECT_NE(msg.find("duplicate face"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 2000"), std::string::npos) << msg;
}

// The diagnosis searches sorted rows too: one face turned over in a
// bipyramid over a 1000-gon names the two faces and the edge.
TEST(FromTriangles, DiagnosesOrientationAtVertexOfHighValence) {
  constexpr std::uint32_t n = 1000;
  auto t = bipyramid(n, n, n + 1, 0);
  std::swap(t[2 * n - 2][1], t[2 * n - 2][2]);  // (n, n - 1, 0) -> (n, 0, n - 1)
  const auto msg = error_of(n + 2, t);
  EXPECT_NE(msg.find("not consistently oriented"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 1998 (1000, 0, 999)"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsEdgeWithThreeFaces) {
  const auto msg = error_of(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_NE(msg.find("non-manifold edge (0, 1)"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsBowtie) {
  const auto msg = error_of(5, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_NE(msg.find("non-manifold vertex 0"), std::string::npos) << msg;
}

TEST(FromTriangles, RejectsTwoConesSharingApex) {
  // Two closed tetrahedra sharing vertex 0.
  std::vector<Triangle> t = kTet;
  for (Triangle f : kTet) {
    for (auto& v : f)
      if (v != 0) v += 3;
    t.push_back(f);
  }
  const auto msg = error_of(7, t);
  EXPECT_NE(msg.find("non-manifold vertex 0"), std::string::npos) << msg;
}

TEST(FromTriangles, InconsistentOrientationIsOrientable) {
  auto t = kTet;
  std::swap(t[2][1], t[2][2]);
  const auto msg = error_of(4, t);
  EXPECT_NE(msg.find("not consistently oriented"), std::string::npos) << msg;
  EXPECT_NE(msg.find("re-orienting"), std::string::npos) << msg;
}

TEST(FromTriangles, MoebiusStripIsNonOrientable) {
  // A strip of n quads (2 triangles each) closed with a half twist.
  const int n = 6;
  std::vector<Triangle> t;
  auto top = [&](int i) { return static_cast<std::uint32_t>(2 * (i % n)); };
  auto bot = [&](int i) { return static_cast<std::uint32_t>(2 * (i % n) + 1); };
  for (int i = 0; i < n; ++i) {
    std::uint32_t a = top(i), b = bot(i), c = top(i + 1), d = bot(i + 1);
    if (i == n - 1) std::swap(c, d);  // the half twist
    t.push_back({a, b, d});
    t.push_back({a, d, c});
  }
  const auto msg = error_of(2 * n, t);
  EXPECT_NE(msg.find("non-orientable"), std::string::npos) << msg;
}

}  // namespace
}  // namespace delmesh
