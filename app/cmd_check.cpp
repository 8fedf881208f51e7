// delmesh check: is the mesh a Delaunay mesh? An exact scan of every edge
// (check_delaunay), printed as text or JSON.

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/stats/surface_quality.h"

namespace delmesh::cli {

namespace {

using json = nlohmann::ordered_json;  // keys in a readable order

const char* kind_name(AttributeKind k) {
  switch (k) {
    case AttributeKind::generic: return "generic";
    case AttributeKind::normal: return "normal";
    case AttributeKind::color: return "color";
    case AttributeKind::texcoord: return "texcoord";
  }
  return "generic";
}

const char* type_name(ScalarType t) {
  switch (t) {
    case ScalarType::int8: return "int8";
    case ScalarType::uint8: return "uint8";
    case ScalarType::int16: return "int16";
    case ScalarType::uint16: return "uint16";
    case ScalarType::int32: return "int32";
    case ScalarType::uint32: return "uint32";
    case ScalarType::float32: return "float32";
    case ScalarType::float64: return "float64";
  }
  return "float64";
}

// What the file carries besides positions and triangles.
json attributes_json(const MeshAttributes& a) {
  const auto entry = [](const auto& attribute) {
    return json{{"name", attribute.name},
                {"kind", kind_name(attribute.kind)},
                {"channels", attribute.channels},
                {"type", type_name(attribute.type)}};
  };
  json vertex = json::array(), corner = json::array();
  for (const VertexAttribute& v : a.vertex) vertex.push_back(entry(v));
  for (const CornerAttribute& c : a.corner) {
    json e = entry(c);
    e["entries"] = c.entries();
    corner.push_back(std::move(e));
  }
  return json{{"vertex", std::move(vertex)},
              {"corner", std::move(corner)},
              {"materials", a.materials.size()},
              {"material_libraries", a.material_libraries}};
}

struct CheckArgs {
  std::string mesh;
  bool json = false;
  std::string boundary = "split";
  bool intrinsic = false;
  bool surface_report = false;
};

int run_check(const CheckArgs& args) {
  const BoundaryMode mode = parse_boundary(args.boundary);
  const LoadedMesh loaded = load_mesh(args.mesh, InputRule::validated, AttributeUse::kept);
  const HalfedgeMesh& mesh = loaded.mesh;
  const CheckReport r = check_delaunay(mesh, loaded.positions, mode);
  const double max_excess_deg = r.max_excess_rad * 180.0 / std::numbers::pi;

  json worst = nullptr;
  std::string worst_text = "none";
  if (r.worst_edge.is_valid()) {
    const Halfedge h = HalfedgeMesh::halfedge(r.worst_edge, 0);
    const auto a = mesh.tail(h).idx();
    const auto b = mesh.tip(h).idx();
    worst = json::array({a, b});
    worst_text = fmt::format("edge {} between vertices {} and {} ({}, counting from 0)",
                             r.worst_edge.idx(), a, b,
                             mesh.is_boundary(r.worst_edge) ? "boundary" : "interior");
  }

  // --intrinsic: how far the mesh is from its own intrinsic Delaunay
  // triangulation (0 flips for a Delaunay mesh: ties on input edges are decided
  // exactly on the positions).
  IntrinsicReport idt;
  if (args.intrinsic) idt = intrinsic_delaunay(mesh, loaded.positions);

  // Folds are one exact sign per edge (cheap); self-intersections only on request.
  const SurfaceQualityReport surface =
      surface_quality(mesh, loaded.positions, {.self_intersections = args.surface_report});

  if (args.json) {
    json j = {{"path", args.mesh},
              {"delaunay", r.is_delaunay},
              {"boundary", boundary_name(mode)},
              {"vertices", mesh.num_vertices()},
              {"edges", mesh.num_edges()},
              {"faces", mesh.num_faces()},
              {"interior_edges", r.interior_edges},
              {"boundary_edges", r.boundary_edges},
              {"nld_interior_edges", r.nld_interior_edges},
              {"obtuse_boundary_edges", r.obtuse_boundary_edges},
              {"ties", r.ties},
              {"max_excess_rad", r.max_excess_rad},
              {"max_excess_deg", max_excess_deg},
              {"worst_edge", worst},
              {"folded_edges", surface.folded_edges},
              {"attributes", attributes_json(loaded.attributes)}};
    if (args.surface_report) {
      j["self_intersections"] = surface.self_intersections.intersecting_pairs;
    }
    if (args.intrinsic) {
      j["intrinsic_flips"] = idt.flips;
      j["intrinsic_status"] = to_string(idt.status);
    }
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else {
    std::cout << fmt::format(
        "{}: {}\n"
        "  vertices {}, edges {}, faces {}\n"
        "  interior edges: {}, not locally Delaunay: {}\n"
        "  boundary edges: {}, obtuse: {}{}\n"
        "  ties (exactly at the limit, counted as Delaunay): {}\n"
        "  largest excess: {:.6g} rad ({:.6g} deg)\n"
        "  worst edge: {}\n",
        args.mesh, r.is_delaunay ? "Delaunay mesh" : "NOT a Delaunay mesh", mesh.num_vertices(),
        mesh.num_edges(), mesh.num_faces(), r.interior_edges, r.nld_interior_edges,
        r.boundary_edges, r.obtuse_boundary_edges,
        mode == BoundaryMode::keep ? " (allowed: --boundary keep)" : "", r.ties, r.max_excess_rad,
        max_excess_deg, worst_text);
    if (args.intrinsic) {
      std::cout << fmt::format("  intrinsic flips to the intrinsic Delaunay triangulation: {}{}\n",
                               idt.flips, idt.converged() ? "" : " (stopped at the flip bound)");
    }
    std::cout << fmt::format("  folded edges (face normals more than 90 deg apart): {}\n",
                             surface.folded_edges);
    if (args.surface_report) {
      std::cout << fmt::format("  self-intersecting face pairs: {}\n",
                               surface.self_intersections.intersecting_pairs);
    }
    std::cout << std::flush;
  }
  return r.is_delaunay ? kExitOk : kExitNotDelaunay;
}

}  // namespace

Command add_check_command(CLI::App& parent) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* app = parent.add_subcommand(
      "check",
      "Check whether a mesh is a Delaunay mesh: every interior edge locally Delaunay "
      "and every boundary edge non-obtuse (exact predicates; ties count as Delaunay)");
  app->add_option("MESH", args->mesh, "Mesh to check (.obj .off .ply .stl)")
      ->type_name("PATH")
      ->required();
  app->add_flag("--json", args->json,
                "Print JSON on stdout: delaunay, vertices, edges, faces, interior_edges, "
                "boundary_edges, nld_interior_edges, obtuse_boundary_edges, ties, max_excess_rad, "
                "max_excess_deg, worst_edge ([a, b] vertex indices or null), folded_edges, "
                "boundary, path, attributes ({vertex: [{name, kind, channels, type}], corner: "
                "[{name, kind, channels, type, entries}], materials: count, material_libraries: "
                "[names]}: what the file carries besides positions and triangles) (and "
                "self_intersections with --surface-report)");
  app->add_flag("--surface-report", args->surface_report,
                "Also count pairs of self-intersecting faces (exact, CGAL; about 0.5 s for "
                "270k faces); JSON adds self_intersections. Folded edges (adjacent face normals "
                "more than 90 degrees apart) are always reported");
  app->add_flag("--intrinsic", args->intrinsic,
                "Also run the intrinsic Delaunay algorithm (edge flips on lengths) and report how "
                "many intrinsic flips the mesh needs (0 for a Delaunay mesh); JSON "
                "adds intrinsic_flips and intrinsic_status");
  app->add_option("--boundary", args->boundary,
                  "'split' (default): obtuse boundary edges fail the check; 'keep': they are "
                  "counted but allowed (as produced by make --boundary keep)")
      ->check(CLI::IsMember({"split", "keep"}))
      ->type_name("MODE");
  app->footer(
      "Exit status: 0 Delaunay mesh; 1 internal error; 2 unreadable or invalid input "
      "(malformed file, non-manifold or inconsistently oriented mesh, a zero-area face); 3 not "
      "a Delaunay mesh (as make's 3: the property does not hold).");
  return {app, [args] { return run_guarded([&] { return run_check(*args); }); }};
}

}  // namespace delmesh::cli
