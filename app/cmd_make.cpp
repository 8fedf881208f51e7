// delmesh make: read -> HalfedgeMesh::from_triangles -> make_delaunay -> write,
// with progress, a summary, optional JSON statistics and a Table 1 row.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/generate/generate.h"
#include "delmesh/stats/angle_stats.h"
#include "delmesh/stats/distance.h"
#include "delmesh/stats/surface_quality.h"
#include "make_report.h"
#include "repair_report.h"

namespace delmesh::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kDemoOutput = "delmesh-demo.obj";

struct MakeArgs : MakeRunArgs {
  std::string input;
  std::string output;
  std::string stats;
  std::string provenance;
  bool quiet = false;
  bool table = false;
  bool measure_error = false;
  std::size_t error_samples = 0;
  bool surface_report = false;
  bool force = false;
  bool drop_attributes = false;
  bool repair = false;
  RepairOptions repair_options;
  std::vector<CLI::Option*> repair_option_list;  // meaningful with --repair only
  std::string mesh_format;
  CLI::Option* split_rule_option = nullptr;
  CLI::Option* boundary_split_option = nullptr;
  CLI::Option* error_samples_option = nullptr;
};

// What stopped a split_not_representable run, from the report's reason and
// the edge as it is in the output: the edge is short only when its length is
// a few ulps of its coordinates (a TetRefine crossing near one end of a 0.25
// edge was once blamed on "an edge a few ulps long").
std::string unsplittable_message(const MakeDelaunayReport& report, const Positions& positions) {
  const auto& pos = positions.raw();
  const Vec3& a = pos[report.unsplittable[0].idx()];
  const Vec3& b = pos[report.unsplittable[1].idx()];
  double largest = 0.0;
  for (const Vec3& p : pos) largest = std::max(largest, p.cwiseAbs().maxCoeff());
  const double length = (b - a).stableNorm();
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  const double up = std::nextafter(scale, std::numeric_limits<double>::infinity());
  const double ulp = std::isfinite(up) ? up - scale : scale - std::nextafter(scale, 0.0);
  const double ulps = length / ulp;
  std::string hint;
  if (ulps <= 1024)
    hint = fmt::format(" (the edge is only {:.3g} ulps of its coordinates long)", ulps);
  else if (!std::isfinite(length) || largest > 0x1p53 * length)
    hint = " (coordinates of too many orders of magnitude for one mesh)";
  const char* what = "";
  switch (report.unsplittable_reason) {
    case UnsplittableReason::not_finite:
      what = "its split point is not finite";
      break;
    case UnsplittableReason::on_endpoint:
      what = "its split point rounds onto one of its endpoints";
      if (hint.empty()) hint = " (the point lies within rounding of that end)";
      break;
    case UnsplittableReason::zero_area_face:
      what =
          "its split point rounds onto the line through an endpoint and the opposite vertex "
          "of a face beside it, which would leave a face of zero area";
      if (hint.empty()) hint = " (that face is flat or nearly flat)";
      break;
    case UnsplittableReason::rule_rounded:
      what =
          "the point its split rule chose rounds more than 1/1024 of the edge's length away, "
          "where the rule's bounds no longer hold";
      break;
    case UnsplittableReason::rounded_output:
      what =
          "split points rounded when scaled back to the mesh's own (subnormal) coordinates and "
          "left it not locally Delaunay";
      break;
    case UnsplittableReason::none:
      what = "its split point is not usable";
      break;
  }
  return fmt::format(
      "the edge between vertices {} and {} (counting from 0; {} long, the largest coordinate "
      "{:.3g}) cannot be split in double precision: {}{}",
      report.unsplittable[0].idx(), report.unsplittable[1].idx(),
      std::isfinite(length) ? fmt::format("{:.3g}", length) : "beyond the double range", largest,
      what, hint);
}

int run_make(const MakeArgs& args) {
  const Stopwatch clock;
  const bool demo = args.input.empty();
  if (!demo && args.output.empty()) {
    throw UsageError(
        "make: missing -o OUTPUT (only the demo, 'delmesh make' without INPUT, "
        "has a default output)");
  }
  const fs::path output = args.output.empty() ? fs::path(kDemoOutput) : fs::path(args.output);
  const std::vector<fs::path> inputs =
      demo ? std::vector<fs::path>{} : std::vector{fs::path(args.input)};
  if (!demo) (void)format_from_path(args.input);
  const MeshFormat output_format = check_output_path(output, inputs, args.force, args.mesh_format);
  const bool stats_to_stdout = is_stdout(args.stats);
  if (!args.stats.empty())
    check_plain_output_path(args.stats,
                            {"--stats", "make writes its statistics as JSON", {".json"}}, inputs,
                            {output}, args.force);
  if (!args.provenance.empty())
    check_plain_output_path(args.provenance,
                            {"--provenance", "make writes the provenance as JSON", {".json"}},
                            inputs, {output, args.stats}, args.force);

  MakeDelaunayOptions options = make_delaunay_options(args);
  const ThreadAllowance allowance(args.threads);
  options.record_provenance = !args.provenance.empty();
  // Printed before the work starts; the stats list them too.
  std::vector<std::string> usage_warnings = ignored_option_warnings(
      {args.split_rule_option->count() > 0, args.boundary_split_option->count() > 0,
       args.error_samples_option->count() > 0, args.no_prune},
      options, args.threshold_set(), args.measure_error, "without --measure-error");
  for (std::string& w : repair_option_warnings(args.repair_option_list, args.repair))
    usage_warnings.push_back(std::move(w));
  print_warnings(usage_warnings);
  ProgressPrinter progress(!args.quiet, clock);
  // The lines do not show the area: the swaps need not compute it.
  options.progress_area = false;
  if (!args.quiet) options.on_pass = [&progress](const PassProgress& p) { progress.on_pass(p); };

  Timings timings;
  LoadedMesh loaded;
  if (demo) {
    const Stopwatch generate_clock;
    const IndexedMesh generated = generate(Family::torus_knot);
    timings.read = generate_clock.seconds();
    const Stopwatch build_clock;
    try {
      loaded.mesh = HalfedgeMesh::from_triangles(generated.positions.size(), generated.triangles);
    } catch (const TopologyError& e) {  // a generator bug, not bad input
      throw std::runtime_error(fmt::format("the demo mesh is invalid: {}", e.what()));
    }
    loaded.positions = Positions(generated.positions);
    timings.build = build_clock.seconds();
  } else {
    loaded = load_mesh(args.input, InputRule::validated, AttributeUse::kept,
                       {.options = args.repair ? &args.repair_options : nullptr,
                        .hint = "`delmesh make --repair` fixes this"});
    if (loaded.repair && !args.quiet)
      std::cerr << fmt::format("delmesh: {}\n", repair_summary(*loaded.repair)) << std::flush;
    timings.read = loaded.seconds_read;
    timings.build = loaded.seconds_build;
  }
  std::vector<std::string> warnings = usage_warnings;
  warnings.insert(warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
  // STL stores floats: a coordinate beyond their range cannot be written, so
  // say so before the work (the writer would refuse it after).
  if (output_format == MeshFormat::stl) {
    for (std::size_t i = 0; i < loaded.positions.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (const double x = loaded.positions.raw()[i][k]; !std::isfinite(static_cast<float>(x)))
          throw InputError(fmt::format(
              "cannot write STL: coordinate {} of vertex {} is outside the float range", x, i));
  }

  // --measure-error compares against the input surface, so keep a copy.
  std::vector<Vec3> input_positions;
  std::vector<Triangle> input_triangles;
  if (args.measure_error) {
    input_positions = loaded.positions.raw();
    input_triangles = loaded.mesh.triangles();
  }

  // --surface-report: self-intersections of the input before it is changed.
  SurfaceQualityReport input_surface, output_surface;
  double surface_seconds = 0.0;
  if (args.surface_report) {
    const Stopwatch surface_clock;
    input_surface = surface_quality(loaded.mesh, loaded.positions);
    surface_seconds += surface_clock.seconds();
  }

  // Attributes are carried unless dropped: seams become fixed edges, added
  // vertices get values interpolated where they lie.
  MeshAttributes& attributes = loaded.attributes;
  const std::vector<std::string> attribute_names = attribute_phrases(attributes);
  if (args.drop_attributes && !attributes.empty()) {
    warnings.push_back(
        fmt::format("--drop-attributes: not written: {}", fmt::join(attribute_names, ", ")));
    print_warnings({warnings.back()});
    std::vector<std::string> comments = std::move(attributes.comments);  // no attribute
    attributes = {};
    attributes.comments = std::move(comments);
  }
  CarryReport carry;

  // Only the statistics file and the Table 1 row have them.
  const bool want_statistics = !args.stats.empty() || demo || args.table;
  StatisticsPasses statistics;
  statistics.threads = options.threads;
  if (want_statistics) statistics.input(loaded.mesh, loaded.positions);

  const Stopwatch delaunay_clock;
  MakeDelaunayReport report;
  try {
    report = attributes.empty()
                 ? make_delaunay(loaded.mesh, loaded.positions, options)
                 : make_delaunay(loaded.mesh, loaded.positions, attributes, options, &carry);
  } catch (const InputError& e) {  // validate_input (the demo mesh is not loaded)
    throw InputError(fmt::format("{}: {}", demo ? std::string("demo mesh") : args.input, e.what()));
  }
  timings.delaunay = delaunay_clock.seconds();
  if (want_statistics) statistics.output(loaded.mesh, loaded.positions, report);
  timings.statistics = statistics.seconds;
  print_warnings(carry.warnings);
  warnings.insert(warnings.end(), carry.warnings.begin(), carry.warnings.end());

  // STL keeps only float coordinates, so check what was actually written:
  // the rounded mesh may no longer be Delaunay, and two vertices rounded to
  // one float point are welded by readers (often into a non-manifold mesh).
  bool output_delaunay = report.converged();
  std::size_t rounded_failures = 0, rounded_merged = 0;
  if (output_delaunay && output_format == MeshFormat::stl) {
    Positions rounded = loaded.positions;
    for (Vec3& p : rounded.raw()) p = p.cast<float>().cast<double>();
    rounded_merged = stl_welded_vertices(loaded.positions.raw(), loaded.mesh.triangles()).merged;
    const CheckReport rc = check_delaunay(loaded.mesh, rounded, options.boundary);
    output_delaunay = rc.is_delaunay && rounded_merged == 0;
    rounded_failures = rc.nld_interior_edges +
                       (options.boundary == BoundaryMode::split ? rc.obtuse_boundary_edges : 0);
  }

  // Only --boundary keep leaves any (split mode converges without them).
  const std::size_t obtuse_kept = options.boundary == BoundaryMode::keep
                                      ? obtuse_boundary_edges(loaded.mesh, loaded.positions)
                                      : 0;

  std::optional<DistanceReport> error;
  if (args.measure_error) {
    // Seconds on large meshes: say so before, not only after.
    const std::size_t faces = input_triangles.size() + loaded.mesh.num_faces();
    if (!args.quiet && faces >= 200'000)
      std::cerr << fmt::format("delmesh: measuring the geometric error ({} + {} faces)...\n",
                               input_triangles.size(), loaded.mesh.num_faces())
                << std::flush;
    const Stopwatch error_clock;
    error = mesh_distance(input_positions, input_triangles, loaded.positions.raw(),
                          loaded.mesh.triangles(), {.samples = args.error_samples});
    timings.error = error_clock.seconds();
    if (!args.quiet) std::cerr << error_summary(*error, timings.error) << std::flush;
  }

  if (args.surface_report) {
    const Stopwatch surface_clock;
    output_surface = surface_quality(loaded.mesh, loaded.positions);
    surface_seconds += surface_clock.seconds();
    if (!args.quiet) std::cerr << surface_summary(input_surface, output_surface) << std::flush;
  }

  // Written once everything else is computed, so that a run stopped during
  // the error measurement or the surface report leaves no output behind.
  const Stopwatch write_clock;
  std::vector<std::string> write_warnings;
  write_output(
      output.string(),
      [&](std::ostream& out) {
        WriteOptions write_options;
        write_options.attributes =
            attributes.empty() && attributes.comments.empty() ? nullptr : &attributes;
        write_warnings =
            write_mesh(out, output_format, loaded.mesh, loaded.positions.raw(), write_options);
      },
      args.force);
  timings.write = write_clock.seconds();
  print_warnings(write_warnings);
  warnings.insert(warnings.end(), write_warnings.begin(), write_warnings.end());

  if (!args.stats.empty()) {
    json j = stats_json(args.input, output, options, args.threshold_set(), report, timings,
                        clock.seconds(), warnings);
    j["output_delaunay"] = output_delaunay;  // as `check --boundary MODE` of the run
    j["obtuse_boundary_edges_kept"] = obtuse_kept;
    if (loaded.repair) j["repair"] = repair_json(*loaded.repair, false);
    j["attributes"] = {{"input", attribute_names},
                       {"carried", !attributes.empty()},
                       {"seam_edges", carry.seam_edges},
                       {"renormalised", carry.renormalised},
                       {"clamped", carry.clamped}};
    if (error) {
      j["error"] = error_json(*error);
      j["seconds"]["error"] = timings.error;
    }
    if (args.surface_report) {
      j["surface"] = surface_json(loaded.mesh, input_surface, output_surface);
      j["seconds"]["surface"] = surface_seconds;
    }
    const std::string text = j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
    write_after(fmt::format("the mesh WAS written to {}; the statistics were not", output.string()),
                [&] { write_text(args.stats, text, args.force); });
  }

  if (!args.provenance.empty()) {
    const std::string text = provenance_json(report);
    // Everything written before it, so that the message is whole.
    const std::string written =
        args.stats.empty()
            ? fmt::format("the mesh WAS written to {}", output.string())
            : fmt::format("the mesh WAS written to {} and the statistics to {}", output.string(),
                          is_stdout(args.stats) ? std::string("standard output") : args.stats);
    write_after(written + "; the provenance was not",
                [&] { write_text(args.provenance, text, args.force); });
  }

  if (demo || args.table) {
    const std::string name =
        demo ? std::string("torus-knot (demo)") : fs::path(args.input).filename().string();
    const std::string text = table_header() + table_row(name, report, timings.delaunay, error);
    // Keep stdout pure JSON (or mesh) when the statistics (or the mesh) go there.
    (stats_to_stdout || is_stdout(args.provenance) || is_stdout(output.string()) ? std::cerr
                                                                                 : std::cout)
        << text << std::flush;
  }

  if (report.status == MakeDelaunayStatus::max_vertices_reached) {
    const std::string grew =
        report.input.vertices >= report.max_vertices
            ? fmt::format(
                  "the input already has {} vertices, at or above the --max-vertices "
                  "bound {}, so no split could be made",
                  report.input.vertices, report.max_vertices)
            : fmt::format(
                  "the mesh grew to {} vertices, the --max-vertices bound (the input had "
                  "{}), after {} swaps and {} refinements: the refinement was not going "
                  "to end soon",
                  report.output.vertices, report.input.vertices, report.swaps,
                  report.refined.total());
    print_error(fmt::format(
        "stopped: {}; {} edges are still not locally Delaunay; the output {} was written anyway",
        grew, report.nld_edges_remaining, output.string()));
    return kExitNotConverged;
  }
  if (!report.converged()) {
    std::string why;
    if (report.status == MakeDelaunayStatus::split_not_representable)
      why = "; " + unsplittable_message(report, loaded.positions);
    print_error(fmt::format(
        "not converged ({} after {} pass{}, {} swaps, {} refinements): {} edges are still not "
        "locally Delaunay{}; the output {} was written anyway",
        to_string(report.status), report.passes, report.passes == 1 ? "" : "es", report.swaps,
        report.refined.total(), report.nld_edges_remaining, why, output.string()));
    return kExitNotConverged;
  }
  if (!output_delaunay) {
    std::vector<std::string> what;
    if (rounded_merged > 0)
      what.push_back(
          fmt::format("merged {} vertices with others (readers weld them, so the file "
                      "holds a different mesh)",
                      rounded_merged));
    if (rounded_failures > 0)
      what.push_back(fmt::format("made {} edges not locally Delaunay", rounded_failures));
    print_error(fmt::format(
        "the algorithm converged, but in {} rounding to STL's float coordinates {}; write .obj, "
        ".off or .ply for an exact Delaunay mesh",
        output.string(), fmt::join(what, " and ")));
    return kExitNotConverged;
  }
  if (!args.quiet) {
    std::cerr << fmt::format(
                     "delmesh: {} after {} pass{}: {} swaps ({:.1f}% of {} edges), {} "
                     "refinements, {} -> {} vertices; wrote {} ({:.2f} s)\n",
                     delaunay_verdict(options.boundary, obtuse_kept), report.passes,
                     report.passes == 1 ? "" : "es", report.swaps,
                     percent(report.swaps, report.input.edges), report.input.edges,
                     report.refined.total(), report.input.vertices, report.output.vertices,
                     is_stdout(output.string()) ? std::string("the mesh to standard output")
                                                : output.string(),
                     clock.seconds())
              << std::flush;
    if (options.tolerance > 0) {
      std::cerr << fmt::format(
                       "delmesh: {} of the swaps moved the surface, by at most {:.3g} of the "
                       "bounding-box diagonal (--tolerance {:g})\n",
                       report.surface_swaps, report.surface_error_bound, options.tolerance)
                << std::flush;
    }
  }
  return kExitOk;
}

}  // namespace

Command add_make_command(CLI::App& parent) {
  auto args = std::make_shared<MakeArgs>();
  CLI::App* app = parent.add_subcommand(
      "make",
      "Turn a manifold triangle mesh into a Delaunay mesh (Algorithm 1: swaps, TetRefine, "
      "boundary splits). Without INPUT: run the built-in demo (a coarse torus knot).");
  app->add_option("INPUT", args->input,
                  "Input mesh (.obj .off .ply .stl). Omit it to run the demo, which writes "
                  "delmesh-demo.obj (or -o) and prints a Table 1 row")
      ->type_name("PATH");
  app->add_option("-o,--output", args->output,
                  "Output mesh; the format follows the extension (or --mesh-format; '-' for "
                  "stdout needs it). Required unless running the "
                  "demo. Must not be the input. Its folder must exist (else exit 2 before any "
                  "work); a regular file is written atomically (temporary file + rename), so a "
                  "failed write (exit 1) leaves no partial file; a device, FIFO or socket (or a "
                  "link to one) is written in place; a directory, dangling link or link loop is "
                  "refused, and a write-protected file without --force (exit 2)")
      ->type_name("OUTPUT");
  app->add_option("--stats", args->stats,
                  "Write statistics as JSON to FILE (as -o is written; a mesh's extension is "
                  "refused), or to stdout with '-'. "
                  "Written after the mesh: if this fails, exit 1 and the message says the mesh "
                  "was written")
      ->check(non_empty_path())
      ->type_name("FILE|-");
  app->add_option("--provenance", args->provenance,
                  "Write where each added vertex lies as a JSON array to FILE (as --stats is "
                  "written), or to stdout with '-': one object per vertex, {\"vertex\": its "
                  "index in the output, \"kind\": tetrefine|boundary|feature|preserve, and "
                  "\"face\": input face, \"barycentric\": [b0, b1, b2], or \"edge\": [a, b] "
                  "(input vertices), \"t\", or \"output_edge\": [p, q] (output vertices: the "
                  "edge split where the surface had moved; earlier in the array), \"t\"}. "
                  "Written after the mesh and the statistics")
      ->check(non_empty_path())
      ->type_name("FILE|-");
  args->feature_threshold_option =
      app->add_option(
             "--feature-threshold", args->feature_threshold,
             "Feature preservation (Section 5): swap an NLD edge only where its face "
             "normals have a dot product of at least T (e.g. 0.9) or its four vertices "
             "are coplanar; split the others as --preserve-geometry does. Terminates "
             "for every T: after 10 x input edges + 1000 surface-moving swaps only planar ones "
             "remain. T > 1: never move the surface. Default: off")
          ->check(not_empty())
          ->type_name("T");
  app->add_flag("--drop-attributes", args->drop_attributes,
                "Write the output without the input's attributes (normals, colours, texture "
                "coordinates, other vertex properties, materials). By default they are kept: "
                "input vertices keep their values, an added vertex gets the input's values "
                "interpolated where it lies (normals renormalised, colours clamped), and an "
                "edge whose two sides carry different corner values or materials (a seam) is "
                "never swapped, only split, so texture layouts stay valid (this makes the run "
                "use the geometry-preserving refinement's machinery; docs/design.md)");
  app->add_flag("--repair", args->repair,
                "Repair the input first, as `delmesh repair` does (polygons, duplicates, "
                "zero-area faces, non-manifold edges and vertices, orientation); the statistics "
                "then have a \"repair\" object. Without it, such an input is refused (exit 2)");
  args->repair_option_list = add_repair_options(*app, args->repair_options, true);
  app->add_flag("--preserve-geometry", args->preserve_geometry,
                "Keep the surface exactly: swap only edges whose four vertices are exactly "
                "coplanar, split every other NLD edge (creases) and obtuse boundary edge on "
                "itself; always terminates (docs/design.md). Sets mode to preserve-geometry");
  args->split_rule_option =
      app->add_option("--split-rule", args->split_rule,
                      "Split point on a crease or boundary edge (with --preserve-geometry or "
                      "--feature-threshold): 'lens' (default: inside the region that makes both "
                      "halves Delaunay, on a power-of-two shell where possible) or 'shell' "
                      "(power-of-two shells and midpoints only)")
          ->check(CLI::IsMember({"lens", "shell"}))
          ->type_name("RULE");
  app->add_flag("--no-prune", args->no_prune,
                "With --preserve-geometry and the lens rule: keep every vertex the splits added. "
                "By default, an added vertex whose removal leaves every edge locally Delaunay "
                "is removed at the end (counted in vertices_removed)");
  args->boundary_split_option = add_boundary_split_option(*app, args->boundary_split);
  app->add_option("--boundary", args->boundary,
                  "Obtuse boundary edges: 'split' them (default; where, see --boundary-split) or "
                  "'keep' them (only interior edges are made locally Delaunay)")
      ->check(CLI::IsMember({"split", "keep"}))
      ->type_name("MODE");
  app->add_option("--max-passes", args->max_passes,
                  "Give up (exit 3) after N outer passes of Algorithm 1")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  app->add_option("--max-operations", args->max_operations,
                  "Give up (exit 3) after N swaps plus splits; 0 = 1000000 + 50 x input edges")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  app->add_option("--tolerance", args->tolerance,
                  "With --preserve-geometry: let the surface move by at most D (a fraction of "
                  "the bounding-box diagonal): an NLD crease is swapped where a bound on the "
                  "output's Hausdorff distance to the input stays within D, split otherwise; "
                  "0 (default) keeps the surface exactly. For noisy, nearly flat regions")
      ->check(not_empty())
      ->type_name("D")
      ->capture_default_str();
  app->add_option("--max-vertices", args->max_vertices,
                  "Give up (exit 3) once the mesh has N vertices (no split passes it); 0 = 16 x "
                  "input vertices + 10000")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  add_threads_option(*app, args->threads);
  add_force_flag(*app, args->force);
  add_mesh_format_option(*app, args->mesh_format);
  app->add_flag("-q,--quiet", args->quiet,
                "No progress lines and no summary (warnings and errors are still printed)");
  app->add_flag("--measure-error", args->measure_error,
                "Measure the geometric error against the input, Metro-style (symmetric Hausdorff, "
                "mean and RMS distance in % of the input's bounding-box diagonal): adds 'error' to "
                "the stats, fills the Error column of --table and prints a line on stderr (not "
                "with --quiet; announced first on meshes over 200 000 faces)");
  args->error_samples_option =
      add_error_samples_option(*app, args->error_samples,
                               "With --measure-error: area samples per mesh")
          ->capture_default_str();
  app->add_flag("--surface-report", args->surface_report,
                "Report where the swaps changed the surface: folded edges (adjacent faces whose "
                "normals differ by more than 90 degrees) in the input and the output, and pairs "
                "of self-intersecting faces in each (exact, CGAL); adds 'surface' to the stats "
                "and prints one line on stderr (not with --quiet)");
  app->add_flag("--table", args->table,
                "Print a Markdown row in the columns of Table 1 on stdout (always on for the "
                "demo; on stderr when --stats -); its Seconds are the algorithm's "
                "(seconds.delaunay), as in 'delmesh table'");
  app->footer(
      "Progress (one line per pass, and one a second inside a long pass, once the run takes "
      "over a second) and a summary go to stderr.\n"
      "Exit status: 0 converged (the output is a Delaunay mesh; with --boundary keep, every "
      "interior edge is locally Delaunay: check it with 'check --boundary keep'); 1 internal error "
      "or an output could not be written (if the statistics fail after the mesh, the message "
      "says the mesh was written); 2 bad input or usage, nothing written (unreadable or "
      "malformed input, non-manifold mesh, unknown extension, output == input, missing output "
      "folder, a directory, dangling link or link loop as output, a write-protected output "
      "without --force); 3 "
      "the output is not a Delaunay mesh: not converged within the limits (--max-passes, "
      "--max-operations, --max-vertices), an edge whose split point double precision cannot "
      "hold (status split_not_representable: the message says why), or "
      "(.stl output) rounding to float broke it or merged vertices; the output and statistics are "
      "still written.");
  return {app, [args] { return run_guarded([&] { return run_make(*args); }); }};
}

}  // namespace delmesh::cli
