#pragma once
// Shared machinery of the generator families: an accumulating mesh with P3
// positions, ring strips for tube-like surfaces, and bounded noise.

#include <cstdint>
#include <vector>

#include "delmesh/core/indexed_mesh.h"
#include "generate/det_math.h"
#include "generate/rng.h"

namespace delmesh::gen {

class MeshBuilder {
 public:
  std::uint32_t add_vertex(P3 p) {
    positions_.push_back(p);
    return static_cast<std::uint32_t>(positions_.size() - 1);
  }
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    triangles_.push_back({a, b, c});
  }
  void reserve(std::size_t vertices, std::size_t faces) {
    positions_.reserve(vertices);
    triangles_.reserve(faces);
  }
  std::vector<P3>& positions() { return positions_; }
  const std::vector<P3>& positions() const { return positions_; }
  P3& position(std::uint32_t v) { return positions_[v]; }
  std::vector<Triangle>& triangles() { return triangles_; }

  /// Moves the content into an IndexedMesh.
  IndexedMesh finish();

 private:
  std::vector<P3> positions_;
  std::vector<Triangle> triangles_;
};

/// A cyclic ring of vertices around a tube, with the angle of each vertex in
/// its cross-section (strictly increasing, spanning less than one turn).
struct Ring {
  std::vector<std::uint32_t> ids;
  std::vector<double> angles;
};

/// Triangulates the strip between two rings with any vertex counts by merging
/// them by angle. `a` comes first along the tube; angles increase
/// counter-clockwise about the tube direction, so the triangles face outward.
void zipper(MeshBuilder& mesh, const Ring& a, const Ring& b);

/// Quad strip between two rings of equal size: quad j is (a[j], a[j+1],
/// b[j+1], b[j]); diagonal[j] == 0 splits it along a[j]-b[j+1], 1 along
/// a[j+1]-b[j].
void quad_strip(MeshBuilder& mesh, const Ring& a, const Ring& b, const std::vector<int>& diagonal);

/// For each quad of two equal rings, the diagonal (0 or 1, as in quad_strip)
/// that is the longer one: in a near-planar quad the longer diagonal is the
/// one whose opposite angles sum to more than pi (not locally Delaunay).
std::vector<int> longer_diagonals(const MeshBuilder& mesh, const Ring& a, const Ring& b);

/// A random vector with coordinates uniform in [-amplitude, amplitude).
inline P3 jitter(Rng& rng, double amplitude) {
  const double x = rng.uniform(-1.0, 1.0);
  const double y = rng.uniform(-1.0, 1.0);
  const double z = rng.uniform(-1.0, 1.0);
  return amplitude * P3{x, y, z};
}

/// A normal variate clamped to [-3, 3], for radial noise.
inline double clamped_normal(Rng& rng) {
  const double g = rng.normal();
  return g < -3.0 ? -3.0 : (g > 3.0 ? 3.0 : g);
}

}  // namespace delmesh::gen
