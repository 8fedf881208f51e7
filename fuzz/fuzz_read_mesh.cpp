// libFuzzer target: the first byte picks the format, the rest is the file.
// Reading may throw delmesh::Error and nothing else; a mesh that reads must
// satisfy the reader's contract and survive an exact binary PLY round trip.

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
  const std::string_view body(reinterpret_cast<const char*>(data + 1), size - 1);
  delmesh::ReadResult result;
  try {
    result = delmesh::read_mesh_from_memory(body, format, "fuzz-input");
  } catch (const delmesh::Error&) {
    return 0;  // rejected cleanly: fine
  }
  check_contract(result);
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
