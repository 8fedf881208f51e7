// delmesh voronoi: the Voronoi diagram of the vertices of a Delaunay mesh on
// its surface (Section 3.2, Figure 5), written as OBJ polylines, with the
// per-vertex cell areas.

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/operators/voronoi.h"

namespace delmesh::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct VoronoiArgs {
  std::string mesh;
  std::string output;
  std::string areas;
  bool json = false;
  bool force = false;
};

// One `v` line per polyline point, one `l` element per Voronoi edge (1-based).
void write_polylines(std::ostream& os, const VoronoiDiagram& d) {
  fmt::memory_buffer buf;
  const auto flush = [&](bool force) {
    if (force || buf.size() > (1u << 16)) {
      os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  };
  fmt::format_to(std::back_inserter(buf), "# delmesh voronoi: {} polylines, {} points\n",
                 d.edge_polylines.size(), d.polyline_points);
  for (const auto& line : d.edge_polylines) {
    for (const Vec3& x : line) {
      fmt::format_to(std::back_inserter(buf), "v {} {} {}\n", x.x(), x.y(), x.z());
    }
    flush(false);
  }
  std::size_t next = 1;
  for (const auto& line : d.edge_polylines) {
    fmt::format_to(std::back_inserter(buf), "l");
    for (std::size_t i = 0; i < line.size(); ++i)
      fmt::format_to(std::back_inserter(buf), " {}", next++);
    fmt::format_to(std::back_inserter(buf), "\n");
    flush(false);
  }
  flush(true);
}

int run_voronoi(const VoronoiArgs& args) {
  // Polylines exist only in OBJ among the mesh formats: another extension
  // would be a file that its own readers misread.
  check_plain_output_path(
      args.output, {"-o", "voronoi writes the Voronoi edges as OBJ polylines", {".obj"}, true},
      {fs::path(args.mesh)}, {}, args.force);
  if (!args.areas.empty()) {
    check_plain_output_path(args.areas,
                            {"--areas", "voronoi writes the cell areas as a JSON array", {".json"}},
                            {fs::path(args.mesh)}, {fs::path(args.output)}, args.force);
  }
  const LoadedMesh loaded = load_mesh(args.mesh);
  const CheckReport check = check_delaunay(loaded.mesh, loaded.positions);
  if (!check.is_delaunay) {
    print_warnings({fmt::format(
        "not a Delaunay mesh ({} NLD interior edges, {} obtuse boundary edges): Voronoi cells "
        "may be ill-formed (run 'delmesh make' first)",
        check.nld_interior_edges, check.obtuse_boundary_edges)});
  }
  const VoronoiDiagram d = voronoi_diagram(loaded.mesh, loaded.positions);
  if (!args.areas.empty() && d.areas_out_of_range > 0) {
    throw InputError(fmt::format(
        "{}: {} Voronoi cell areas are beyond the double range (above 1.8e308 or below 5e-324); "
        "nothing written",
        args.mesh, d.areas_out_of_range));
  }
  if (d.truncated_walks > 0) {
    const VoronoiOptions budget;
    print_warnings({fmt::format(
        "{} walks to circumcentres were cut short (the walks' budget: {} faces crossed, {} + {} "
        "a face + {} an edge): some Voronoi edges end before their circumcentre",
        d.truncated_walks, d.walk_steps, budget.budget_start, budget.budget_per_face,
        budget.budget_per_edge)});
  }

  write_output(
      args.output, [&](std::ostream& os) { write_polylines(os, d); }, args.force);
  if (!args.areas.empty()) {
    json areas = json::array();
    for (std::uint32_t v = 0; v < d.cell_areas.size(); ++v)
      areas.push_back(d.cell_areas[Vertex(v)]);
    write_after(
        fmt::format("the Voronoi edges WERE written to {}; the cell areas were not", args.output),
        [&] { write_text(args.areas, areas.dump() + "\n", args.force); });
  }
  // Polylines or areas on stdout keep it to themselves: the report goes to stderr then.
  std::ostream& report = is_stdout(args.output) || is_stdout(args.areas) ? std::cerr : std::cout;

  if (args.json) {
    json j = {{"path", args.mesh},
              {"output", args.output},
              {"is_delaunay", check.is_delaunay},
              {"voronoi_vertices", loaded.mesh.num_faces()},
              {"voronoi_edges", d.edge_polylines.size()},
              {"polyline_points", d.polyline_points},
              {"cell_area_sum", d.cell_area_sum},
              {"surface_area", d.surface_area},
              {"min_cell_area", d.min_cell_area},
              {"negative_weight_edges", d.negative_weight_edges},
              {"clamped_to_boundary", d.clamped_to_boundary},
              {"truncated_walks", d.truncated_walks},
              {"walk_steps", d.walk_steps}};
    if (!args.areas.empty()) j["areas"] = args.areas;
    report << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else {
    report << fmt::format(
                  "{}: Voronoi diagram{} -> {}\n"
                  "  Voronoi vertices {}, edges {} ({} polyline points)\n"
                  "  cell area sum {} (surface area {}), min cell area {}{}\n",
                  args.mesh, check.is_delaunay ? "" : " (NOT a Delaunay mesh)", args.output,
                  loaded.mesh.num_faces(), d.edge_polylines.size(), d.polyline_points,
                  d.cell_area_sum, d.surface_area, d.min_cell_area,
                  args.areas.empty() ? std::string()
                                     : fmt::format("\n  cell areas -> {}", args.areas))
           << std::flush;
  }
  return kExitOk;
}

}  // namespace

Command add_voronoi_command(CLI::App& parent) {
  auto args = std::make_shared<VoronoiArgs>();
  CLI::App* app = parent.add_subcommand(
      "voronoi",
      "Write the Voronoi diagram of the mesh vertices on the mesh surface (vertices at the face "
      "circumcentres, located by unfolding) as OBJ polylines, one per edge; report the "
      "per-vertex Voronoi cell areas. Meant for a Delaunay mesh (see 'delmesh make'): on any "
      "other mesh a warning is printed on stderr and the (possibly ill-formed) diagram is "
      "still written, exit 0");
  app->add_option("MESH", args->mesh, "Mesh (.obj .off .ply .stl)")->type_name("PATH")->required();
  app->add_option("-o,--output", args->output,
                  "Voronoi edges as OBJ (a .obj name, or '-' for stdout: the report then goes "
                  "to stderr): 'v' points and one 'l' polyline per mesh edge. Written as make -o "
                  "is")
      ->type_name("PATH|-")
      ->required();
  app->add_option("--areas", args->areas,
                  "Also write the per-vertex cell areas as a JSON array (a mesh's extension is "
                  "refused); '-' for stdout")
      ->type_name("PATH|-");
  add_force_flag(*app, args->force);
  const VoronoiOptions budget;
  app->add_flag("--json", args->json,
                fmt::format("Print JSON on stdout: path, output, is_delaunay, voronoi_vertices, "
                            "voronoi_edges, polyline_points, cell_area_sum, surface_area, "
                            "min_cell_area, negative_weight_edges, clamped_to_boundary, "
                            "truncated_walks, walk_steps (faces the walks to circumcentres "
                            "crossed: at most {} + {} a face + {} an edge, so that the output "
                            "stays linear in the mesh; walks past that budget, on a mesh far from "
                            "Delaunay, are truncated, with a warning), areas (if written)",
                            budget.budget_start, budget.budget_per_face, budget.budget_per_edge));
  app->footer(
      "Exit status: 0 written (also for a non-Delaunay mesh, with a warning); 2 unreadable or "
      "invalid input (also: with --areas, a cell area beyond the double range), bad or "
      "refused output path, write-protected output without --force "
      "(nothing written); 1 write or internal error (if the areas fail after the edges, the "
      "message says the edges were written).");
  return {app, [args] { return run_guarded([&] { return run_voronoi(*args); }); }};
}

}  // namespace delmesh::cli
