// delmesh convert: read, build the halfedge mesh (which validates topology),
// write, attributes included (the target format's writer warns about what it
// cannot store). Nothing else: it is the I/O floor the benchmarks compare
// against.

#include <memory>
#include <string>

#include "commands.h"
#include "common.h"

namespace delmesh::cli {

namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  bool force = false;
  std::string mesh_format;
};

int run_convert(const ConvertArgs& args) {
  const std::filesystem::path input(args.input);
  (void)format_from_path(input);
  const MeshFormat format = check_output_path(args.output, {input}, args.force, args.mesh_format);
  const LoadedMesh loaded = load_mesh(input, InputRule::validated, AttributeUse::kept);
  std::vector<std::string> warnings;
  write_output(
      args.output,
      [&](std::ostream& out) {
        warnings = write_mesh(out, format, loaded.mesh, loaded.positions.raw(),
                              {.attributes = &loaded.attributes});
      },
      args.force);
  print_warnings(warnings);
  return kExitOk;
}

}  // namespace

Command add_convert_command(CLI::App& parent) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* app = parent.add_subcommand(
      "convert",
      "Read a mesh, check that it is a manifold, consistently oriented triangle "
      "mesh, and write it in the format of OUTPUT's extension or --mesh-format (positions "
      "unchanged; normals, colours, texture coordinates and materials kept where the format "
      "can store them, a warning names the rest)");
  app->add_option("INPUT", args->input, "Input mesh (.obj .off .ply .stl)")
      ->type_name("PATH")
      ->required();
  app->add_option("OUTPUT", args->output,
                  "Output mesh (.obj .off .ply .stl), or '-' for stdout with --mesh-format; must "
                  "not be the input; written as make -o is (atomically, or in place for a "
                  "device, FIFO or socket)")
      ->type_name("PATH|-")
      ->required();
  add_force_flag(*app, args->force);
  add_mesh_format_option(*app, args->mesh_format);
  app->footer(
      "Exit status: 0 written; 1 internal error or the output could not be written; 2 bad "
      "input or usage, refused output path, write-protected output without --force (nothing "
      "written).");
  return {app, [args] { return run_guarded([&] { return run_convert(*args); }); }};
}

}  // namespace delmesh::cli
