// delmesh distance: the geometric error between two meshes as Metro measures
// it (mesh_distance): one-sided maxima, means and RMS in both directions, and
// the Hausdorff distance, printed as text or JSON.

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/stats/distance.h"

namespace delmesh::cli {

namespace {

using json = nlohmann::ordered_json;  // keys in a readable order

constexpr std::size_t kMaxSamples = 1000000000;

struct DistanceArgs {
  std::string a;
  std::string b;
  std::size_t samples = DistanceOptions{}.samples;
  std::uint64_t seed = DistanceOptions{}.seed;
  bool json = false;
};

std::string one_sided_text(const OneSidedDistance& d) {
  return fmt::format(
      "max {:.6g}, mean {:.6g}, rms {:.6g} ({} samples: {} vertex, {} edge, {} face)", d.max,
      d.mean, d.rms, d.samples, d.vertex_samples, d.edge_samples, d.face_samples);
}

int run_distance(const DistanceArgs& args) {
  // Lenient: zero-area faces are sampled as segments or points (mesh_distance).
  const LoadedMesh a = load_mesh(args.a, InputRule::lenient);
  const LoadedMesh b = load_mesh(args.b, InputRule::lenient);
  const DistanceReport r = mesh_distance(a.mesh, a.positions, b.mesh, b.positions,
                                         {.samples = args.samples, .seed = args.seed});

  // A's box has no diagonal (every vertex one point): no percentage.
  const bool relative = r.bbox_diagonal > 0.0;
  const auto pct = [&](double x) { return relative ? json(x) : json(nullptr); };
  if (args.json) {
    const json j = {{"a", args.a},
                    {"b", args.b},
                    {"forward", r.forward.max},
                    {"backward", r.backward.max},
                    {"hausdorff", r.hausdorff},
                    {"hausdorff_pct", pct(r.hausdorff_pct)},
                    {"mean", r.mean},
                    {"rms", r.rms},
                    {"mean_pct", pct(r.mean_pct)},
                    {"rms_pct", pct(r.rms_pct)},
                    {"samples", r.forward.samples + r.backward.samples},
                    {"forward_mean", r.forward.mean},
                    {"forward_rms", r.forward.rms},
                    {"forward_samples", r.forward.samples},
                    {"backward_mean", r.backward.mean},
                    {"backward_rms", r.backward.rms},
                    {"backward_samples", r.backward.samples},
                    {"bbox_diagonal", r.bbox_diagonal},
                    {"seed", args.seed},
                    {"seconds", r.seconds}};
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else {
    const auto text = [&](double x) {
      return relative ? fmt::format("{:.6g} %", x) : std::string("n/a");
    };
    std::cout << fmt::format(
                     "A: {} ({} vertices, {} faces)\n"
                     "B: {} ({} vertices, {} faces)\n"
                     "  forward  (A -> B): {}\n"
                     "  backward (B -> A): {}\n"
                     "  Hausdorff distance: {:.6g} ({} of A's bounding box diagonal {:.6g})\n"
                     "  both directions: mean {:.6g} ({}), rms {:.6g} ({})\n"
                     "  {:.3f} s\n",
                     args.a, a.mesh.num_vertices(), a.mesh.num_faces(), args.b,
                     b.mesh.num_vertices(), b.mesh.num_faces(), one_sided_text(r.forward),
                     one_sided_text(r.backward), r.hausdorff, text(r.hausdorff_pct),
                     r.bbox_diagonal, r.mean, text(r.mean_pct), r.rms, text(r.rms_pct), r.seconds)
              << std::flush;
  }
  return kExitOk;
}

}  // namespace

Command add_distance_command(CLI::App& parent) {
  auto args = std::make_shared<DistanceArgs>();
  CLI::App* app = parent.add_subcommand(
      "distance",
      "Geometric error between meshes A and B as Metro measures it: sample each surface "
      "(vertices, edges, area-uniform face points) and find each sample's closest point on "
      "the other surface; report the largest, mean and RMS distance both ways and the "
      "Hausdorff distance, also in % of A's bounding box diagonal");
  app->add_option("A", args->a, "First mesh (.obj .off .ply .stl); percentages refer to it")
      ->type_name("PATH")
      ->required();
  app->add_option("B", args->b, "Second mesh (.obj .off .ply .stl)")->type_name("PATH")->required();
  app->add_option("--samples", args->samples,
                  "Face samples per mesh; 0 (default) = automatic: 10 per face, at least 10^5, "
                  "at most 10^7. Vertex and edge samples come on top")
      ->check(CLI::Range(std::size_t{0}, kMaxSamples))
      ->type_name("N");
  app->add_option("--seed", args->seed, "Seed of the sampling (default 1); same seed, same result")
      ->type_name("S")
      ->check(seed_integer());
  app->add_flag("--json", args->json,
                "Print JSON on stdout: forward, backward (one-sided maxima), hausdorff, "
                "hausdorff_pct, mean, rms (over the samples of both directions), mean_pct, "
                "rms_pct, samples (both directions), forward_mean, forward_rms, "
                "forward_samples, backward_mean, backward_rms, backward_samples, bbox_diagonal "
                "(of A), seed, seconds, a, b. Distances in the meshes' units, percentages of "
                "A's bounding box diagonal (null when A's vertices are one point)");
  app->footer(
      "Exit status: 0 measured; 1 internal error; 2 unreadable or invalid input (malformed "
      "file, non-manifold or inconsistently oriented mesh) or bad usage.");
  return {app, [args] { return run_guarded([&] { return run_distance(*args); }); }};
}

}  // namespace delmesh::cli
