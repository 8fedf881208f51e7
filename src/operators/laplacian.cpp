#include "delmesh/operators/laplacian.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "delmesh/core/assert.h"
#include "delmesh/core/errors.h"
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

// v times 2^k, exact unless a coordinate becomes subnormal; one
// multiplication per coordinate where 2^k is a double.
Vec3 times_power_of_two(const Vec3& v, int k) {
  if (k >= -1022 && k <= 1023) return v * std::ldexp(1.0, k);
  return detail::scaled(v, k);
}

double max_abs(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), c.cwiseAbs().maxCoeff()});
}

// One face of an extrinsic mesh from its positions: e[k] the vector of
// halfedge h[k] (tail to tip), in units of 2^scale. The corners are first
// brought to [1/2, 1) (so that no difference overflows), then the sides (so
// that no product under- or overflows), both by powers of two; cot[k] is the
// cotangent of the angle opposite side k, dot / |cross|, which does not
// depend on the unit, and cross_norm = |cross| is twice the area.
struct FaceVectors {
  std::array<Halfedge, 3> h;
  std::array<Vec3, 3> e;
  std::array<double, 3> cot{};
  double cross_norm = 0.0;
  int scale = 0;
};

FaceVectors face_vectors(const HalfedgeMesh& mesh, const Positions& pos, Face f) {
  FaceVectors c;
  c.h[0] = mesh.halfedge(f);
  c.h[1] = mesh.next(c.h[0]);
  c.h[2] = mesh.next(c.h[1]);
  std::array<Vec3, 3> p;
  for (int k = 0; k < 3; ++k) p[k] = pos[mesh.tail(c.h[k])];
  const int s1 = detail::scale_exponent({max_abs(p[0], p[1], p[2])});
  for (Vec3& q : p) q = times_power_of_two(q, -s1);
  for (int k = 0; k < 3; ++k) c.e[k] = p[(k + 1) % 3] - p[k];
  const int s2 = detail::scale_exponent({max_abs(c.e[0], c.e[1], c.e[2])});
  for (Vec3& v : c.e) v = times_power_of_two(v, -s2);
  c.scale = s1 + s2;
  // The area from the two shortest sides (the corner opposite the longest),
  // whose rounding errors are the smallest: accurate on needles.
  int longest = 0;
  for (int k = 1; k < 3; ++k)
    if (c.e[k].squaredNorm() > c.e[longest].squaredNorm()) longest = k;
  c.cross_norm = detail::robust_norm(c.e[(longest + 1) % 3].cross(c.e[(longest + 2) % 3]));
  if (!(c.cross_norm > 0.0)) {
    validate_face(mesh, pos, f);  // throws if the corners are on one line (exactly)
    throw InputError(fmt::format(
        "face {} (counting from 0) is too flat for its area to be a double: its corners are "
        "off one line by less than the rounding of their coordinates",
        f.idx()));
  }
  // The angle opposite side k is at tail(h[k+2]), between e[k+2] (towards
  // tail(h[k])) and -e[k+1] (towards tip(h[k])).
  for (int k = 0; k < 3; ++k) c.cot[k] = -c.e[(k + 1) % 3].dot(c.e[(k + 2) % 3]) / c.cross_norm;
  return c;
}

// The matrix from per-edge weights: an entry for every edge with a face, the
// rounded weight's sign corrected by `exact_sign` where it disagrees.
Eigen::SparseMatrix<double> assemble(const HalfedgeMesh& mesh, const std::vector<double>& weight,
                                     const std::vector<char>& has_face,
                                     const std::function<std::optional<Sign>(Edge)>& exact_sign) {
  const auto n = static_cast<Eigen::Index>(mesh.num_vertices());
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
    triplets.emplace_back(i, j, 0.0 - w);  // +0, not -0, at a tie
    triplets.emplace_back(j, i, 0.0 - w);
    triplets.emplace_back(i, i, w);
    triplets.emplace_back(j, j, w);
  }
  Eigen::SparseMatrix<double> laplacian(n, n);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  laplacian.makeCompressed();
  return laplacian;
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
  return assemble(mesh, weight, has_face, exact_sign);
}

Eigen::SparseMatrix<double> cotan_laplacian(const HalfedgeMesh& mesh, const Positions& positions) {
  validate_position_count(mesh, positions);
  std::vector<double> weight(mesh.num_edges(), 0.0);
  std::vector<char> has_face(mesh.num_edges(), 0);
  for (std::uint32_t fi = 0; fi < mesh.num_faces(); ++fi) {
    const FaceVectors c = face_vectors(mesh, positions, Face(fi));
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = HalfedgeMesh::edge(c.h[k]).idx();
      weight[e] += 0.5 * c.cot[k];
      has_face[e] = 1;
    }
  }
  Eigen::SparseMatrix<double> laplacian = assemble(
      mesh, weight, has_face,
      [&](Edge e) -> std::optional<Sign> { return delaunay_edge_sign(mesh, positions, e); });
  // A weight is a sum of cotangents, which do not depend on the unit: only a
  // face flat to within a few ulps (|cot| near 1e308) can overflow one.
  for (Eigen::Index outer = 0; outer < laplacian.outerSize(); ++outer) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, outer); it; ++it) {
      if (std::isfinite(it.value())) continue;
      throw InputError(fmt::format(
          "the cotan Laplacian entry ({}, {}) (vertices counting from 0) is beyond the double "
          "range: a face at that vertex is too flat for its cotangents to be doubles",
          it.row(), it.col()));
    }
  }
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

Eigen::VectorXd lumped_mass(const HalfedgeMesh& mesh, const Positions& positions) {
  validate_position_count(mesh, positions);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mesh.num_vertices()));
  for (std::uint32_t fi = 0; fi < mesh.num_faces(); ++fi) {
    const FaceVectors c = face_vectors(mesh, positions, Face(fi));
    // Shares in the face's unit 2^scale; back in the input's units (inf or 0
    // when they are not doubles: refused below).
    auto add = [&](Vertex v, double a) {
      mass[static_cast<Eigen::Index>(v.idx())] += std::ldexp(a, 2 * c.scale);
    };
    const double area = 0.5 * c.cross_norm;
    int obtuse = -1;  // side opposite an obtuse angle: its cotangent is < 0
    for (int k = 0; k < 3; ++k) {
      if (c.cot[k] < 0.0) obtuse = k;
    }
    if (obtuse >= 0) {
      // The vertex opposite side k is the tip of the next halfedge.
      for (int k = 0; k < 3; ++k) {
        const Vertex v = mesh.tip(c.h[(k + 1) % 3]);
        add(v, k == obtuse ? 0.5 * area : 0.25 * area);
      }
    } else {
      // Each side's |e|^2 cot / 8 goes to both of its ends.
      for (int k = 0; k < 3; ++k) {
        const double share = c.e[k].squaredNorm() * c.cot[k] / 8.0;
        add(mesh.tail(c.h[k]), share);
        add(mesh.tip(c.h[k]), share);
      }
    }
  }
  // Every vertex with a face has a positive mixed area; 0 or inf here is an
  // area outside the double range (below about 5e-324 or above 1.8e308).
  for (std::uint32_t vi = 0; vi < mesh.num_vertices(); ++vi) {
    const double m = mass[static_cast<Eigen::Index>(vi)];
    if (mesh.is_isolated(Vertex(vi)) || (m > 0.0 && std::isfinite(m))) continue;
    throw InputError(fmt::format(
        "the lumped mass (mixed Voronoi area) of vertex {} (counting from 0) is {}: beyond "
        "the double range",
        vi, m > 0.0 ? "above 1.8e308" : "below 5e-324"));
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
        const double w = 0.0 - it.value();  // +0 for a stored 0 or -0
        if (w < 0.0) ++s.negative_weights;
        min_weight = std::min(min_weight, w);
      }
    }
  }
  s.min_weight = std::isinf(min_weight) && min_weight > 0 ? 0.0 : min_weight;
  return s;
}

}  // namespace delmesh
