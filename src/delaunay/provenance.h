#pragma once
// Internal: where each added vertex lies (MakeDelaunayOptions::record_provenance).
// The runners call one hook per split, surface-moving swap and unsplit; the
// tracker keeps the records, follows the vertex and face renumbering of
// unsplit, and locates split points inside a region on a copy of the input.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/delaunay/surface_point.h"

namespace delmesh::detail {

class Provenance {
 public:
  // nullptr unless options.record_provenance: the hooks cost one test then.
  // `conforming`: the geometry-preserving runner (which keeps a copy of the
  // input's connectivity for point location).
  static std::unique_ptr<Provenance> make(const HalfedgeMesh& input,
                                          const MakeDelaunayOptions& options, bool conforming);
  Provenance(const HalfedgeMesh& input, bool conforming);

  // After a split: `into` runs a -> the new vertex (what split_edge returns;
  // halfedge(e, 0) of the split edge). `segment`: the ends of the input or
  // constraint edge that the split edge is a piece of (invalid if none).
  void on_split(const HalfedgeMesh& m, const Positions& pos, Halfedge into,
                std::array<Vertex, 2> segment = {});
  // After a swap that moved the surface: faces f0 and f1 are off the input.
  void on_surface_swap(Face f0, Face f1);
  // After HalfedgeMesh::unsplit returned `moves`.
  void on_unsplit(const HalfedgeMesh::Moves& moves, const HalfedgeMesh& m);
  // The records, in the order made, into report.provenance.
  void finish(MakeDelaunayReport& report);

  // For tests and measurements: point locations that needed the fallback
  // search, and those that found no face.
  std::size_t fallbacks = 0, not_found = 0;

 private:
  struct Record {
    SurfacePoint point;  // current_edge: `from` holds refs (see ref())
    bool removed = false;
    bool referenced = false;
  };
  // A vertex in a record under way: an input vertex as is, an added one as
  // kRecordRef | its record's index (indices change; records do not).
  [[nodiscard]] std::uint32_t ref(Vertex v);
  [[nodiscard]] Face locate(const Positions& pos, Face start, const Vec3& x);
  [[nodiscard]] bool joins(const Positions& pos, Halfedge h) const;
  [[nodiscard]] bool input_edge(Vertex a, Vertex b) const;
  [[nodiscard]] const SurfacePoint* record_of(Vertex v) const;

  std::uint32_t num_input_ = 0;
  bool conforming_ = false;
  HalfedgeMesh input_;                // conforming only
  std::vector<std::uint32_t> hint_;   // per current face: an input face of its region, or none
  std::vector<std::uint32_t> record_; // per added vertex (index - num_input_): its record
  std::vector<Record> records_;
  std::vector<std::uint32_t> seen_;   // per input face: stamp of the fallback search
  std::vector<std::uint32_t> stack_;
  std::uint32_t stamp_ = 0;
  std::uint64_t rng_ = 0x9e3779b97f4a7c15ull;
};

}  // namespace delmesh::detail
