#pragma once
// Internal: the mesh under repair (src/repair/), a triangle list that keeps,
// for every corner, the input corner it came from, so that attributes and
// the report can name input elements after every step.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/repair/repair.h"

namespace delmesh::repair_detail {

inline constexpr std::uint32_t kNone = 0xffffffffu;

// The position (0, 1, 2) of vertex v in t.
inline int corner_index(const Triangle& t, std::uint32_t v) { return t[0] == v ? 0 : (t[1] == v ? 1 : 2); }

struct Soup {
  std::vector<Vec3> positions;               // the input's, then vertex copies
  std::vector<std::uint32_t> vertex_origin;  // per vertex: the input vertex
  std::vector<Triangle> tris;
  // Per triangle corner: the input corner (3 t + k of input triangle t).
  std::vector<std::array<std::uint32_t, 3>> corner;
  std::vector<bool> flipped;  // per triangle: reversed against the input
  // Per triangle: the input triangle it is (part of); its material's.
  std::vector<std::uint32_t> source;
  std::uint32_t add_copy(std::uint32_t v) {
    positions.push_back(positions[v]);
    vertex_origin.push_back(vertex_origin[v]);
    return static_cast<std::uint32_t>(positions.size() - 1);
  }
  void reverse(std::size_t t) {
    std::swap(tris[t][1], tris[t][2]);
    std::swap(corner[t][1], corner[t][2]);
    flipped[t] = !flipped[t];
  }
};

// What the steps record: the report, and per input triangle its input face.
struct Log {
  RepairReport& report;
  std::vector<std::uint32_t> face_of;  // per input triangle: its input face
  const IndexedMesh* input = nullptr;  // before welding
  [[nodiscard]] std::uint32_t face(const Soup& s, std::size_t t) const { return face_of[s.source[t]]; }
};

// The representative of every vertex after welding (itself if not welded).
// tolerance < 0: none.
std::vector<std::uint32_t> weld_vertices(const IndexedMesh& mesh, double tolerance);

// Ear clipping of a polygon (n >= 4 corners) on its best-fit plane: triangles
// as triples of positions in `loop` (n - 2 of them), in the loop's
// orientation.
std::vector<std::array<std::uint32_t, 3>> ear_clip(std::span<const Vec3> loop);

// Edges with at most two faces, run in opposite directions; one fan of faces
// per vertex; consistent orientation (outward for closed components when
// asked). Detaches, cuts, splits and reverses as needed, and records it.
void make_manifold(Soup& soup, Log& log, bool orient_outward);

// Turns each closed component of a valid mesh (`mesh`, built from the soup)
// outward: the exact sign of its volume.
void orient_outward(Soup& soup, const HalfedgeMesh& mesh);

// Removes the faces of zero area: a flip with the neighbour across the long
// side where there is one, else the face goes. Returns whether a face was
// removed (the caller then makes the mesh manifold again).
bool remove_zero_area_faces(Soup& soup, Log& log);

}  // namespace delmesh::repair_detail
