// delmesh generate: write one of the procedural meshes of generate.h.

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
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
  bool attributes = false;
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

constexpr TexturedFamily kTextured[] = {TexturedFamily::uv_sphere, TexturedFamily::uv_torus,
                                        TexturedFamily::cube};

// The textured family of that name, if it is one.
std::optional<TexturedFamily> textured_family(const std::string& name) {
  for (const TexturedFamily f : kTextured)
    if (name == to_string(f)) return f;
  return std::nullopt;
}

std::vector<std::string> all_names() {
  std::vector<std::string> names;
  for (const Family f : all_families()) names.emplace_back(to_string(f));
  for (const TexturedFamily f : kTextured) names.emplace_back(to_string(f));
  return names;
}

int run_generate(const GenerateArgs& args) {
  if (args.list) {
    if (!args.family.empty() || !args.output.empty())
      print_warnings(
          {"--list prints the family names and writes nothing: FAMILY and -o have "
           "no effect"});
    if (args.json) {
      std::cout << nlohmann::json(all_names()).dump() << '\n';
    } else {
      for (const std::string& name : all_names()) std::cout << name << '\n';
    }
    std::cout << std::flush;
    return kExitOk;
  }
  if (args.family.empty())
    throw UsageError("generate: missing FAMILY (see 'delmesh generate --list')");
  if (args.json_option->count() > 0) print_warnings({"--json has no effect without --list"});
  if (args.output.empty()) throw UsageError("generate: missing -o OUTPUT");
  const std::optional<TexturedFamily> textured = textured_family(args.family);
  if (textured && args.faces_option->count() > 0)
    throw UsageError(fmt::format("generate: --faces does not apply to the textured family {} "
                                 "(use --resolution and --resolution2)",
                                 args.family));
  // InputError lists the valid names (the textured ones are named here).
  Family family{};
  if (!textured) {
    try {
      family = family_from_string(args.family);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}; textured: uv-sphere, uv-torus, cube", e.what()));
    }
  }
  const MeshFormat format = check_output_path(args.output, {}, args.force, args.mesh_format);
  if (!textured) print_warnings(ignored_options(args, family));
  if (textured && args.attributes)
    print_warnings({fmt::format("--attributes has no effect on the textured family {} (it has "
                                "its own UVs, normals and colours)",
                                args.family)});
  if (textured == TexturedFamily::cube && args.resolution2_option->count() > 0)
    print_warnings({"--resolution2 has no effect on the cube family"});
  IndexedMesh mesh;
  MeshAttributes attributes;
  if (textured) {
    TexturedMesh t = generate_textured(*textured, args.options);
    mesh = std::move(t.mesh);
    attributes = std::move(t.attributes);
  } else {
    // A --noise the family ignores is only warned about (above), not checked.
    GenerateOptions o = args.options;
    if (!options_of(family).noise) o.noise = GenerateOptions{}.noise;
    mesh = generate(family, o);
    if (args.attributes) attributes = generate_attributes(mesh);
  }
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
  if (!textured && target > 0 && options_of(family).faces &&
      std::abs(faces - target) > 0.1 * target) {
    print_warnings({fmt::format("--faces {}: the {} family's nearest mesh has {} faces",
                                args.options.target_faces, args.family, mesh.triangles.size())});
  }
  std::vector<std::string> warnings;
  write_output(
      args.output,
      [&](std::ostream& out) {
        WriteOptions w;
        w.attributes = attributes.empty() ? nullptr : &attributes;
        warnings = write_mesh(out, format, mesh.positions, mesh.triangles, w);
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
  app->add_option("FAMILY", args->family,
                  "Mesh family: " + names +
                      "; textured (corner UVs with seams, vertex normals and colours; the "
                      "cube also has materials): uv-sphere, uv-torus, cube")
      ->type_name("NAME");
  app->add_flag("--attributes", args->attributes,
                "Also write vertex normals, vertex colours (uint8) and box-projection corner "
                "UVs (six charts, so seams where they meet), for trying attributes out");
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
      ->check(seed_integer())
      ->capture_default_str();
  args->resolution_option =
      app->add_option(
             "--resolution", args->options.resolution,
             "First resolution: torus-knot rings, noisy-sphere geodesic frequency, thin-slab "
             "segments, cylinder vertex rings, planar-random points, hemisphere latitude "
             "rings, bumpy-torus major segments, uv-sphere bands, uv-torus major segments, "
             "cube cells per side; 0 = family default")
          ->type_name("N")
          ->check(non_negative_integer())
          ->capture_default_str();
  args->resolution2_option =
      app->add_option(
             "--resolution2", args->options.resolution2,
             "Second resolution: torus-knot sides of the tube, cylinder sectors, bumpy-torus "
             "minor segments, uv-sphere sectors, uv-torus minor segments (other families have "
             "none); 0 = family default")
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
