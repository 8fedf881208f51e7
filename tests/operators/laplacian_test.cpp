// Properties of cotan_laplacian() and lumped_mass(): symmetry and zero row
// sums, non-negative weights exactly on Delaunay meshes, the intrinsic
// Laplacian of a Delaunay mesh equals the extrinsic one, the mass sums to the
// area, and linear precision on flat meshes; from positions: caps, thin
// strips and coordinates near the ends of the double range.

#include "delmesh/operators/laplacian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <numbers>
#include <random>
#include <optional>
#include <string>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/generate/generate.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/intrinsic/proper.h"
#include "support/fixtures.h"

namespace delmesh {
namespace {

using test::build;
using test::MeshWithPositions;
using Sparse = Eigen::SparseMatrix<double>;

struct Case {
  std::string name;
  MeshWithPositions m;
};

// Every generated family for a few seeds, as generated (mostly not Delaunay).
const std::vector<Case>& generated_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> out;
    for (const Family family : all_families()) {
      for (const std::uint64_t seed : {1u, 2u, 3u}) {
        out.push_back({std::string(to_string(family)) + " seed " + std::to_string(seed),
                       build(generate(family, {.seed = seed}))});
      }
    }
    return out;
  }();
  return cases;
}

// The same meshes after make_delaunay (default BoundaryMode::split).
const std::vector<Case>& delaunay_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> out = generated_cases();
    for (Case& c : out) {
      const MakeDelaunayReport r = make_delaunay(c.m.mesh, c.m.positions);
      EXPECT_TRUE(r.converged()) << c.name;
    }
    return out;
  }();
  return cases;
}

void expect_symmetric_zero_rows(const Sparse& L, const std::string& name) {
  EXPECT_TRUE(summarize(L).symmetric) << name;
  const Eigen::VectorXd row_sums = L * Eigen::VectorXd::Ones(L.cols());
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    const double diag = L.coeff(i, i);
    EXPECT_GE(diag, 0.0) << name << " vertex " << i;
    ASSERT_LE(std::abs(row_sums[i]), 1e-12 * std::max(diag, 1e-300)) << name << " row " << i;
  }
}

TEST(cotan_laplacian, SymmetricWithZeroRowSums) {
  for (const auto& cases : {&generated_cases(), &delaunay_cases()}) {
    for (const Case& c : *cases) {
      const Sparse L = cotan_laplacian(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions));
      ASSERT_EQ(L.rows(), static_cast<Eigen::Index>(c.m.mesh.num_vertices()));
      expect_symmetric_zero_rows(L, c.name);
    }
  }
}

TEST(cotan_laplacian, NoNegativeWeightOnDelaunayMeshes) {
  for (const Case& c : delaunay_cases()) {
    const LaplacianSummary s =
        summarize(cotan_laplacian(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions)));
    EXPECT_EQ(s.negative_weights, 0u) << c.name << " min weight " << s.min_weight;
    EXPECT_GE(s.min_weight, 0.0) << c.name;
  }
}

// Quads of four rounded points of one circle (a few ulps from co-circular),
// flat or folded, and boundary right angles (Thales): with the exact sign, a
// weight is negative exactly on the edges the predicate calls not Delaunay,
// so negative_weights is 0 exactly when check says Delaunay.
TEST(cotan_laplacian, ExactSignOnNearTies) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi / 2);
  std::size_t rounded_wrong = 0, delaunay = 0, not_delaunay = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // One point in each quarter, so that [0, 1] is a diagonal of a convex quad.
    std::array<Vec3, 4> p;
    for (int k = 0; k < 4; ++k) {
      const double t = angle(rng) + k * std::numbers::pi / 2;
      p[k] = Vec3(std::cos(t), std::sin(t), 0.0);
    }
    if (trial % 2) p[3].z() = 1e-9 * (trial % 4 - 2);  // folded a hair
    const IndexedMesh in{{p[0], p[2], p[1], p[3]}, {{0, 2, 1}, {1, 3, 0}}};
    const MeshWithPositions m = build(in);
    const EdgeData<double> len = edge_lengths(m.mesh, m.positions);
    const Sparse L = cotan_laplacian(m.mesh, len, [&](Edge e) -> std::optional<Sign> {
      return delaunay_edge_sign(m.mesh, m.positions, e);
    });
    const LaplacianSummary s = summarize(L);
    const CheckReport c = check_delaunay(m.mesh, m.positions, BoundaryMode::keep);
    ASSERT_EQ(s.negative_weights, c.nld_interior_edges + c.obtuse_boundary_edges) << trial;
    (c.nld_interior_edges == 0 ? delaunay : not_delaunay) += 1;
    expect_symmetric_zero_rows(L, "near tie");
    rounded_wrong +=
        summarize(cotan_laplacian(m.mesh, len)).negative_weights != s.negative_weights;
  }
  // Both verdicts occur, and the rounded weights alone get some wrong.
  EXPECT_GT(delaunay, 100u);
  EXPECT_GT(not_delaunay, 100u);
  EXPECT_GT(rounded_wrong, 0u) << "no near tie the rounding gets wrong: the test is vacuous";
}

TEST(cotan_laplacian, NegativeWeightsOnNonDelaunayInput) {
  // diamond(0.5): the diagonal [0, 1] is NLD; each opposite angle has
  // cot = (h^2 - 1) / (2h) = -0.75, so w_01 = -0.75.
  const MeshWithPositions d = build(test::diamond(0.5));
  const Sparse L = cotan_laplacian(d.mesh, edge_lengths(d.mesh, d.positions));
  const LaplacianSummary s = summarize(L);
  EXPECT_EQ(s.rows, 4u);
  EXPECT_EQ(s.negative_weights, 1u);
  EXPECT_NEAR(s.min_weight, -0.75, 1e-14);
  EXPECT_NEAR(L.coeff(0, 1), 0.75, 1e-14);
  EXPECT_TRUE(s.symmetric);
  // Generated families with NLD edges have negative weights too.
  std::size_t with_negative = 0;
  for (const Case& c : generated_cases()) {
    with_negative += summarize(cotan_laplacian(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions)))
                         .negative_weights > 0;
  }
  EXPECT_GT(with_negative, generated_cases().size() / 2);
}

TEST(cotan_laplacian, IntrinsicEqualsExtrinsicOnDelaunayMeshes) {
  for (const Case& c : delaunay_cases()) {
    const IntrinsicReport r = intrinsic_delaunay(c.m.mesh, c.m.positions);
    ASSERT_TRUE(r.converged()) << c.name;
    EXPECT_EQ(r.flips, 0u) << c.name;
    const Sparse ext = cotan_laplacian(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions));
    const Sparse in = cotan_laplacian(r.triangulation.mesh, r.triangulation.lengths);
    ASSERT_EQ(ext.nonZeros(), in.nonZeros()) << c.name;
    const Sparse diff = ext - in;
    const double scale = std::max(ext.coeffs().cwiseAbs().maxCoeff(), 1e-300);
    const double worst = diff.nonZeros() == 0 ? 0.0 : diff.coeffs().cwiseAbs().maxCoeff();
    EXPECT_LE(worst, 1e-12 * scale) << c.name;
  }
}

TEST(cotan_laplacian, IntrinsicDeltaComplex) {
  // The knot's intrinsic Delaunay triangulation has multi-edges and triangles
  // with a repeated vertex: the per-halfedge accumulation must stay symmetric
  // with zero row sums, non-negative weights, and the mass must keep the area.
  for (const std::uint64_t seed : {1u, 2u}) {
    const MeshWithPositions m = build(generate(Family::torus_knot, {.seed = seed}));
    const IntrinsicReport r = intrinsic_delaunay(m.mesh, m.positions);
    ASSERT_TRUE(r.converged());
    ASSERT_FALSE(check_proper(r.triangulation).is_proper()) << "expected a Delta-complex";
    const Sparse L = cotan_laplacian(r.triangulation.mesh, r.triangulation.lengths);
    expect_symmetric_zero_rows(L, "knot idt");
    // Oracle: the Dirichlet energy x^T L x equals the sum over edges (not
    // vertex pairs) of w_e (x_i - x_j)^2, w_e from angles by acos.
    const HalfedgeMesh& t = r.triangulation.mesh;
    const EdgeData<double>& len = r.triangulation.lengths;
    Eigen::VectorXd x(L.rows());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = std::sin(0.7 * double(i)) + 0.01 * double(i);
    double energy = 0.0, magnitude = 0.0;
    for (std::uint32_t hi = 0; hi < t.num_halfedges(); ++hi) {
      const Halfedge h(hi);
      if (t.is_boundary(h)) continue;
      const double c = len[HalfedgeMesh::edge(h)], a = len[HalfedgeMesh::edge(t.next(h))],
                   b = len[HalfedgeMesh::edge(t.next(t.next(h)))];
      const double angle = std::acos(std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0));
      const double w = 0.5 / std::tan(angle);
      const double d = x[t.tail(h).idx()] - x[t.tip(h).idx()];
      energy += w * d * d;
      magnitude += std::abs(w) * d * d;
    }
    EXPECT_NEAR(x.dot(L * x), energy, 1e-9 * magnitude);
    EXPECT_EQ(summarize(L).negative_weights, 0u);
    const Eigen::VectorXd M = lumped_mass(r.triangulation.mesh, r.triangulation.lengths);
    const double area = intrinsic_surface_area(r.triangulation);
    EXPECT_NEAR(M.sum(), area, 1e-12 * area);
    EXPECT_GT(M.minCoeff(), 0.0);
  }
}

TEST(lumped_mass, PositiveAndSumsToArea) {
  for (const auto& cases : {&generated_cases(), &delaunay_cases()}) {
    for (const Case& c : *cases) {
      const Eigen::VectorXd M = lumped_mass(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions));
      ASSERT_EQ(M.size(), static_cast<Eigen::Index>(c.m.mesh.num_vertices()));
      EXPECT_GT(M.minCoeff(), 0.0) << c.name;
      const double area = surface_area(c.m.mesh, c.m.positions);
      EXPECT_NEAR(M.sum(), area, 1e-12 * area) << c.name;
    }
  }
}

TEST(lumped_mass, VoronoiAndObtuseRules) {
  // Equilateral triangle: the Voronoi regions are a third each.
  const MeshWithPositions eq =
      build({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0)}, {{0, 1, 2}}});
  const Eigen::VectorXd m_eq = lumped_mass(eq.mesh, edge_lengths(eq.mesh, eq.positions));
  const double a_eq = std::sqrt(3.0) / 4;
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(m_eq[i], a_eq / 3, 1e-15);
  // Right triangle (0,0), (2,0), (0,2): non-obtuse; the right-angle corner
  // gets the square [0,1]^2, the others 1/2 each.
  const MeshWithPositions rt = build({{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)}, {{0, 1, 2}}});
  const Eigen::VectorXd m_rt = lumped_mass(rt.mesh, edge_lengths(rt.mesh, rt.positions));
  EXPECT_NEAR(m_rt[0], 1.0, 1e-14);
  EXPECT_NEAR(m_rt[1], 0.5, 1e-14);
  EXPECT_NEAR(m_rt[2], 0.5, 1e-14);
  // Obtuse at vertex 2: area/2 there, area/4 at the others.
  const MeshWithPositions ob = build(test::obtuse_triangle());
  const Eigen::VectorXd m_ob = lumped_mass(ob.mesh, edge_lengths(ob.mesh, ob.positions));
  const double a_ob = 1.0;  // base 4, height 0.5
  EXPECT_NEAR(m_ob[0], a_ob / 4, 1e-14);
  EXPECT_NEAR(m_ob[1], a_ob / 4, 1e-14);
  EXPECT_NEAR(m_ob[2], a_ob / 2, 1e-14);
}

// An n x n grid of the unit square, quads split along alternating diagonals.
IndexedMesh unit_grid(int n) {
  IndexedMesh g;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      g.positions.emplace_back(double(x) / (n - 1), double(y) / (n - 1), 0.0);
  auto id = [n](int x, int y) { return static_cast<std::uint32_t>(y * n + x); };
  for (int y = 0; y + 1 < n; ++y) {
    for (int x = 0; x + 1 < n; ++x) {
      const std::uint32_t a = id(x, y), b = id(x + 1, y), c = id(x + 1, y + 1), d = id(x, y + 1);
      if ((x + y) % 2 == 0) {
        g.triangles.push_back({a, b, c});
        g.triangles.push_back({a, c, d});
      } else {
        g.triangles.push_back({a, b, d});
        g.triangles.push_back({b, c, d});
      }
    }
  }
  return g;
}

// L f = 0 at interior vertices for f linear on a flat mesh (any triangulation).
void expect_linear_precision(const MeshWithPositions& m, double tolerance, const char* name) {
  const Sparse L = cotan_laplacian(m.mesh, edge_lengths(m.mesh, m.positions));
  const auto n = static_cast<Eigen::Index>(m.mesh.num_vertices());
  Eigen::VectorXd f(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3& p = m.positions[Vertex(static_cast<std::uint32_t>(i))];
    f[i] = 2.0 * p.x() - 3.0 * p.y() + 0.5;
  }
  const Eigen::VectorXd lf = L * f;
  std::size_t interior = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (m.mesh.is_boundary(Vertex(static_cast<std::uint32_t>(i)))) continue;
    ++interior;
    double scale = 0.0;  // sum |L_ij f_j|: what cancels
    for (Sparse::InnerIterator it(L, i); it; ++it) scale += std::abs(it.value() * f[it.row()]);
    EXPECT_LE(std::abs(lf[i]), tolerance * scale) << name << " vertex " << i;
  }
  EXPECT_GT(interior, 0u) << name;
}

TEST(cotan_laplacian, LinearPrecisionOnFlatMeshes) {
  expect_linear_precision(build(unit_grid(9)), 1e-12, "unit grid");
  // Any flat triangulation, even a non-Delaunay one with slivers.
  expect_linear_precision(build(generate(Family::planar_random, {.seed = 4})), 1e-9,
                          "planar random");
}

TEST(summarize, CountsAndSymmetry) {
  Sparse a(3, 3);
  std::vector<Eigen::Triplet<double>> t = {
      {0, 1, 2.0}, {1, 0, 2.0}, {1, 2, -1.0}, {2, 1, -1.0}, {0, 0, 1.0}};
  a.setFromTriplets(t.begin(), t.end());
  LaplacianSummary s = summarize(a);
  EXPECT_EQ(s.rows, 3u);
  EXPECT_EQ(s.nonzeros, 5u);
  EXPECT_EQ(s.negative_weights, 1u);
  EXPECT_EQ(s.min_weight, -2.0);
  EXPECT_TRUE(s.symmetric);
  a.coeffRef(2, 1) = -1.5;
  EXPECT_FALSE(summarize(a).symmetric);
  EXPECT_EQ(summarize(Sparse(2, 2)).min_weight, 0.0);
  EXPECT_FALSE(summarize(Sparse(2, 3)).symmetric);
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// Lengths near 2^±600 square out of the double range; the operators scale
// each face by a power of two, so the cotangents are the unscaled ones and the
// masses the unscaled ones times 2^(2k), bit for bit.
TEST(cotan_laplacian, ScaledLengthsGiveTheSameWeights) {
  for (const Case& c : generated_cases()) {
    const EdgeData<double> len = edge_lengths(c.m.mesh, c.m.positions);
    const Sparse L0 = cotan_laplacian(c.m.mesh, len);
    const Eigen::VectorXd M0 = lumped_mass(c.m.mesh, len);
    for (const int k : {-600, -300, 300, 600}) {
      EdgeData<double> scaled = len;
      for (double& l : scaled.raw()) l = std::ldexp(l, k);
      const Sparse L = cotan_laplacian(c.m.mesh, scaled);
      ASSERT_EQ(L.nonZeros(), L0.nonZeros()) << c.name << " 2^" << k;
      EXPECT_EQ(Eigen::MatrixXd(L - L0).cwiseAbs().maxCoeff(), 0.0) << c.name << " 2^" << k;
      if (std::abs(k) <= 300) {
        const Eigen::VectorXd M = lumped_mass(c.m.mesh, scaled);
        std::size_t differ = 0;
        for (Eigen::Index i = 0; i < M.size(); ++i) differ += M[i] != std::ldexp(M0[i], 2 * k);
        EXPECT_EQ(differ, 0u) << c.name << " 2^" << k;
      }
    }
  }
}

}  // namespace
}  // namespace delmesh

namespace delmesh {
namespace {

// The extrinsic overloads, from positions (what `delmesh laplacian` writes).

// Two caps of height h on the unit side [0, 1] (the review's caps.obj): the
// side [0, 1] is NLD (check), its opposite angles are nearly straight.
MeshWithPositions caps(double h) {
  return build(
      {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, h, 0), Vec3(0.5, -h, 0)}, {{0, 1, 2}, {1, 0, 3}}});
}

std::size_t check_count(const MeshWithPositions& m) {
  const CheckReport c = check_delaunay(m.mesh, m.positions, BoundaryMode::keep);
  return c.nld_interior_edges + c.obtuse_boundary_edges;
}

// Caps 1e-8 high came out 5 % off from lengths, and at 3e-9 or lower the
// faces vanished (area 0 from the rounded lengths): no entry, no mass.
TEST(cotan_laplacian_positions, FlatCapsKeepTheirWeights) {
  for (const double h : {1e-3, 1e-8, 3e-9, 1e-9, 1e-15, 1e-100}) {
    const MeshWithPositions m = caps(h);
    const Sparse L = cotan_laplacian(m.mesh, m.positions);
    const LaplacianSummary s = summarize(L);
    EXPECT_EQ(s.nonzeros, 14u) << h;
    EXPECT_EQ(s.negative_weights, 1u) << h;
    EXPECT_EQ(s.negative_weights, check_count(m)) << h;
    expect_symmetric_zero_rows(L, "caps");
    // w_01 = 2 * cot / 2, cot = (h^2 - 1/4) / h at each apex; the boundary
    // sides [0, 2] etc. have w = cot(at the far end) / 2 = 1 / (4h).
    const double w01 = (h * h - 0.25) / h;
    EXPECT_NEAR(-L.coeff(0, 1), w01, 1e-15 * std::abs(w01)) << h;
    EXPECT_NEAR(-L.coeff(0, 2), 0.25 / h, 1e-15 * 0.25 / h) << h;
    const Eigen::VectorXd M = lumped_mass(m.mesh, m.positions);
    EXPECT_NEAR(M.sum(), h, 1e-15 * h) << h;
    // Obtuse at the apexes: area/2 there, area/4 at 0 and 1.
    EXPECT_NEAR(M[2], h / 4, 1e-15 * h) << h;
    EXPECT_NEAR(M[0], h / 4, 1e-15 * h) << h;
  }
}

// A Delaunay strip 1e-8 wide: its cot weights h/2 along the long sides came
// out -0 from lengths (a^2 + b^2 - c^2 cancels to 0) and its mass half the
// area (the obtuse test on squared lengths).
TEST(cotan_laplacian_positions, ThinStripIsExact) {
  const double h = 1e-8;
  const int n = 5;
  IndexedMesh in;
  for (int i = 0; i < n; ++i) in.positions.emplace_back(i, 0, 0);
  for (int i = 0; i < n; ++i) in.positions.emplace_back(i, h, 0);
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    in.triangles.push_back({i, i + 1, n + i + 1});
    in.triangles.push_back({i, n + i + 1, n + i});
  }
  const MeshWithPositions m = build(in);
  ASSERT_EQ(check_count(m), 0u);
  const Sparse L = cotan_laplacian(m.mesh, m.positions);
  const LaplacianSummary s = summarize(L);
  EXPECT_EQ(s.negative_weights, 0u);
  expect_symmetric_zero_rows(L, "strip");
  for (int i = 0; i + 1 < n; ++i) {
    EXPECT_NEAR(-L.coeff(i, i + 1), h / 2, 1e-15 * h) << i;  // cot = h
    EXPECT_NEAR(-L.coeff(n + i, n + i + 1), h / 2, 1e-15 * h) << i;
    EXPECT_EQ(L.coeff(i, n + i + 1), 0.0) << i;  // the diagonals: right angles
  }
  const Eigen::VectorXd M = lumped_mass(m.mesh, m.positions);
  EXPECT_NEAR(M.sum(), (n - 1) * h, 1e-15 * h);
  EXPECT_GT(M.minCoeff(), 0.0);
  // The lengths overload loses it (as documented): a contrast, so the test
  // is not vacuous.
  const EdgeData<double> len = edge_lengths(m.mesh, m.positions);
  EXPECT_NE(cotan_laplacian(m.mesh, len).coeff(0, 1), L.coeff(0, 1));
}

// Coordinates near the ends of the double range: the per-face power-of-two
// scaling gives the unscaled cotangents bit for bit, and masses times 2^(2k)
// where they are doubles; beyond that the mass is refused.
TEST(cotan_laplacian_positions, ScaledPositionsGiveTheSameWeights) {
  // One seed per family: the exact signs are slow at 2^900.
  for (std::size_t ci = 0; ci < generated_cases().size(); ci += 3) {
    const Case& c = generated_cases()[ci];
    const Sparse L0 = cotan_laplacian(c.m.mesh, c.m.positions);
    const Eigen::VectorXd M0 = lumped_mass(c.m.mesh, c.m.positions);
    for (const int k : {-600, -300, 300, 600, 900}) {
      Positions p = c.m.positions;
      for (Vec3& x : p.raw())
        x = Vec3(std::ldexp(x.x(), k), std::ldexp(x.y(), k), std::ldexp(x.z(), k));
      const Sparse L = cotan_laplacian(c.m.mesh, p);
      ASSERT_EQ(L.nonZeros(), L0.nonZeros()) << c.name << " 2^" << k;
      const Sparse diff = L - L0;
      EXPECT_EQ(diff.nonZeros() == 0 ? 0.0 : diff.coeffs().cwiseAbs().maxCoeff(), 0.0)
          << c.name << " 2^" << k;
      if (std::abs(k) <= 300) {
        const Eigen::VectorXd M = lumped_mass(c.m.mesh, p);
        std::size_t differ = 0;
        for (Eigen::Index i = 0; i < M.size(); ++i) differ += M[i] != std::ldexp(M0[i], 2 * k);
        EXPECT_EQ(differ, 0u) << c.name << " 2^" << k;
      } else {
        EXPECT_THROW((void)lumped_mass(c.m.mesh, p), InputError) << c.name << " 2^" << k;
      }
    }
  }
}

// Sides beyond the double range (1.8e308): the lengths are inf, so the
// length-based Laplacian had no entry at all; from positions the NLD side is
// found, as check finds it.
TEST(cotan_laplacian_positions, SidesBeyondTheDoubleRange) {
  const MeshWithPositions m =
      build({{Vec3(-9e307, 0, 0), Vec3(9e307, 0, 0), Vec3(0, 2.7e307, 0), Vec3(0, -2.7e307, 0)},
             {{0, 1, 2}, {1, 0, 3}}});
  ASSERT_EQ(check_count(m), 1u);
  const Sparse L = cotan_laplacian(m.mesh, m.positions);
  const LaplacianSummary s = summarize(L);
  EXPECT_EQ(s.nonzeros, 14u);
  EXPECT_EQ(s.negative_weights, 1u);
  // The same mesh at 1e-300 of the size.
  const MeshWithPositions small = build(
      {{Vec3(-9, 0, 0), Vec3(9, 0, 0), Vec3(0, 2.7, 0), Vec3(0, -2.7, 0)}, {{0, 1, 2}, {1, 0, 3}}});
  const Sparse Ls = cotan_laplacian(small.mesh, small.positions);
  EXPECT_LE(Eigen::MatrixXd(L - Ls).cwiseAbs().maxCoeff(),
            1e-15 * Eigen::MatrixXd(Ls).cwiseAbs().maxCoeff());
  // Its area (about 5e615) is no double: refused, not written as inf.
  EXPECT_THROW((void)lumped_mass(m.mesh, m.positions), InputError);
}

// A tetrahedron at 1e155 (areas about 1e310) and at 1e-165 (about 1e-330):
// the masses were inf and 0; now refused. At 1e150 and 1e-150 they are right.
TEST(lumped_mass_positions, AreasOutsideTheDoubleRangeAreRefused) {
  auto tet = [](double s) {
    return build({{Vec3(0, 0, 0), Vec3(s, 0, 0), Vec3(0, s, 0), Vec3(0, 0, s)},
                  {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}});
  };
  for (const double s : {1e155, 1e-165}) {
    const MeshWithPositions m = tet(s);
    EXPECT_THROW((void)lumped_mass(m.mesh, m.positions), InputError) << s;
    EXPECT_EQ(summarize(cotan_laplacian(m.mesh, m.positions)).nonzeros, 16u) << s;
  }
  for (const double s : {1e150, 1e-150, 1.0}) {
    const MeshWithPositions m = tet(s);
    const Eigen::VectorXd M = lumped_mass(m.mesh, m.positions);
    const double area = (1.5 + std::sqrt(3.0) / 2) * s * s;
    EXPECT_NEAR(M.sum(), area, 1e-14 * area) << s;
    EXPECT_NEAR(surface_area(m.mesh, m.positions), area, 1e-14 * area) << s;
  }
}

// A face of zero area (corners on one line, decided exactly) is refused,
// naming the face, as every command refuses it (validate_input).
TEST(cotan_laplacian_positions, ZeroAreaFaceIsRefused) {
  const MeshWithPositions m = build(
      {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(2, 0, 0)}, {{0, 1, 2}, {1, 0, 3}}});
  for (const bool mass : {false, true}) {
    try {
      if (mass)
        (void)lumped_mass(m.mesh, m.positions);
      else
        (void)cotan_laplacian(m.mesh, m.positions);
      ADD_FAILURE() << "no throw";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("face 1 "), std::string::npos) << e.what();
    }
  }
}

// On ordinary meshes the positions and the lengths give the same operators
// up to rounding, and the negative weights are check's count.
TEST(cotan_laplacian_positions, AgreesWithLengthsOnDelaunayMeshes) {
  for (const Case& c : delaunay_cases()) {
    const Sparse Lp = cotan_laplacian(c.m.mesh, c.m.positions);
    const Sparse Ll = cotan_laplacian(c.m.mesh, edge_lengths(c.m.mesh, c.m.positions));
    EXPECT_EQ(summarize(Lp).negative_weights, check_count(c.m)) << c.name;
    ASSERT_EQ(Lp.nonZeros(), Ll.nonZeros()) << c.name;
    const Sparse diff = Lp - Ll;
    EXPECT_LE(diff.coeffs().cwiseAbs().maxCoeff(), 1e-9 * Ll.coeffs().cwiseAbs().maxCoeff())
        << c.name;
    const Eigen::VectorXd Mp = lumped_mass(c.m.mesh, c.m.positions);
    const double area = surface_area(c.m.mesh, c.m.positions);
    EXPECT_NEAR(Mp.sum(), area, 1e-12 * area) << c.name;
  }
  for (const Case& c : generated_cases())
    EXPECT_EQ(summarize(cotan_laplacian(c.m.mesh, c.m.positions)).negative_weights,
              check_count(c.m))
        << c.name;
}

}  // namespace
}  // namespace delmesh
