// delmesh repair: read (polygons kept) -> repair() -> write, attributes
// carried, with what was fixed on stderr and in --json.

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "repair_report.h"

namespace delmesh::cli {

namespace {

struct RepairArgs {
  std::string input;
  std::string output;
  RepairOptions options;
  bool json = false;
  bool origins = false;
  bool force = false;
  bool quiet = false;
  std::string mesh_format;
};

int run_repair(const RepairArgs& args) {
  const std::filesystem::path input(args.input);
  (void)format_from_path(input);
  const MeshFormat format = check_output_path(args.output, {input}, args.force, args.mesh_format);
  if (args.json && is_stdout(args.output))
    throw UsageError("--json prints on stdout, which the mesh (-) already takes");
  if (args.origins && !args.json) throw UsageError("--origins needs --json");
  const Stopwatch clock;
  const LoadedMesh loaded =
      load_mesh(input, InputRule::validated, AttributeUse::kept, {.options = &args.options});
  std::vector<std::string> written;
  write_output(
      args.output,
      [&](std::ostream& out) {
        written = write_mesh(out, format, loaded.mesh, loaded.positions.raw(),
                              {.attributes = &loaded.attributes});
      },
      args.force);
  print_warnings(written);
  // The reader's and the repair's (printed as they came) and the writer's.
  std::vector<std::string> warnings = loaded.warnings;
  warnings.insert(warnings.end(), written.begin(), written.end());
  const RepairReport& report = *loaded.repair;
  if (!args.quiet)
    std::cerr << fmt::format("delmesh: {}; {} -> {} vertices, {} -> {} faces; wrote {} ({:.2f} s)\n",
                             repair_summary(report), loaded.file_vertices,
                             loaded.mesh.num_vertices(), loaded.file_faces,
                             loaded.mesh.num_faces(), args.output, clock.seconds());
  if (args.json) {
    nlohmann::json j;
    j["input"] = args.input;
    j["output"] = args.output;
    j["vertices"] = {{"input", loaded.file_vertices}, {"output", loaded.mesh.num_vertices()}};
    j["faces"] = {{"input", loaded.file_faces}, {"output", loaded.mesh.num_faces()}};
    j["repair"] = repair_json(report, args.origins);
    j["warnings"] = warnings;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  return kExitOk;
}

}  // namespace

Command add_repair_command(CLI::App& parent) {
  auto args = std::make_shared<RepairArgs>();
  CLI::App* app = parent.add_subcommand(
      "repair",
      "Make a messy mesh a manifold, consistently oriented triangle mesh that make accepts: "
      "triangulate polygons (ear clipping on the best-fit plane), weld duplicate vertices, "
      "drop faces with a repeated vertex and duplicate faces, remove zero-area faces (by a "
      "flip that leaves the surface as it is, or on the boundary by removing them), split "
      "edges with more than two faces apart, orient each component consistently (closed ones "
      "outward), split pinched vertices into one per fan; attributes follow. Input vertices "
      "keep their indices and exact coordinates (unless --compact); copies of a split vertex "
      "come after them");
  app->add_option("INPUT", args->input, "Input mesh (.obj .off .ply .stl)")
      ->type_name("PATH")
      ->required();
  app->add_option("OUTPUT", args->output,
                  "Output mesh (.obj .off .ply .stl), or '-' for stdout with --mesh-format; must "
                  "not be the input; written as make -o is (atomically)")
      ->type_name("PATH|-")
      ->required();
  add_repair_options(*app, args->options, false);
  app->add_flag("--json", args->json,
                "Print what was repaired as JSON on stdout: per kind its count and the input "
                "faces, vertices or edges (counting from 0, a polygon as one face), the "
                "components, and the vertex and face counts");
  app->add_flag("--origins", args->origins,
                "With --json: also \"vertex_origin\" and \"face_origin\", the input vertex and "
                "face of every output vertex and face");
  app->add_flag("-q,--quiet", args->quiet, "No summary on stderr");
  add_force_flag(*app, args->force);
  add_mesh_format_option(*app, args->mesh_format);
  app->footer(
      "Exit status: 0 written; 1 internal error or the output could not be written; 2 bad "
      "input (unreadable, no faces, non-finite coordinates) or usage (nothing written).");
  return {app, [args] { return run_guarded([&] { return run_repair(*args); }); }};
}

}  // namespace delmesh::cli
