// delmesh generate: write one of the procedural meshes of generate.h.

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/generate/generate.h"

namespace delmesh::cli {

namespace {

struct GenerateArgs {
  std::string family;
  std::string output;
  bool list = false;
  bool json = false;
  bool force = false;
  std::string mesh_format;
  GenerateOptions options;
  CLI::Option* json_option = nullptr;
  CLI::Option* resolution_option = nullptr;
  CLI::Option* resolution2_option = nullptr;
  CLI::Option* noise_option = nullptr;
  CLI::Option* faces_option = nullptr;
};

// The size and noise options each family reads (src/generate/*.cpp); the
// others change nothing, which is worth a warning rather than silence.
struct FamilyOptions {
  bool resolution, resolution2, noise, faces;
};

FamilyOptions options_of(Family family) {
  switch (family) {
    case Family::torus_knot:
    case Family::cylinder:
    case Family::bumpy_torus:
      return {true, true, true, true};
    case Family::noisy_sphere:
    case Family::thin_slab:
    case Family::hemisphere:
      return {true, false, true, true};
    case Family::planar_random:
      return {true, false, false, true};
    case Family::tetrahedron:
      return {false, false, true, false};
  }
  return {true, true, true, true};
}

std::vector<std::string> ignored_options(const GenerateArgs& args, Family family) {
  const FamilyOptions uses = options_of(family);
  std::vector<std::string> out;
  auto check = [&](const CLI::Option* given, bool used, const char* flag) {
    if (given->count() > 0 && !used)
      out.push_back(fmt::format("{} has no effect on the {} family", flag, to_string(family)));
  };
  check(args.resolution_option, uses.resolution, "--resolution");
  check(args.resolution2_option, uses.resolution2, "--resolution2");
  check(args.noise_option, uses.noise, "--noise");
  check(args.faces_option, uses.faces, "--faces");
  return out;
}

int run_generate(const GenerateArgs& args) {
  if (args.list) {
    if (!args.family.empty() || !args.output.empty())
      print_warnings(
          {"--list prints the family names and writes nothing: FAMILY and -o have "
           "no effect"});
    if (args.json) {
      nlohmann::json names = nlohmann::json::array();
      for (const Family f : all_families()) names.push_back(to_string(f));
      std::cout << names.dump() << '\n';
    } else {
      for (const Family f : all_families()) std::cout << to_string(f) << '\n';
    }
    std::cout << std::flush;
    return kExitOk;
  }
  if (args.family.empty())
    throw UsageError("generate: missing FAMILY (see 'delmesh generate --list')");
  if (args.json_option->count() > 0) print_warnings({"--json has no effect without --list"});
  if (args.output.empty()) throw UsageError("generate: missing -o OUTPUT");
  const Family family = family_from_string(args.family);  // InputError lists the valid names
  const MeshFormat format = check_output_path(args.output, {}, args.force, args.mesh_format);
  print_warnings(ignored_options(args, family));

  const IndexedMesh mesh = generate(family, args.options);
  try {
    (void)HalfedgeMesh::from_triangles(mesh.positions.size(), mesh.triangles);
  } catch (const TopologyError& e) {
    // The generators promise valid meshes: this is a library bug, not bad input.
    throw std::runtime_error(
        fmt::format("generated {} mesh is invalid: {}", args.family, e.what()));
  }
  // --faces is a target; the smallest and largest resolutions bound it.
  const auto target = static_cast<double>(args.options.target_faces);
  const auto faces = static_cast<double>(mesh.triangles.size());
  if (target > 0 && options_of(family).faces && std::abs(faces - target) > 0.1 * target) {
    print_warnings({fmt::format("--faces {}: the {} family's nearest mesh has {} faces",
                                args.options.target_faces, args.family, mesh.triangles.size())});
  }
  std::vector<std::string> warnings;
  write_output(
      args.output,
      [&](std::ostream& out) {
        warnings = write_mesh(out, format, mesh.positions, mesh.triangles);
      },
      args.force);
  print_warnings(warnings);
  return kExitOk;
}

}  // namespace

Command add_generate_command(CLI::App& parent) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* app = parent.add_subcommand(
      "generate", "Write a procedural test mesh (deterministic for a given seed)");
  std::string names;
  for (const Family f : all_families())
    names += fmt::format("{}{}", names.empty() ? "" : ", ", to_string(f));
  app->add_option("FAMILY", args->family, "Mesh family: " + names)->type_name("NAME");
  app->add_option("-o,--output", args->output,
                  "Output mesh (.obj .off .ply .stl), or '-' for stdout with --mesh-format")
      ->type_name("OUTPUT");
  add_force_flag(*app, args->force);
  add_mesh_format_option(*app, args->mesh_format);
  app->add_flag("--list", args->list, "List the families, one per line, and exit");
  args->json_option =
      app->add_flag("--json", args->json, "With --list: print the names as a JSON array");
  app->add_option("--seed", args->options.seed, "Random seed")
      ->type_name("S")
      ->check(non_negative_integer())
      ->capture_default_str();
  args->resolution_option =
      app->add_option(
             "--resolution", args->options.resolution,
             "First resolution: torus-knot rings, noisy-sphere geodesic frequency, thin-slab "
             "segments, cylinder vertex rings, planar-random points, hemisphere latitude "
             "rings, bumpy-torus major segments; 0 = family default")
          ->type_name("N")
          ->check(non_negative_integer())
          ->capture_default_str();
  args->resolution2_option =
      app->add_option(
             "--resolution2", args->options.resolution2,
             "Second resolution: torus-knot sides of the tube, cylinder sectors, bumpy-torus "
             "minor segments (other families have none); 0 = family default")
          ->type_name("M")
          ->check(non_negative_integer())
          ->capture_default_str();
  args->noise_option =
      app->add_option("--noise", args->options.noise,
                      "Random perturbation relative to the feature size; negative = family default")
          ->type_name("X")
          ->capture_default_str();
  args->faces_option =
      app->add_option("--faces", args->options.target_faces,
                      "Target number of faces; when > 0 it overrides the resolutions")
          ->type_name("N")
          ->check(non_negative_integer())
          ->capture_default_str();
  app->footer(
      "Exit status: 0 written; 1 internal error or the output could not be written; 2 "
      "unknown family, bad usage, refused output path, write-protected output without --force "
      "(nothing written).");
  return {app, [args] { return run_guarded([&] { return run_generate(*args); }); }};
}

}  // namespace delmesh::cli
