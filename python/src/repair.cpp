// repair() on numpy arrays: triangles, polygons as lists, per-vertex
// attributes; the report under the keys of `delmesh repair --json`.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "delmesh/core/errors.h"
#include "delmesh/repair/repair.h"

namespace delmesh::python {

namespace {

// The keys of app/repair_report.cpp's repair_json (scripts read both;
// test_repair.py holds them equal on one mesh).
py::dict report_dict(const RepairReport& r) {
  py::dict j;
  j["changed"] = r.changed();
  const auto list = [&](const char* key, const char* items, const auto& v) {
    py::dict d;
    d["count"] = v.size();
    d[items] = py::cast(v);  // edges and welds as [a, b] lists, as json.loads gives them
    j[key] = d;
  };
  list("welded", "vertices", r.welded);  // [vertex, welded into]
  list("triangulated", "faces", r.triangulated);
  list("repeated_vertex_faces", "faces", r.repeated_vertex_faces);
  list("duplicate_faces", "faces", r.duplicate_faces);
  list("zero_area_faces", "faces", r.zero_area_faces);
  list("nonmanifold_edges", "edges", r.nonmanifold_edges);
  list("detached_faces", "faces", r.detached_faces);
  list("cut_edges", "edges", r.cut_edges);
  list("flipped_faces", "faces", r.flipped_faces);
  list("split_vertices", "vertices", r.split_vertices);
  list("dropped_component_faces", "faces", r.dropped_component_faces);
  list("removed_vertices", "vertices", r.removed_vertices);
  py::dict merged;
  for (const auto& [name, count] : r.merged_attributes) merged[file_text(name)] = count;
  j["merged_attributes"] = merged;
  j["components"] = r.components;
  j["closed_components"] = r.closed_components;
  return j;
}

py::array int64_out(const std::vector<std::uint32_t>& v) {
  return adopt(std::vector<std::int64_t>(v.begin(), v.end()), {static_cast<py::ssize_t>(v.size())});
}

// Appends each polygon (face m + k) as its fan, as the readers store them.
// Mixed face lists are common (meshio, OBJ parsers): a 3-vertex entry is a
// plain triangle.
std::vector<PolygonFan> add_polygons(const py::object& polygons, std::size_t vertices,
                                     std::vector<Triangle>& triangles) {
  std::vector<PolygonFan> fans;
  if (polygons.is_none()) return fans;
  const std::size_t m = triangles.size();
  std::size_t k = 0;
  for (const py::handle p : polygons) {
    std::vector<std::int64_t> v;
    try {
      v = py::cast<std::vector<std::int64_t>>(p);
    } catch (const py::cast_error&) {
      throw InputError(
          fmt::format("polygons: face {} (polygon {}) is not a sequence of integers", m + k, k));
    }
    if (v.size() < 3)
      throw InputError(
          fmt::format("polygons: face {} (polygon {}) has {} vertices; expected at least 3", m + k,
                      k, v.size()));
    for (const std::int64_t i : v)
      if (i < 0 || static_cast<std::uint64_t>(i) >= vertices)
        throw InputError(fmt::format("polygons: face {} (polygon {}) uses vertex {} of {}", m + k,
                                     k, i, vertices));
    if (triangles.size() + v.size() - 2 > UINT32_MAX)
      throw InputError("polygons: more than 2^32 triangles");
    // A triangle among them is one (repair() numbers it m + k all the same).
    if (v.size() > 3)
      fans.push_back(
          {static_cast<std::uint32_t>(triangles.size()), static_cast<std::uint32_t>(v.size())});
    const auto at = [&](std::size_t j) { return static_cast<std::uint32_t>(v[j]); };
    for (std::size_t j = 1; j + 1 < v.size(); ++j) triangles.push_back({at(0), at(j), at(j + 1)});
    ++k;
  }
  return fans;
}

py::tuple repair_arrays(const py::handle& v, const py::handle& f, const py::object& polygons,
                        const py::object& attributes, double weld_tolerance,
                        std::size_t min_component_faces, bool compact, bool orient_outward) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  IndexedMesh mesh;
  mesh.positions.resize(va.rows());
  for (std::size_t i = 0; i < va.rows(); ++i) {
    const Vec3 p(va.xyz[3 * i], va.xyz[3 * i + 1], va.xyz[3 * i + 2]);
    // The readers refuse these; repair() takes their guarantee as given.
    if (!p.allFinite())
      throw InputError(fmt::format("vertex {} (counting from 0) has a non-finite coordinate", i));
    mesh.positions[i] = p;
  }
  mesh.triangles.resize(fa.triangles.size() / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    mesh.triangles[t] = {fa.triangles[3 * t], fa.triangles[3 * t + 1], fa.triangles[3 * t + 2]};
  const std::vector<PolygonFan> fans = add_polygons(polygons, va.rows(), mesh.triangles);

  MeshAttributes attrs;
  if (!attributes.is_none()) {
    const py::dict raw(attributes);
    // Per-face parts given for F's rows cannot say what a polygon's are.
    const auto has = [&](const char* key) { return raw.contains(key) && py::len(raw[key]) > 0; };
    if (!fans.empty() && (has("corner") || has("face_material")))
      throw InputError("attributes: corner attributes and face materials need polygons=None");
    attrs = attributes_from_raw(raw, va.rows(), mesh.triangles.size());
  }
  RepairOptions o;
  o.weld_tolerance = weld_tolerance;
  o.min_component_faces = min_component_faces;
  o.compact = compact;
  o.orient_outward = orient_outward;
  RepairResult r = without_gil([&] { return repair(mesh, fans, attrs, o); });

  py::dict info = report_dict(r.report);
  info["vertex_origin"] = int64_out(r.report.vertex_origin);
  info["face_origin"] = int64_out(r.report.face_origin);
  info["attributes"] =
      attributes.is_none() ? py::object(py::none()) : py::object(attributes_to_raw(r.attributes));
  const auto n = static_cast<py::ssize_t>(r.mesh.positions.size());
  std::vector<double> xyz(3 * r.mesh.positions.size());
  for (std::size_t i = 0; i < r.mesh.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) xyz[3 * i + static_cast<std::size_t>(c)] = r.mesh.positions[i][c];
  std::vector<std::uint32_t> tri(3 * r.mesh.triangles.size());
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
    for (std::size_t c = 0; c < 3; ++c) tri[3 * t + c] = r.mesh.triangles[t][c];
  return py::make_tuple(adopt(std::move(xyz), {n, 3}), faces_out(std::move(tri)), info);
}

}  // namespace

void add_repair(py::module_& m) {
  using namespace pybind11::literals;
  m.def("repair", &repair_arrays, "V"_a, "F"_a, "polygons"_a, "attributes"_a, "weld_tolerance"_a,
        "min_component_faces"_a, "compact"_a, "orient_outward"_a);
}

}  // namespace delmesh::python
