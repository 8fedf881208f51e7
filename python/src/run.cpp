// make_delaunay, check and intrinsic_delaunay on numpy arrays.

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "delmesh/arrays.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/core/errors.h"

namespace delmesh::python {

namespace {

py::dict counts(const MeshCounts& c) {
  py::dict d;
  d["vertices"] = c.vertices;
  d["edges"] = c.edges;
  d["faces"] = c.faces;
  d["isolated_vertices"] = c.isolated_vertices;
  return d;
}

py::dict angles(const AngleStats& a) {
  py::dict d;
  d["min"] = a.min_deg;
  d["max"] = a.max_deg;
  d["pct_below_30"] = a.pct_below_30;
  d["pct_above_120"] = a.pct_above_120;
  d["corners"] = a.corners;
  return d;
}

py::dict pair(const py::object& before, const py::object& after) {
  py::dict d;
  d["before"] = before;
  d["after"] = after;
  return d;
}

const char* boundary_name(BoundaryMode b) { return b == BoundaryMode::keep ? "keep" : "split"; }

// The keys of `delmesh make --stats` (app/make_report.cpp) that a library
// call has: no paths, no read/write timings.
py::dict report_dict(const MakeDelaunayReport& r, const MakeDelaunayOptions& o) {
  py::dict j;
  j["status"] = to_string(r.status);
  j["converged"] = r.converged();
  j["mode"] = o.preserve_geometry ? "preserve-geometry" : "swap";
  j["input"] = counts(r.input);
  j["output"] = counts(r.output);
  j["swaps"] = r.swaps;
  j["parallel_swaps"] = r.parallel_swaps;
  j["passes"] = r.passes;
  j["vertices_added"] = r.vertices_added;
  j["vertices_removed"] = r.vertices_removed;
  py::dict refined;
  refined["exposed2"] = r.refined.exposed2;
  refined["exposed3"] = r.refined.exposed3;
  refined["exposed4"] = r.refined.exposed4;
  refined["boundary"] = r.refined.boundary;
  refined["feature"] = r.refined.feature;
  refined["total"] = r.refined.total();
  j["refined"] = refined;
  if (r.conforming) {
    const SplitPointCounts& sp = r.split_points;
    py::dict s;
    s["lens_shell"] = sp.lens_shell;
    s["lens_free"] = sp.lens_free;
    s["shell"] = sp.shell;
    s["midpoint"] = sp.midpoint;
    s["crossing"] = sp.crossing;
    s["total"] = sp.total();
    j["split_points"] = s;
    j["surface_swaps"] = r.surface_swaps;
    j["surface_swaps_exhausted"] = r.surface_swaps_exhausted;
    if (o.tolerance > 0) j["surface_error_bound"] = r.surface_error_bound;
  }
  j["nld_edges"] = pair(py::int_(r.nld_edges_before), py::int_(r.nld_edges_remaining));
  if (r.status == MakeDelaunayStatus::split_not_representable) {
    j["unsplittable_edge"] = py::make_tuple(r.unsplittable[0].idx(), r.unsplittable[1].idx());
    j["unsplittable_reason"] = to_string(r.unsplittable_reason);
  }
  if (o.statistics) {
    j["angles"] = pair(angles(r.angles_before), angles(r.angles_after));
    j["area"] = pair(py::float_(r.area_before), py::float_(r.area_after));
  } else {  // not computed (statistics=False)
    j["angles"] = py::none();
    j["area"] = py::none();
  }
  py::dict sec;
  sec["swap"] = r.seconds_swap;
  sec["refine"] = r.seconds_refine;
  sec["verify"] = r.seconds_verify;
  sec["total"] = r.seconds_total;
  j["seconds"] = sec;
  py::dict opts;
  if (std::isinf(o.feature_threshold) && o.feature_threshold < 0) {
    opts["feature_threshold"] = py::none();
  } else {
    opts["feature_threshold"] = o.feature_threshold;
  }
  opts["boundary"] = boundary_name(o.boundary);
  opts["preserve_geometry"] = o.preserve_geometry;
  opts["split_rule"] = o.split_rule == SplitRule::shell ? "shell" : "lens";
  opts["prune"] = o.prune;
  opts["tolerance"] = o.tolerance;
  opts["boundary_split"] = o.boundary_split == BoundarySplit::bisector ? "bisector" : "interval";
  opts["max_passes"] = o.max_passes;
  opts["max_operations"] = o.max_operations;
  opts["max_operations_used"] = r.max_operations;
  opts["max_vertices"] = o.max_vertices;
  opts["max_vertices_used"] = r.max_vertices;
  opts["threads"] = o.threads;
  j["options"] = opts;
  return j;
}

// The provenance records as arrays (SurfacePoint): vertex, kind and on as
// codes with their names, face (-1 unless on an input face), from (-1 where
// unused) and weights.
py::dict provenance_dict(const std::vector<SurfacePoint>& p) {
  const auto k = static_cast<py::ssize_t>(p.size());
  py::array_t<std::uint32_t> vertex(k);
  py::array_t<std::uint8_t> kind(k), on(k);
  py::array_t<std::int64_t> face(k), from({k, py::ssize_t{3}});
  py::array_t<double> weights({k, py::ssize_t{3}});
  auto v = vertex.mutable_unchecked<1>();
  auto ki = kind.mutable_unchecked<1>();
  auto o = on.mutable_unchecked<1>();
  auto f = face.mutable_unchecked<1>();
  auto fr = from.mutable_unchecked<2>();
  auto w = weights.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < k; ++i) {
    const SurfacePoint& s = p[static_cast<std::size_t>(i)];
    v(i) = s.vertex.idx();
    ki(i) = static_cast<std::uint8_t>(s.kind);
    o(i) = static_cast<std::uint8_t>(s.on);
    f(i) = s.face.is_valid() ? static_cast<std::int64_t>(s.face.idx()) : -1;
    for (int c = 0; c < 3; ++c) {
      fr(i, c) = s.from[c].is_valid() ? static_cast<std::int64_t>(s.from[c].idx()) : -1;
      w(i, c) = s.weights[c];
    }
  }
  py::dict d;
  d["vertex"] = vertex;
  d["kind"] = kind;
  d["kind_names"] = py::make_tuple("tetrefine", "boundary", "feature", "preserve");
  d["on"] = on;
  d["on_names"] = py::make_tuple("input_face", "input_edge", "current_edge");
  d["face"] = face;
  d["from"] = from;
  d["weights"] = weights;
  return d;
}

BoundaryMode boundary_from(const std::string& s) {
  if (s == "split") return BoundaryMode::split;
  if (s == "keep") return BoundaryMode::keep;
  throw InputError(fmt::format("boundary '{}': expected 'split' or 'keep'", s));
}

py::tuple make(const py::handle& v, const py::handle& f, bool preserve_geometry,
               std::optional<double> feature_threshold, const std::string& boundary, int threads,
               const py::object& attributes, bool provenance, const std::string& split_rule,
               bool prune, double tolerance, const std::string& boundary_split, int max_passes,
               std::size_t max_operations, std::size_t max_vertices, bool interruptible,
               bool statistics) {
  // The CLI's option checks (app/common.cpp), in its words.
  if (feature_threshold && std::isnan(*feature_threshold))
    throw InputError("feature_threshold is NaN");
  if (feature_threshold && preserve_geometry)
    throw InputError("feature_threshold and preserve_geometry exclude each other (preserving "
                     "the geometry never moves the surface)");
  if (split_rule != "lens" && split_rule != "shell")
    throw InputError(fmt::format("split_rule '{}': expected 'lens' or 'shell'", split_rule));
  if (boundary_split != "interval" && boundary_split != "bisector")
    throw InputError(
        fmt::format("boundary_split '{}': expected 'interval' or 'bisector'", boundary_split));
  MakeDelaunayOptions o;
  o.preserve_geometry = preserve_geometry;
  if (feature_threshold) o.feature_threshold = *feature_threshold;
  o.boundary = boundary_from(boundary);
  o.split_rule = split_rule == "shell" ? SplitRule::shell : SplitRule::lens;
  o.prune = prune;
  o.tolerance = tolerance;
  o.boundary_split = boundary_split == "bisector" ? BoundarySplit::bisector : BoundarySplit::interval;
  o.max_passes = max_passes;
  o.max_operations = max_operations;
  o.max_vertices = max_vertices;
  o.threads = threads;
  o.record_provenance = provenance;
  o.statistics = statistics;  // info["angles"], info["area"]
  // The library's only way back to the caller during a run. It also makes
  // the swap runner track the surface area per swap (PassProgress::area):
  // a few percent of a swap-heavy run (docs/benchmarks.md), hence optional.
  if (interruptible) {
    o.on_pass = interrupt_check();
    o.progress_area = false;  // only the calls are wanted, not the per-swap area
  }

  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  py::object carried = py::none();
  MakeDelaunayReport report;
  MeshArrays out;
  if (attributes.is_none()) {
    MakeDelaunayArraysResult r =
        without_gil([&] { return make_delaunay(va.xyz, fa.triangles, o); });
    report = std::move(r.report);
    out = std::move(r.mesh);
  } else {
    MeshAttributes attrs =
        attributes_from_raw(py::dict(attributes), va.rows(), fa.triangles.size() / 3);
    CarryReport carry;
    without_gil([&] {
      Positions positions = positions_from_xyz(va.xyz);
      HalfedgeMesh mesh = mesh_from_triangles(positions.size(), fa.triangles);
      validate_input(mesh, positions);
      report = make_delaunay(mesh, positions, attrs, o, &carry);
      out = to_arrays(mesh, positions);
      return 0;
    });
    carried = attributes_to_raw(attrs);
    py::dict c;
    c["renormalised"] = carry.renormalised;
    c["clamped"] = carry.clamped;
    c["warnings"] = texts(carry.warnings);
    carried.attr("__setitem__")("carry", c);
  }
  py::dict info = report_dict(report, o);
  if (provenance) info["provenance"] = provenance_dict(report.provenance);
  info["attributes"] = carried;
  const auto n = static_cast<py::ssize_t>(out.num_vertices());
  return py::make_tuple(adopt(std::move(out.xyz), {n, 3}), faces_out(std::move(out.triangles)),
                        info);
}

py::dict check(const py::handle& v, const py::handle& f, const std::string& boundary) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  const BoundaryMode b = boundary_from(boundary);
  const CheckReport r = without_gil([&] { return check_delaunay(va.xyz, fa.triangles, b); });
  py::dict d;
  d["is_delaunay"] = r.is_delaunay;
  d["interior_edges"] = r.interior_edges;
  d["boundary_edges"] = r.boundary_edges;
  d["nld_interior_edges"] = r.nld_interior_edges;
  d["obtuse_boundary_edges"] = r.obtuse_boundary_edges;
  d["ties"] = r.ties;
  d["max_excess_rad"] = r.max_excess_rad;
  // Its vertices, as `delmesh check --json` gives them: the edge index is
  // the library's own mesh's, which the caller never sees. That mesh is
  // built again here (the same numbering), only for a mesh that fails.
  d["worst_edge"] = py::none();
  if (r.worst_edge.is_valid()) {
    std::vector<Triangle> tris(fa.triangles.size() / 3);
    std::memcpy(tris.data(), fa.triangles.data(), fa.triangles.size_bytes());
    const HalfedgeMesh m = HalfedgeMesh::from_triangles(va.rows(), tris);
    const Halfedge h = HalfedgeMesh::halfedge(r.worst_edge, 0);
    d["worst_edge"] = py::make_tuple(m.tail(h).idx(), m.tip(h).idx());
  }
  d["boundary"] = boundary_name(b);
  return d;
}

py::tuple intrinsic(const py::handle& v, const py::handle& f, std::size_t max_flips) {
  const VertexArray va = vertices_in(v);
  const FaceArray fa = faces_in(f);
  IntrinsicArraysResult r = without_gil([&] {
    return intrinsic_delaunay(va.xyz, fa.triangles, {.max_flips = max_flips});
  });
  py::dict info;
  info["status"] = to_string(r.report.status);
  info["converged"] = r.report.converged();
  info["flips"] = r.report.flips;
  info["nld_edges_remaining"] = r.report.nld_edges_remaining;
  info["ties"] = r.report.ties;
  info["unflippable"] = r.report.unflippable;
  info["area"] = intrinsic_surface_area(r.report.triangulation);
  py::dict sec;  // the library's phases, as `idt --json`'s seconds.{setup,flips,verify}
  sec["setup"] = r.report.seconds_setup;
  sec["flips"] = r.report.seconds_flips;
  sec["verify"] = r.report.seconds_verify;
  sec["total"] = r.report.seconds_total;
  info["seconds"] = sec;
  const auto m = static_cast<py::ssize_t>(r.lengths.size() / 3);
  return py::make_tuple(faces_out(std::move(r.triangles)), adopt(std::move(r.lengths), {m, 3}),
                        info);
}

}  // namespace

std::function<void(const PassProgress&)> interrupt_check() {
  return [](const PassProgress&) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  };
}

void add_run(py::module_& m) {
  using namespace pybind11::literals;
  m.def("make_delaunay", &make, "V"_a, "F"_a, "preserve_geometry"_a, "feature_threshold"_a,
        "boundary"_a, "threads"_a, "attributes"_a, "provenance"_a, "split_rule"_a, "prune"_a,
        "tolerance"_a, "boundary_split"_a, "max_passes"_a, "max_operations"_a, "max_vertices"_a, "interruptible"_a,
        "statistics"_a);
  m.def("check", &check, "V"_a, "F"_a, "boundary"_a);
  m.def("intrinsic_delaunay", &intrinsic, "V"_a, "F"_a, "max_flips"_a);
}

}  // namespace delmesh::python
