// delmesh table: make (without writing) on several meshes and print one row
// per mesh in the columns of Table 1 (Section 5), as Markdown, CSV, JSON or
// JSON Lines.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/stats/surface_quality.h"
#include "make_report.h"

namespace delmesh::cli {
namespace {

struct TableArgs : MakeRunArgs {
  std::vector<std::string> meshes;
  std::string files_from;
  bool surface_report = false;
  std::string format = "md";
  bool no_error = false;
  bool measure_error = false;
  std::size_t error_samples = 0;
  bool quiet = false;
  bool drop_attributes = false;
  CLI::Option* split_rule_option = nullptr;
  CLI::Option* boundary_split_option = nullptr;
  CLI::Option* error_samples_option = nullptr;
};

std::string csv_header() {
  return "mesh,edges,swaps,swaps_pct,passes,exposed3,exposed4,exposed2,boundary_splits,"
         "feature_splits,min_before,min_after,max_before,max_after,small_before,small_after,"
         "large_before,large_after,vertices_added,seconds,hausdorff_pct,converged\n";
}

// RFC 4180: a field with a comma, a quote or a line break is quoted, its
// quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

std::string csv_row(const std::string& name, const MakeDelaunayReport& r, double seconds,
                    const std::optional<DistanceReport>& error) {
  const AngleStats& b = r.angles_before;
  const AngleStats& a = r.angles_after;
  return fmt::format(
      "{},{},{},{:.2f},{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},"
      "{:.3f},{:.3f},{},{},{},{}\n",
      csv_field(name), r.input.edges, r.swaps, percent(r.swaps, r.input.edges), r.passes,
      r.refined.exposed3, r.refined.exposed4, r.refined.exposed2, r.refined.boundary,
      r.refined.feature, b.min_deg, a.min_deg, b.max_deg, a.max_deg, b.pct_below_30, a.pct_below_30,
      b.pct_above_120, a.pct_above_120, r.vertices_added, format_seconds(seconds),
      error ? fmt::format("{:.5f}", error->hausdorff_pct) : std::string(),
      r.converged() ? "true" : "false");
}

// The Mesh cell of each row: the file name, or the path as given where two
// inputs in different folders share the name (a data set with one
// "mesh.obj" per folder), so that no two rows of different files look alike.
std::vector<std::string> row_names(const std::vector<std::string>& paths) {
  std::map<std::string, std::string> first_path;  // file name -> the first path with it
  std::map<std::string, bool> shared;             // file name -> held by two different paths
  std::vector<std::string> names;
  for (const std::string& path : paths) {
    names.push_back(std::filesystem::path(path).filename().string());
    const auto [it, added] = first_path.emplace(names.back(), path);
    if (!added && it->second != path) shared[names.back()] = true;
  }
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (shared.contains(names[i])) names[i] = paths[i];
  return names;
}

// --files-from: the paths in LIST ('-': stdin), one a line, or separated by
// NUL bytes where the text holds one (find -print0: names with a line break);
// for data sets whose names do not fit on one command line.
std::vector<std::string> paths_from(const std::string& list) {
  std::string text;
  if (list == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), {});
    if (std::cin.bad()) throw UsageError("--files-from -: cannot read standard input");
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(list, ec))
      throw UsageError(fmt::format("--files-from {}: cannot read: is a directory", list));
    std::ifstream in(list, std::ios::binary);
    if (!in)
      throw UsageError(fmt::format("--files-from {}: cannot open: {}", list, std::strerror(errno)));
    text.assign(std::istreambuf_iterator<char>(in), {});
    if (in.bad()) throw UsageError(fmt::format("--files-from {}: cannot read", list));
  }
  const char separator = text.find('\0') == std::string::npos ? '\n' : '\0';
  // A list saved by a Windows editor may start with a byte order mark.
  if (separator == '\n' && text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
  std::vector<std::string> paths;
  for (std::size_t p = 0; p < text.size();) {
    std::size_t q = text.find(separator, p);
    if (q == std::string::npos) q = text.size();
    std::string path = text.substr(p, q - p);
    if (separator == '\n' && !path.empty() && path.back() == '\r') path.pop_back();
    if (!path.empty()) paths.push_back(std::move(path));
    p = q + 1;
  }
  return paths;
}

// A reader's message starts with the path ("PATH: ..." or "PATH:LINE: ..."),
// which the skip line gives already: the rest, the line as "line LINE: ...".
std::string without_path(const std::string& message, const std::string& path) {
  if (!message.starts_with(path + ":")) return message;
  std::string rest = message.substr(path.size() + 1);
  const std::size_t digits = rest.find_first_not_of("0123456789");
  if (digits > 0 && digits != std::string::npos && rest.compare(digits, 2, ": ") == 0)
    return "line " + rest;
  return rest.starts_with(' ') ? rest.substr(1) : message;
}

int run_table(const TableArgs& args) {
  const MakeDelaunayOptions options = make_delaunay_options(args);
  const bool threshold_set = args.threshold_set();
  const ThreadAllowance allowance(args.threads);
  if (args.measure_error && args.no_error)
    throw UsageError("table: --measure-error and --no-error contradict each other; give one");
  std::vector<std::string> meshes = args.meshes;
  if (!args.files_from.empty()) {
    std::vector<std::string> listed = paths_from(args.files_from);
    if (listed.empty())
      throw UsageError(fmt::format("--files-from {}: names no mesh", args.files_from));
    meshes.insert(meshes.end(), listed.begin(), listed.end());
  }
  if (meshes.empty()) throw UsageError("table: no mesh; give MESH... or --files-from LIST");
  print_warnings(ignored_option_warnings(
      {args.split_rule_option->count() > 0, args.boundary_split_option->count() > 0,
       args.error_samples_option->count() > 0, args.no_prune},
      options, threshold_set, !args.no_error, "with --no-error"));

  std::string text =
      args.format == "md" ? table_header() : (args.format == "csv" ? csv_header() : "");
  json list = json::array();
  bool bad_input = false, internal_error = false;
  std::vector<std::string> skipped, unconverged;  // paths, for the closing summary
  // jsonl: each mesh's line goes out as soon as it is done, so that a run
  // over a data set that is interrupted keeps what it finished.
  const bool lines = args.format == "jsonl";
  // Each line in one write(2) where the system allows: a run killed between
  // two lines leaves only whole ones (a full disk can still cut the last).
  const auto put_line = [](const json& entry) {
    const std::string line = entry.dump(-1, ' ', false, json::error_handler_t::replace) + '\n';
    std::cout.flush();
    for (std::size_t done = 0; done < line.size();) {
      const ssize_t n = ::write(STDOUT_FILENO, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw IoError("cannot write to standard output");
      done += static_cast<std::size_t>(n);
    }
  };
  // "index" tells the lines apart where names do not (bytes that are not
  // UTF-8 are written as U+FFFD).
  const auto skip = [&](std::size_t index, const std::string& path, const char* kind,
                        const std::string& message) {
    print_error(fmt::format("{}: skipped: {}", path, without_path(message, path)));
    skipped.push_back(path);
    if (lines)
      put_line({{"mesh", path}, {"index", index}, {"skipped", kind}, {"message", message}});
  };
  const std::vector<std::string> names = row_names(meshes);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string& path = meshes[i];
    const std::string& name = names[i];
    const Stopwatch clock;
    try {
      // As make: the attributes kept unless dropped (seams then stay fixed,
      // which changes the run), so that the row is make's.
      LoadedMesh loaded =
          load_mesh(path, InputRule::validated,
                    args.drop_attributes ? AttributeUse::dropped : AttributeUse::kept);
      if (args.drop_attributes) loaded.attributes = {};
      Timings timings{loaded.seconds_read, loaded.seconds_build};
      std::vector<Vec3> input_positions;
      std::vector<Triangle> input_triangles;
      if (!args.no_error) {
        input_positions = loaded.positions.raw();
        input_triangles = loaded.mesh.triangles();
      }
      SurfaceQualityReport input_surface, output_surface;
      if (args.surface_report) input_surface = surface_quality(loaded.mesh, loaded.positions);
      StatisticsPasses statistics;  // the angle columns
      statistics.threads = options.threads;
      statistics.input(loaded.mesh, loaded.positions);
      // make's pass lines, for a mesh that takes long among quick ones.
      ProgressPrinter progress(!args.quiet, clock,
                               fmt::format("[{}/{}] {}: ", i + 1, meshes.size(), name));
      MakeDelaunayOptions run_options = options;
      run_options.progress_area = false;  // the lines do not show it
      if (!args.quiet)
        run_options.on_pass = [&progress](const PassProgress& p) { progress.on_pass(p); };
      const Stopwatch delaunay_clock;
      CarryReport carry;
      MakeDelaunayReport report =
          loaded.attributes.empty()
              ? make_delaunay(loaded.mesh, loaded.positions, run_options)
              : make_delaunay(loaded.mesh, loaded.positions, loaded.attributes, run_options,
                              &carry);
      timings.delaunay = delaunay_clock.seconds();
      print_warnings(carry.warnings);
      statistics.output(loaded.mesh, loaded.positions, report);
      timings.statistics = statistics.seconds;
      if (args.surface_report) output_surface = surface_quality(loaded.mesh, loaded.positions);
      std::optional<DistanceReport> error;
      if (!args.no_error) {
        const Stopwatch error_clock;
        error = mesh_distance(input_positions, input_triangles, loaded.positions.raw(),
                              loaded.mesh.triangles(), {.samples = args.error_samples});
        timings.error = error_clock.seconds();
      }
      if (!report.converged()) unconverged.push_back(path);
      if (!args.quiet) {
        std::cerr << fmt::format(
                         "[{}/{}] {}: {} edges, {} swaps, {} pass{}, {} vertices added, {}, "
                         "{:.2f} s\n",
                         i + 1, meshes.size(), name, report.input.edges, report.swaps,
                         report.passes, report.passes == 1 ? "" : "es", report.vertices_added,
                         to_string(report.status), clock.seconds())
                  << std::flush;
      }
      if (args.format == "md") {
        text += table_row(name, report, timings.delaunay, error);
      } else if (args.format == "csv") {
        text += csv_row(name, report, timings.delaunay, error);
      } else {
        json j = stats_json(path, {}, options, threshold_set, report, timings, clock.seconds(),
                            loaded.warnings);
        j.erase("output_path");
        if (args.surface_report)
          j["surface"] = surface_json(loaded.mesh, input_surface, output_surface);
        if (error) {
          j["error"] = error_json(*error);
          j["seconds"]["error"] = timings.error;
        }
        json entry = {{"mesh", path}};
        if (lines) entry["index"] = i;
        entry.update(j);
        if (lines) {
          put_line(entry);
        } else {
          list.push_back(std::move(entry));
        }
      }
    } catch (const IoError&) {
      throw;  // standard output failed: no later line would get there either
    } catch (const UsageError& e) {
      bad_input = true;
      skip(i, path, "bad_input", e.what());
    } catch (const InputError& e) {
      bad_input = true;
      skip(i, path, "bad_input", e.what());
    } catch (const std::exception& e) {
      // One mesh that fails otherwise (out of memory on a large one, an
      // internal error) does not take the rows of the others with it.
      internal_error = true;
      skip(i, path, "internal_error", fmt::format("internal error: {}", e.what()));
    }
  }
  if (args.format == "json") text = list.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
  // jsonl's lines are out already.
  std::cout << text << std::flush;
  // Among thousands of progress lines a skipped mesh's message scrolls away,
  // and the Markdown table has no column for convergence: one closing line
  // each says how many and which.
  const auto some = [](const std::vector<std::string>& paths) {
    constexpr std::size_t kNamed = 5;
    std::string out;
    for (std::size_t i = 0; i < std::min(paths.size(), kNamed); ++i)
      out += (i == 0 ? "" : ", ") + paths[i];
    if (paths.size() > kNamed) out += fmt::format(" and {} more", paths.size() - kNamed);
    return out;
  };
  if (!skipped.empty())
    print_error(fmt::format("{} of {} meshes skipped, not in the table: {}", skipped.size(),
                            meshes.size(), some(skipped)));
  if (!unconverged.empty())
    print_warnings({fmt::format("{} of {} meshes did not converge: {}", unconverged.size(),
                                meshes.size(), some(unconverged))});
  // Whatever the order of the meshes: an internal error outranks a skipped
  // mesh, which outranks one that did not converge.
  if (internal_error) return kExitInternal;
  if (bad_input) return kExitBadInput;
  return unconverged.empty() ? kExitOk : kExitNotConverged;
}

}  // namespace

Command add_table_command(CLI::App& parent) {
  auto args = std::make_shared<TableArgs>();
  CLI::App* app = parent.add_subcommand(
      "table",
      "Run make (without writing) on each mesh and print one row per mesh in the columns "
      "of the paper's Table 1, plus vertices added, seconds and the Metro-style error");
  app->add_option("MESH", args->meshes, "Meshes (.obj .off .ply .stl)")->type_name("PATH");
  app->add_option("--files-from", args->files_from,
                  "Also the meshes named in LIST ('-': stdin), one a line, or NUL-separated "
                  "(find -print0), after those given as MESH: for data sets too large for "
                  "one command line")
      ->check(not_empty())
      ->type_name("LIST");
  args->feature_threshold_option =
      app->add_option("--feature-threshold", args->feature_threshold,
                      "As for make: swap only at a normal dot product of at least T")
          ->check(not_empty())
          ->type_name("T");
  app->add_flag("--preserve-geometry", args->preserve_geometry,
                "As for make: keep the surface exactly (coplanar swaps and splits only)");
  app->add_flag("--surface-report", args->surface_report,
                "As for make: folded edges and self-intersections (JSON format only: 'surface')");
  args->split_rule_option =
      app->add_option("--split-rule", args->split_rule, "As for make: 'lens' (default) or 'shell'")
          ->check(CLI::IsMember({"lens", "shell"}))
          ->type_name("RULE");
  app->add_flag("--no-prune", args->no_prune, "As for make: keep every added vertex");
  app->add_flag("--drop-attributes", args->drop_attributes,
                "As for make: run without the input's attributes (by default they are kept, as "
                "make keeps them: seams are then never swapped, which changes the row)");
  args->boundary_split_option = add_boundary_split_option(*app, args->boundary_split);
  app->add_option("--boundary", args->boundary, "As for make: 'split' (default) or 'keep'")
      ->check(CLI::IsMember({"split", "keep"}))
      ->type_name("MODE");
  app->add_option("--max-passes", args->max_passes, "As for make")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  app->add_option("--max-operations", args->max_operations, "As for make; 0 = automatic")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  app->add_option("--tolerance", args->tolerance, "As for make (with --preserve-geometry)")
      ->check(not_empty())
      ->type_name("D");
  app->add_option("--max-vertices", args->max_vertices, "As for make; 0 = automatic")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  add_threads_option(*app, args->threads);
  app->add_option("--format", args->format,
                  "md (Markdown table, default), csv, json (a list with one object per mesh: "
                  "'mesh' and the keys of make --stats), or jsonl (JSON Lines: the same "
                  "objects with 'index', the mesh's place from 0, one a line, each written as "
                  "soon as its mesh is done, and for a skipped mesh 'mesh', 'index', 'skipped' "
                  "(bad_input or internal_error) and 'message'); md, csv and json are written "
                  "at the end")
      ->check(CLI::IsMember({"md", "csv", "json", "jsonl"}));
  app->add_flag("--no-error", args->no_error, "Skip the geometric error (faster)");
  app->add_flag("--measure-error", args->measure_error,
                "Measure the error (the default; accepted so that make's options can be passed "
                "as they are)");
  args->error_samples_option =
      add_error_samples_option(*app, args->error_samples, "Area samples per mesh for the error");
  app->add_flag("-q,--quiet", args->quiet, "No progress line per mesh (errors are still printed)");
  app->footer(
      "The Mesh column (md, csv) is the file name, or the path as given where inputs in "
      "different folders share a name. A progress line per mesh goes to stderr (not with "
      "--quiet; and make's pass lines for a mesh that runs over a second); at the end, with "
      "--quiet too, a line counts and names the meshes skipped and one those that did not "
      "converge. Exit status: 1 an internal error, on a mesh (out of "
      "memory, say: it is skipped, the others are still reported) or in writing the table; "
      "else 2 a mesh could not be read or is invalid (it is skipped too), whatever the others "
      "did; else 3 a mesh did not converge; else 0.");
  return {app, [args] { return run_guarded([&] { return run_table(*args); }); }};
}

}  // namespace delmesh::cli
