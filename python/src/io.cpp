// read, write and generate.

#include <algorithm>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "convert.h"
#include "delmesh/core/errors.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::python {

namespace {

// The reader's own buffers become the arrays (Vec3 and Triangle are packed
// triples): no copy out.
template <class T, class Element>
py::array adopt_packed(std::vector<Element>&& values) {
  static_assert(sizeof(Element) == 3 * sizeof(T));
  const auto rows = static_cast<py::ssize_t>(values.size());
  auto* heap = new std::vector<Element>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<Element>*>(p); });
  return py::array_t<T>({rows, py::ssize_t{3}}, reinterpret_cast<const T*>(heap->data()), owner);
}

py::tuple mesh_out(IndexedMesh&& m) {
  return py::make_tuple(adopt_packed<double>(std::move(m.positions)),
                        adopt_packed<std::int32_t>(std::move(m.triangles)));
}

py::tuple read(const std::filesystem::path& path) {
  ReadResult r = without_gil([&] { return read_mesh(path); });
  py::object attrs = attributes_to_raw(r.attributes);
  const std::vector<std::string> warnings = std::move(r.warnings);
  py::tuple vf = mesh_out(std::move(r.mesh));
  return py::make_tuple(vf[0], vf[1], attrs, texts(warnings));
}

py::list write(const std::filesystem::path& path, const py::handle& v,
                               const py::handle& f, const py::object& attributes, bool ply_ascii,
                               bool ply_float, bool force) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  std::optional<MeshAttributes> attrs;
  if (!attributes.is_none())
    attrs = attributes_from_raw(py::dict(attributes), va.rows(), fa.triangles.size() / 3);
  WriteOptions o{.ply_float = ply_float, .ply_ascii = ply_ascii, .force = force};
  o.attributes = attrs ? &*attrs : nullptr;
  return texts(without_gil([&] {
    // The writers take Vec3s: one bulk copy; triangles are read in place.
    std::vector<Vec3> positions(va.rows());
    if (!positions.empty()) std::memcpy(positions.data()->data(), va.xyz.data(), va.xyz.size_bytes());
    const std::span<const Triangle> tri(reinterpret_cast<const Triangle*>(fa.triangles.data()),
                                        fa.triangles.size() / 3);
    return write_mesh(path, positions, tri, o);
  }));
}

py::tuple gen(const std::string& family, std::uint64_t seed, int resolution, int resolution2,
              double noise, std::size_t target_faces, int necks, int spikes, int bumps) {
  const Family fam = family_from_string(family);
  const GenerateOptions o{.seed = seed,
                          .resolution = resolution,
                          .resolution2 = resolution2,
                          .noise = noise,
                          .target_faces = target_faces,
                          .necks = necks,
                          .spikes = spikes,
                          .bumps = bumps};
  return mesh_out(without_gil([&] { return generate(fam, o); }));
}

py::tuple gen_textured(const std::string& family, std::uint64_t seed, int resolution,
                       int resolution2, double noise) {
  constexpr TexturedFamily kAll[] = {TexturedFamily::uv_sphere, TexturedFamily::uv_torus,
                                     TexturedFamily::cube};
  const auto* f = std::find_if(std::begin(kAll), std::end(kAll),
                               [&](TexturedFamily x) { return family == to_string(x); });
  if (f == std::end(kAll))
    throw InputError(fmt::format("unknown textured family '{}': expected uv-sphere, uv-torus or cube",
                                 family));
  const GenerateOptions o{.seed = seed, .resolution = resolution, .resolution2 = resolution2,
                          .noise = noise};
  TexturedMesh t = without_gil([&] { return generate_textured(*f, o); });
  py::object attrs = attributes_to_raw(t.attributes);
  py::tuple vf = mesh_out(std::move(t.mesh));
  return py::make_tuple(vf[0], vf[1], attrs);
}

}  // namespace

void add_io(py::module_& m) {
  using namespace pybind11::literals;
  m.def("read", &read, "path"_a);
  m.def("write", &write, "path"_a, "V"_a, "F"_a, "attributes"_a, "ply_ascii"_a, "ply_float"_a,
        "force"_a);
  m.def("generate", &gen, "family"_a, "seed"_a, "resolution"_a, "resolution2"_a, "noise"_a,
        "target_faces"_a, "necks"_a, "spikes"_a, "bumps"_a);
  m.def("generate_textured", &gen_textured, "family"_a, "seed"_a, "resolution"_a, "resolution2"_a,
        "noise"_a);
  std::vector<std::string> families;
  for (const Family f : all_families()) families.emplace_back(to_string(f));
  m.attr("families") = py::cast(families);
}

}  // namespace delmesh::python
