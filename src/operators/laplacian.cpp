#include "delmesh/operators/laplacian.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "delmesh/core/assert.h"
#include "geometry/power_scale.h"

namespace delmesh {

namespace {

// One face seen from halfedge h: the three sides, side k being the edge of
// halfedge k (h, next(h), next(next(h))), and the vertex opposite each side.
// Sides, squares and area are in units of 2^scale, chosen so that the
// longest side is in [1/2, 1): exact, and the squares neither overflow nor
// underflow for lengths near 1e200 or 1e-200. Cotangents do not depend on the
// unit; an area in the input's units is std::ldexp(area, 2 * scale).
struct Corner3 {
  std::array<Halfedge, 3> h;
  std::array<double, 3> sq;  // squared side lengths
  double area = 0.0;
  int scale = 0;
};

Corner3 face_sides(const HalfedgeMesh& mesh, const EdgeData<double>& lengths, Face f) {
  Corner3 c;
  c.h[0] = mesh.halfedge(f);
  c.h[1] = mesh.next(c.h[0]);
  c.h[2] = mesh.next(c.h[1]);
  std::array<double, 3> l{};
  for (int k = 0; k < 3; ++k) l[k] = lengths[HalfedgeMesh::edge(c.h[k])];
  c.scale = detail::scale_exponent({l[0], l[1], l[2]});
  for (int k = 0; k < 3; ++k) {
    l[k] = std::ldexp(l[k], -c.scale);
    c.sq[k] = l[k] * l[k];
  }
  c.area = triangle_area_from_lengths(l[0], l[1], l[2]);
  return c;
}

// cot of the angle opposite side k: (a^2 + b^2 - c^2) / (4 area).
double cot_opposite(const Corner3& c, int k) {
  const double a2 = c.sq[(k + 1) % 3], b2 = c.sq[(k + 2) % 3];
  return (a2 + b2 - c.sq[k]) / (4.0 * c.area);
}

}  // namespace

double triangle_area_from_lengths(double a, double b, double c) {
  // Scaled (exactly) so that the product of four sums stays in range.
  const int e = detail::scale_exponent({a, b, c});
  a = std::ldexp(a, -e);
  b = std::ldexp(b, -e);
  c = std::ldexp(c, -e);
  // Kahan: sort a >= b >= c and keep the parentheses; accurate for needles.
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  if (!(p > 0.0)) return 0.0;
  return std::ldexp(0.25 * std::sqrt(p), 2 * e);
}

Eigen::SparseMatrix<double> cotan_laplacian(
    const HalfedgeMesh& mesh, const EdgeData<double>& lengths,
    const std::function<std::optional<Sign>(Edge)>& exact_sign) {
  DELMESH_ASSERT(lengths.size() == mesh.num_edges());
  const auto n = static_cast<Eigen::Index>(mesh.num_vertices());
  // Per edge (half the cot opposite each of its halfedges), so that its sign
  // can be set by the predicate; several edges between i and j still add up
  // in L_ij, and a loop (i == j) cancels out.
  std::vector<double> weight(mesh.num_edges(), 0.0);
  std::vector<char> has_face(mesh.num_edges(), 0);  // of positive area; else no entry
  for (std::uint32_t fi = 0; fi < mesh.num_faces(); ++fi) {
    const Corner3 c = face_sides(mesh, lengths, Face(fi));
    if (!(c.area > 0.0)) continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = HalfedgeMesh::edge(c.h[k]).idx();
      weight[e] += 0.5 * cot_opposite(c, k);
      has_face[e] = 1;
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(4 * mesh.num_edges());
  for (std::uint32_t ei = 0; ei < mesh.num_edges(); ++ei) {
    if (!has_face[ei]) continue;
    double w = weight[ei];
    if (const std::optional<Sign> s = exact_sign ? exact_sign(Edge(ei)) : std::nullopt) {
      if (*s != Sign::negative && w < 0.0) w = 0.0;
      if (*s == Sign::negative && !(w < 0.0)) w = -std::numeric_limits<double>::denorm_min();
    }
    const Halfedge h = HalfedgeMesh::halfedge(Edge(ei), 0);
    const auto i = static_cast<Eigen::Index>(mesh.tail(h).idx());
    const auto j = static_cast<Eigen::Index>(mesh.tip(h).idx());
    triplets.emplace_back(i, j, -w);
    triplets.emplace_back(j, i, -w);
    triplets.emplace_back(i, i, w);
    triplets.emplace_back(j, j, w);
  }
  Eigen::SparseMatrix<double> laplacian(n, n);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  laplacian.makeCompressed();
  return laplacian;
}

Eigen::VectorXd lumped_mass(const HalfedgeMesh& mesh, const EdgeData<double>& lengths) {
  DELMESH_ASSERT(lengths.size() == mesh.num_edges());
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mesh.num_vertices()));
  for (std::uint32_t fi = 0; fi < mesh.num_faces(); ++fi) {
    const Corner3 c = face_sides(mesh, lengths, Face(fi));
    if (!(c.area > 0.0)) continue;
    // Areas back in the input's units (inf or 0 only if they are not doubles).
    auto add = [&](Vertex v, double a) {
      mass[static_cast<Eigen::Index>(v.idx())] += std::ldexp(a, 2 * c.scale);
    };
    int obtuse = -1;  // side opposite an obtuse angle
    for (int k = 0; k < 3; ++k) {
      if (c.sq[(k + 1) % 3] + c.sq[(k + 2) % 3] < c.sq[k]) obtuse = k;
    }
    if (obtuse >= 0) {
      // The vertex opposite side k is the tip of the next halfedge.
      for (int k = 0; k < 3; ++k) {
        const Vertex v = mesh.tip(c.h[(k + 1) % 3]);
        add(v, k == obtuse ? 0.5 * c.area : 0.25 * c.area);
      }
    } else {
      // Each side's |e|^2 cot / 8 goes to both of its ends.
      for (int k = 0; k < 3; ++k) {
        const double share = c.sq[k] * cot_opposite(c, k) / 8.0;
        add(mesh.tail(c.h[k]), share);
        add(mesh.tip(c.h[k]), share);
      }
    }
  }
  return mass;
}

LaplacianSummary summarize(const Eigen::SparseMatrix<double>& laplacian) {
  LaplacianSummary s;
  s.rows = static_cast<std::size_t>(laplacian.rows());
  s.nonzeros = static_cast<std::size_t>(laplacian.nonZeros());
  s.symmetric = laplacian.rows() == laplacian.cols();
  double min_weight = std::numeric_limits<double>::infinity();
  for (Eigen::Index outer = 0; outer < laplacian.outerSize(); ++outer) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, outer); it; ++it) {
      if (s.symmetric && !(laplacian.coeff(it.col(), it.row()) == it.value())) s.symmetric = false;
      if (it.row() < it.col()) {
        const double w = -it.value();
        if (w < 0.0) ++s.negative_weights;
        min_weight = std::min(min_weight, w);
      }
    }
  }
  s.min_weight = std::isinf(min_weight) && min_weight > 0 ? 0.0 : min_weight;
  return s;
}

}  // namespace delmesh
