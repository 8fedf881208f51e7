// libFuzzer target: the first byte's low two bits pick the format (0 obj,
// 1 off, 2 ply, 3 stl), its bit 2 (value 4) ReadOptions::polygons; the rest is
// the file. Reading may throw delmesh::Error and nothing else; a mesh that
// reads must satisfy the reader's contract (with polygons: the fans'
// contract, and the same mesh as without when the file has no polygon) and
// survive an exact binary PLY round trip.

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "delmesh/core/errors.h"
#include "delmesh/io/mesh_io.h"

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_read_mesh: %s\n", what);
  std::abort();
}

void check_contract(const delmesh::ReadResult& r) {
  if (r.mesh.triangles.empty()) bug("a mesh without faces was accepted");
  for (const delmesh::Triangle& t : r.mesh.triangles) {
    for (const std::uint32_t v : t) {
      if (v >= r.mesh.positions.size()) bug("index out of range accepted");
    }
  }
  for (const delmesh::Vec3& p : r.mesh.positions) {
    if (!p.allFinite()) bug("non-finite coordinate accepted");
  }
}

// ReadResult::polygons: sorted, disjoint fans of at least 4 vertices inside
// the triangle list, each fan's triangles (v0, v[k], v[k+1]) sharing v0 and
// chained by their edges.
void check_polygons(const delmesh::ReadResult& r, bool polygons) {
  if (!polygons) {
    if (!r.polygons.empty()) bug("polygons listed without ReadOptions::polygons");
    return;
  }
  const std::size_t triangles = r.mesh.triangles.size();
  std::size_t end = 0;  // of the previous fan
  for (const delmesh::PolygonFan& fan : r.polygons) {
    if (fan.size < 4) bug("a fan of fewer than 4 vertices");
    if (fan.first < end) bug("fans unsorted or overlapping");
    if (fan.first > triangles || fan.size - 2 > triangles - fan.first)
      bug("a fan outside the triangle list");
    end = std::size_t{fan.first} + fan.size - 2;
    const delmesh::Triangle& t0 = r.mesh.triangles[fan.first];
    for (std::size_t k = fan.first + 1; k < end; ++k) {
      if (r.mesh.triangles[k][0] != t0[0]) bug("a fan's triangles do not share their first corner");
      if (r.mesh.triangles[k][1] != r.mesh.triangles[k - 1][2])
        bug("a fan's triangles are not chained");
    }
  }
}

// Polygon mode reads what the default reads, and nothing else when the file
// has no polygon.
void check_against_default(std::string_view body, delmesh::MeshFormat format,
                           const delmesh::ReadResult& with) {
  delmesh::ReadResult without;
  try {
    without = delmesh::read_mesh_from_memory(body, format, "fuzz-input");
  } catch (const delmesh::Error&) {
    if (with.polygons.empty()) bug("a file without polygons reads only in polygon mode");
    return;
  }
  if (!with.polygons.empty()) bug("the default read a file with polygons");
  if (without.mesh.triangles != with.mesh.triangles ||
      without.mesh.positions.size() != with.mesh.positions.size() ||
      without.attributes.face_material != with.attributes.face_material ||
      without.attributes.corner.size() != with.attributes.corner.size())
    bug("polygon mode changed a file without polygons");
}

void check_round_trip(const delmesh::IndexedMesh& mesh) {
  const std::string bytes =
      delmesh::write_mesh_to_memory(delmesh::MeshFormat::ply, mesh.positions, mesh.triangles);
  const delmesh::ReadResult back =
      delmesh::read_mesh_from_memory(bytes, delmesh::MeshFormat::ply, "round-trip");
  if (back.mesh.positions.size() != mesh.positions.size() ||
      back.mesh.triangles != mesh.triangles) {
    bug("PLY round trip changed the mesh");
  }
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::bit_cast<std::uint64_t>(mesh.positions[i][k]) !=
          std::bit_cast<std::uint64_t>(back.mesh.positions[i][k])) {
        bug("PLY round trip changed a coordinate");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr delmesh::MeshFormat formats[] = {delmesh::MeshFormat::obj, delmesh::MeshFormat::off,
                                                    delmesh::MeshFormat::ply, delmesh::MeshFormat::stl};
  const delmesh::MeshFormat format = formats[data[0] % 4];
  const bool polygons = (data[0] & 4) != 0;
  const std::string_view body(reinterpret_cast<const char*>(data + 1), size - 1);
  delmesh::ReadResult result;
  try {
    result = delmesh::read_mesh_from_memory(body, format, "fuzz-input", {.polygons = polygons});
  } catch (const delmesh::Error&) {
    return 0;  // rejected cleanly: fine
  }
  check_contract(result);
  check_polygons(result, polygons);
  if (polygons) check_against_default(body, format, result);
  check_round_trip(result.mesh);  // must not throw
  // The attributes a reader returns fit its mesh: a writer takes them.
  try {
    (void)delmesh::write_mesh_to_memory(delmesh::MeshFormat::ply, result.mesh.positions,
                                        result.mesh.triangles, {.attributes = &result.attributes});
  } catch (const delmesh::InputError&) {
    bug("a reader returned attributes that do not fit its mesh");
  }
  return 0;
}
