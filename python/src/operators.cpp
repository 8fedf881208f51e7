// The cotan Laplacian, the mass matrix, Voronoi areas and the Metro
// distance on numpy arrays. Sparse matrices leave as CSR arrays, which
// delmesh/__init__.py wraps in scipy.sparse.csr_matrix without a copy.

#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "delmesh/arrays.h"

namespace delmesh::python {

namespace {

py::tuple laplacian(const py::handle& v, const py::handle& f, bool intrinsic) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  CsrMatrix l =
      without_gil([&] { return cotan_laplacian(va.xyz, fa.triangles, {.intrinsic = intrinsic}); });
  const auto nnz = static_cast<py::ssize_t>(l.values.size());
  const auto rows = static_cast<py::ssize_t>(l.rows);
  return py::make_tuple(adopt(std::move(l.values), {nnz}), adopt(std::move(l.columns), {nnz}),
                        adopt(std::move(l.row_starts), {rows + 1}), py::make_tuple(l.rows, l.cols));
}

py::array mass(const py::handle& v, const py::handle& f, bool intrinsic) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  std::vector<double> m =
      without_gil([&] { return lumped_mass(va.xyz, fa.triangles, {.intrinsic = intrinsic}); });
  const auto n = static_cast<py::ssize_t>(m.size());
  return adopt(std::move(m), {n});
}

py::array voronoi(const py::handle& v, const py::handle& f) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  std::vector<double> a = without_gil([&] { return voronoi_areas(va.xyz, fa.triangles); });
  const auto n = static_cast<py::ssize_t>(a.size());
  return adopt(std::move(a), {n});
}

py::dict one_sided(const OneSidedDistance& d) {
  py::dict j;
  j["max"] = d.max;
  j["mean"] = d.mean;
  j["rms"] = d.rms;
  j["samples"] = d.samples;
  j["vertex_samples"] = d.vertex_samples;
  j["edge_samples"] = d.edge_samples;
  j["face_samples"] = d.face_samples;
  return j;
}

py::dict distance(const py::handle& va_obj, const py::handle& fa_obj, const py::handle& vb_obj,
                  const py::handle& fb_obj, std::size_t samples, std::uint64_t seed) {
  const VertexArray va = vertices_in(va_obj, "VA");
  const FaceArray fa = faces_in(fa_obj, "FA");
  const VertexArray vb = vertices_in(vb_obj, "VB");
  const FaceArray fb = faces_in(fb_obj, "FB");
  DistanceOptions options{.samples = samples, .seed = seed};
  options.on_progress = [](std::size_t, std::size_t) {  // Ctrl-C stops it
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  };
  const DistanceReport r = without_gil(
      [&] { return mesh_distance(va.xyz, fa.triangles, vb.xyz, fb.triangles, options); });
  // The keys of `delmesh distance --json`.
  py::dict j;
  // A's box has no diagonal (every vertex one point): no percentage.
  const auto pct = [&](double x) {
    return r.bbox_diagonal > 0.0 ? py::object(py::float_(x)) : py::object(py::none());
  };
  j["forward"] = r.forward.max;
  j["backward"] = r.backward.max;
  j["hausdorff"] = r.hausdorff;
  j["hausdorff_pct"] = pct(r.hausdorff_pct);
  j["mean"] = r.mean;
  j["rms"] = r.rms;
  j["mean_pct"] = pct(r.mean_pct);
  j["rms_pct"] = pct(r.rms_pct);
  j["samples"] = r.forward.samples + r.backward.samples;
  j["forward_detail"] = one_sided(r.forward);
  j["backward_detail"] = one_sided(r.backward);
  j["bbox_diagonal"] = r.bbox_diagonal;
  j["seed"] = seed;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace

void add_operators(py::module_& m) {
  using namespace pybind11::literals;
  m.def("cotan_laplacian", &laplacian, "V"_a, "F"_a, "intrinsic"_a);
  m.def("mass_matrix", &mass, "V"_a, "F"_a, "intrinsic"_a);
  m.def("voronoi_areas", &voronoi, "V"_a, "F"_a);
  m.def("distance", &distance, "VA"_a, "FA"_a, "VB"_a, "FB"_a, "samples"_a, "seed"_a);
}

}  // namespace delmesh::python
