#include "generate/builder.h"

#include <cstddef>

#include "delmesh/core/assert.h"

namespace delmesh::gen {

IndexedMesh MeshBuilder::finish() {
  IndexedMesh out;
  out.positions.reserve(positions_.size());
  for (const P3& p : positions_) out.positions.emplace_back(p.x, p.y, p.z);
  out.triangles = std::move(triangles_);
  positions_.clear();
  triangles_.clear();
  return out;
}

void zipper(MeshBuilder& mesh, const Ring& a, const Ring& b) {
  const std::size_t na = a.ids.size();
  const std::size_t nb = b.ids.size();
  DELMESH_ASSERT(na >= 3 && nb >= 3);
  // Unwrapped angles: a from a[0]; b from the vertex closest to a[0].
  auto wrap = [](double x) {  // into (-pi, pi]
    while (x > kPi) x -= kTwoPi;
    while (x <= -kPi) x += kTwoPi;
    return x;
  };
  std::size_t j0 = 0;
  double best = 10.0;
  for (std::size_t j = 0; j < nb; ++j) {
    const double d = wrap(b.angles[j] - a.angles[0]);
    const double ad = d < 0.0 ? -d : d;
    if (ad < best) {
      best = ad;
      j0 = j;
    }
  }
  const double b_base = a.angles[0] + wrap(b.angles[j0] - a.angles[0]);
  auto angle_a = [&](std::size_t i) { return i >= na ? a.angles[i - na] + kTwoPi : a.angles[i]; };
  auto angle_b = [&](std::size_t j) {  // j counted from j0
    const std::size_t k = (j0 + j) % nb;
    double d = b.angles[k] - b.angles[j0];
    if (d < 0.0) d += kTwoPi;
    if (j >= nb) d += kTwoPi;
    return b_base + d;
  };
  auto id_a = [&](std::size_t i) { return a.ids[i % na]; };
  auto id_b = [&](std::size_t j) { return b.ids[(j0 + j) % nb]; };
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < na || j < nb) {
    bool advance_a;
    if (i == na) {
      advance_a = false;
    } else if (j == nb) {
      advance_a = true;
    } else {
      advance_a = angle_a(i + 1) <= angle_b(j + 1);
    }
    if (advance_a) {
      mesh.add_triangle(id_a(i), id_a(i + 1), id_b(j));
      ++i;
    } else {
      mesh.add_triangle(id_a(i), id_b(j + 1), id_b(j));
      ++j;
    }
  }
}

void quad_strip(MeshBuilder& mesh, const Ring& a, const Ring& b, const std::vector<int>& diagonal) {
  const std::size_t n = a.ids.size();
  DELMESH_ASSERT(n >= 3 && b.ids.size() == n && diagonal.size() == n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t a0 = a.ids[j];
    const std::uint32_t a1 = a.ids[(j + 1) % n];
    const std::uint32_t b0 = b.ids[j];
    const std::uint32_t b1 = b.ids[(j + 1) % n];
    if (diagonal[j] == 0) {
      mesh.add_triangle(a0, a1, b1);
      mesh.add_triangle(a0, b1, b0);
    } else {
      mesh.add_triangle(a0, a1, b0);
      mesh.add_triangle(a1, b1, b0);
    }
  }
}

std::vector<int> longer_diagonals(const MeshBuilder& mesh, const Ring& a, const Ring& b) {
  const std::size_t n = a.ids.size();
  std::vector<int> diagonal(n, 0);
  const auto& p = mesh.positions();
  for (std::size_t j = 0; j < n; ++j) {
    const P3 a0 = p[a.ids[j]];
    const P3 a1 = p[a.ids[(j + 1) % n]];
    const P3 b0 = p[b.ids[j]];
    const P3 b1 = p[b.ids[(j + 1) % n]];
    const P3 d0 = b1 - a0;
    const P3 d1 = b0 - a1;
    diagonal[j] = dot(d0, d0) >= dot(d1, d1) ? 0 : 1;
  }
  return diagonal;
}

}  // namespace delmesh::gen
