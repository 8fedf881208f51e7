// delmesh report: one self-contained HTML page with the input and the output
// in 3D (three.js, bundled at build time by web/build.mjs), their NLD edges,
// added vertices, folds, self-intersections and Voronoi cells, the angle
// histograms, the Table 1 row and the statistics.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "commands.h"
#include "common.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/stats/distance.h"
#include "make_report.h"
#include "repair_report.h"
#include "report_page.h"

namespace delmesh::cli {

namespace {

namespace fs = std::filesystem;

// Above this many output faces the Voronoi cells are left out: their
// polylines would be most of the page (about 100 bytes a face: 10 of the
// 18 MB of a 10^5-face run's page).
constexpr std::size_t kMaxVoronoiFaces = 50000;

struct ReportArgs : MakeRunArgs {
  std::string input;
  std::string output_mesh;
  std::string html;
  std::size_t max_faces = 2000000;
  bool json = false;
  bool force = false;
  bool quiet = false;
  bool surface_report = false;
  bool measure_error = false;
  bool repair = false;
  RepairOptions repair_options;
  std::vector<CLI::Option*> repair_option_list;  // meaningful with --repair only
  CLI::Option* split_rule_option = nullptr;
  std::string view = "iso";
};

MakeDelaunayOptions make_options(const ReportArgs& args) {
  MakeDelaunayOptions options = make_delaunay_options(args);
  options.record_provenance = true;  // the kinds of the added vertices
  return options;
}

json side_counts(const SideLayers& s, std::size_t shown_faces, bool decimated) {
  return {{"vertices", s.vertices},
          {"faces", s.faces},
          {"shown_faces", shown_faces},
          {"decimated", decimated}};
}

// Tasks beside the main thread's work, waited for also when that throws
// (their lambdas refer to its locals).
struct Background {
  tbb::task_group group;
  Background() = default;
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    try {
      group.wait();
    } catch (...) {  // a task's exception: the main thread's is on its way
    }
  }
};

// The page's data and statistics, before they are written.
struct BuiltPage {
  json data;
  PageBlobs blobs;  // the data's arrays
  json stats;
  std::optional<MakeDelaunayReport> report;
  std::size_t nld_input = 0, nld_output = 0, added = 0;
};

std::vector<fs::path> input_paths(const ReportArgs& args) {
  if (!have_report_page())
    throw UsageError(
        "this delmesh was built without the report page (node or web/node_modules was "
        "missing at configure time, or DELMESH_REPORT_PAGE was off: run 'npm ci' in web/ and "
        "configure again)");
  std::vector<fs::path> inputs = {fs::path(args.input)};
  if (!args.output_mesh.empty()) inputs.emplace_back(args.output_mesh);
  return inputs;
}

BuiltPage build_page(const ReportArgs& args, const Stopwatch& clock) {
  const bool compare = !args.output_mesh.empty();
  const MakeDelaunayOptions options = make_options(args);
  const ThreadAllowance allowance(args.threads);

  if (compare && args.repair)
    throw UsageError(
        "report: --repair only without OUTPUT (a repair can drop or renumber the "
        "input's vertices, and the comparison needs them as they are)");
  // make's warnings for its options that change nothing here (report has
  // no --boundary-split, --no-prune or --error-samples).
  if (!compare)
    print_warnings(ignored_option_warnings({.split_rule = args.split_rule_option->count() > 0},
                                           options, args.threshold_set(), false, ""));
  print_warnings(repair_option_warnings(args.repair_option_list, args.repair));
  LoadedMesh in = load_mesh(args.input, InputRule::validated,
                            compare ? AttributeUse::dropped : AttributeUse::kept,
                            {.options = args.repair ? &args.repair_options : nullptr,
                             .hint = "`delmesh report --repair` fixes this"});
  if (in.repair && !args.quiet)
    std::cerr << fmt::format("delmesh: {}\n", repair_summary(*in.repair)) << std::flush;
  HalfedgeMesh input_mesh = std::move(in.mesh);  // make's, after the input's layers
  const Positions input_pos = std::move(in.positions);
  const std::vector<Triangle> input_triangles = input_mesh.triangles();
  const PageFrame frame = page_frame(input_pos);
  std::vector<std::string> notes;
  if (frame.scale != 1.0)
    notes.push_back(fmt::format(
        "The page's coordinates and distances are scaled by 2^{} (the mesh's extent is beyond "
        "the range of the page's single-precision floats); the statistics are in the mesh's "
        "units.",
        std::ilogb(frame.scale)));

  // The input's layers come before make, which changes its mesh, or while
  // the output is read (compare mode). The input's search tree for the
  // distances is built beside them and make (on another thread when there
  // is one; make runs isolated from it), where it is likely to be needed.
  std::optional<SurfaceDistance> surface;
  std::exception_ptr surface_error;
  std::atomic<bool> stop_tree{false};
  SideLayers input_side, output_side;
  Background tree_task, input_layers;
  const auto start_tree = [&] {
    tree_task.group.run([&] {
      try {
        surface.emplace(input_pos.raw(), input_triangles, SurfaceDistance::Tree::later);
        surface->build_tree(&stop_tree);
      } catch (...) {
        surface_error = std::current_exception();
      }
    });
  };
  const auto add_input_edge_layers = [&] {
    add_edge_layers(input_side, input_mesh, input_pos, input_triangles, frame, options.boundary);
  };
  const auto add_input_angle_layers = [&] {
    add_angle_layers(input_side, input_mesh, input_pos, input_triangles);
    if (args.surface_report) add_self_intersections(input_side, input_mesh, input_pos, frame);
  };
  const std::size_t input_faces = input_mesh.num_faces();

  // The output: made here (as make does, attributes carried so that seams
  // are kept), or read.
  json make_stats = nullptr;
  std::string table;
  std::optional<MakeDelaunayReport> report;
  HalfedgeMesh out_mesh;
  Positions out_pos;
  Timings timings{in.seconds_read, in.seconds_build};
  if (compare) {
    start_tree();
    input_layers.group.run([&] {
      add_input_edge_layers();
      add_input_angle_layers();
    });
    LoadedMesh out = load_mesh(args.output_mesh);
    out_mesh = std::move(out.mesh);
    out_pos = std::move(out.positions);
  } else {
    // Make runs on the input's mesh itself once its layers are taken: a
    // copy of a 10^6-face mesh cost more than its layers (page faults).
    // With few NLD edges make changes few faces, and their distances are
    // measured without the tree (SurfaceDistance::scans): none is built
    // then (a wrong guess costs only time).
    add_input_edge_layers();
    if (input_side.nld.size() / 6 > input_faces / 128) start_tree();
    add_input_angle_layers();
    out_mesh = std::move(input_mesh);
    out_pos = input_pos;
    CarryReport carry;
    StatisticsPasses statistics;  // the stats' angles and the Table 1 row
    statistics.threads = options.threads;
    statistics.input(out_mesh, out_pos);
    const Stopwatch delaunay_clock;
    tbb::this_task_arena::isolate([&] {
      report = in.attributes.empty()
                   ? make_delaunay(out_mesh, out_pos, options)
                   : make_delaunay(out_mesh, out_pos, in.attributes, options, &carry);
    });
    timings.delaunay = delaunay_clock.seconds();
    statistics.output(out_mesh, out_pos, *report);
    timings.statistics = statistics.seconds;
    print_warnings(carry.warnings);
    std::optional<DistanceReport> error;
    if (args.measure_error) {
      const Stopwatch error_clock;
      error = mesh_distance(input_pos.raw(), input_triangles, out_pos.raw(), out_mesh.triangles());
      timings.error = error_clock.seconds();
    }
    make_stats = stats_json(args.input, fs::path(args.html), options, args.threshold_set(), *report,
                            timings, clock.seconds(), carry.warnings);
    make_stats.erase("output_path");  // no mesh is written
    if (in.repair) make_stats["repair"] = repair_json(*in.repair, false);
    if (error) make_stats["error"] = error_json(*error);
    table = table_header() +
            table_row(fs::path(args.input).filename().string(), *report, timings.delaunay, error);
    if (!report->converged())
      notes.push_back(
          fmt::format("make did not converge ({}): {} edges are still not locally "
                      "Delaunay in the output.",
                      to_string(report->status), report->nld_edges_remaining));
  }

  // Input vertices keep their indices and coordinates in an output of make.
  const bool same_start =
      out_pos.size() >= input_pos.size() &&
      std::equal(input_pos.raw().begin(), input_pos.raw().end(), out_pos.raw().begin());
  if (!same_start) {
    notes.push_back(fmt::format(
        "{} does not start with the {} vertices of {} at their coordinates, so it is not its "
        "output: no vertex is marked as added.",
        args.output_mesh, input_pos.size(), args.input));
    print_warnings({notes.back()});
  }

  const Stopwatch layers_clock;
  const std::vector<Triangle> out_triangles = out_mesh.triangles();
  const std::vector<std::uint8_t> unchanged =
      unchanged_faces(out_triangles, out_pos.raw(), input_triangles, input_pos.raw());
  input_layers.group.wait();
  add_basic_layers(output_side, out_mesh, out_pos, out_triangles, frame, options.boundary,
                   input_side, unchanged);
  add_output_layers(
      output_side, out_mesh, out_pos, out_triangles, frame,
      same_start ? input_pos.size() : out_pos.size(),
      report ? std::span<const SurfacePoint>(report->provenance) : std::span<const SurfacePoint>(),
      input_pos.raw(), input_triangles, unchanged,
      [&](std::span<const Vec3> points, std::span<const std::uint32_t> hints) {
        // Few points, each with a hint, are measured without the tree
        // (SurfaceDistance::scans; this guesses it before the surface is
        // there, and a wrong guess costs only time): its build stops.
        if (points.size() <= input_triangles.size() / 16 &&
            std::none_of(hints.begin(), hints.end(), [](std::uint32_t v) { return v == kNoHint; }))
          stop_tree = true;
        tree_task.group.wait();
        if (surface_error) std::rethrow_exception(surface_error);
        if (!surface)
          surface.emplace(input_pos.raw(), input_triangles, SurfaceDistance::Tree::later);
        return (*surface)(points, hints);
      });
  stop_tree = true;  // not needed, if it was not asked for
  tree_task.group.wait();
  if (args.surface_report) add_self_intersections(output_side, out_mesh, out_pos, frame);
  if (out_mesh.num_faces() <= kMaxVoronoiFaces) {
    if (const std::size_t cut = add_voronoi(output_side, out_mesh, out_pos, frame); cut > 0) {
      // Only where the output is not Delaunay (compare mode, or make not
      // converged): the walks' budget keeps the page linear in the faces.
      notes.push_back(fmt::format(
          "{} walks of the output's Voronoi cells were cut short (the output is not a Delaunay "
          "mesh): some Voronoi edges end before their circumcentre.",
          cut));
    }
  } else {
    notes.push_back(
        fmt::format("The Voronoi cells are not shown above {} output faces.", kMaxVoronoiFaces));
  }

  // Counted before side_json moves the layers into the page.
  const SideCounts in_counts = side_counts_of(input_side), out_counts = side_counts_of(output_side);
  BuiltPage page;
  json data;
  data["meshes"]["input"] = side_json("input", input_pos, input_triangles, frame, input_side,
                                      args.max_faces, notes, page.blobs);
  const SharedBase base{input_pos.size(), input_triangles};
  const bool share = same_start && input_faces <= args.max_faces;
  data["meshes"]["output"] = side_json("output", out_pos, out_triangles, frame, output_side,
                                       args.max_faces, notes, page.blobs, share ? &base : nullptr);
  const double layers_seconds = layers_clock.seconds();

  json added = {{"total", out_counts.added}};
  for (std::size_t k = 0; k < kAddedKindNames.size(); ++k)
    added[kAddedKindNames[k]] = out_counts.added_kinds[k];
  json r;
  r["version"] = DELMESH_VERSION;
  r["three"] = three_version();
  r["mode"] = compare ? "compare" : "make";
  r["input_path"] = args.input;
  r["output_path"] = compare ? json(args.output_mesh) : json(nullptr);
  r["html"] = args.html;
  r["input"] = side_counts(input_side, data["meshes"]["input"]["shown_faces"],
                           data["meshes"]["input"]["decimated"]);
  r["output"] = side_counts(output_side, data["meshes"]["output"]["shown_faces"],
                            data["meshes"]["output"]["decimated"]);
  r["nld_edges"] = {{"input", in_counts.nld}, {"output", out_counts.nld}};
  r["added_vertices"] = added;
  r["folded_edges"] = {{"input", in_counts.folded}, {"output", out_counts.folded}};
  if (args.surface_report) {
    r["self_intersecting_faces"] = {{"input", *in_counts.self_intersecting},
                                    {"output", *out_counts.self_intersecting}};
    r["self_intersecting_pairs"] = {{"input", input_side.self_intersecting_pairs},
                                    {"output", output_side.self_intersecting_pairs}};
  } else {  // the keys stay, as the README says
    r["self_intersecting_faces"] = nullptr;
    r["self_intersecting_pairs"] = nullptr;
  }
  r["voronoi_segments"] =
      out_counts.voronoi_segments ? json(*out_counts.voronoi_segments) : json(nullptr);
  r["max_distance_to_input"] = out_counts.max_distance;
  r["max_faces"] = args.max_faces;
  r["table"] = table.empty() ? json(nullptr) : json(table);
  r["notes"] = notes;
  data["notes"] = notes;
  data["view"] = args.view;
  data["page_scale"] = frame.scale;

  // The seconds are known only once the page is written; the page carries
  // those up to the writing.
  r["seconds"] = {{"make", timings.delaunay}, {"layers", layers_seconds}};
  page.stats = {{"report", r}, {"make", make_stats}};
  data["stats"] = page.stats;
  page.data = std::move(data);
  page.report = std::move(report);
  page.nld_input = in_counts.nld;
  page.nld_output = out_counts.nld;
  page.added = out_counts.added;
  return page;
}

int exit_status(const BuiltPage& page, const std::string& written) {
  const auto& report = page.report;
  if (report && !report->converged()) {
    print_error(
        fmt::format("not converged ({}): {} edges are still not locally Delaunay; {} "
                    "was written anyway",
                    to_string(report->status), report->nld_edges_remaining, written));
    return kExitNotConverged;
  }
  return kExitOk;
}

int run_report(const ReportArgs& args) {
  const Stopwatch clock;
  // --json prints on stdout: the page cannot go there too.
  check_plain_output_path(
      args.html, {"-o", "report writes an HTML page", {".html", ".htm"}, true}, input_paths(args),
      args.json ? std::vector<fs::path>{"-"} : std::vector<fs::path>{}, args.force);
  BuiltPage page = build_page(args, clock);
  const Stopwatch write_clock;
  write_output(
      args.html, [&](std::ostream& os) { write_page(os, page.data, page.blobs); }, args.force);
  json& stats = page.stats;
  stats["report"]["seconds"]["write"] = write_clock.seconds();
  stats["report"]["seconds"]["total"] = clock.seconds();

  if (args.json) {
    std::cout << stats.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else if (!args.quiet) {
    std::cerr << fmt::format(
                     "delmesh: report {} ({} NLD edges in the input, {} in the output, {} added "
                     "vertices; {:.2f} s)\n",
                     is_stdout(args.html) ? std::string("to standard output") : args.html,
                     page.nld_input, page.nld_output, page.added, clock.seconds())
              << std::flush;
  }
  return exit_status(page, fmt::format("the report {}", args.html));
}

// What the page's parseView (web/src/orbit.js) takes: a named view or
// AZIMUTH,ELEVATION as decimals; anything else would leave the page blank.
std::string view_error(const std::string& view) {
  static const std::regex numbers(R"(^-?\d+(\.\d+)?,-?\d+(\.\d+)?$)");
  for (const char* named : {"front", "back", "left", "right", "top", "iso"})
    if (view == named) return {};
  if (std::regex_match(view, numbers)) return {};
  return fmt::format(
      "unknown view '{}': front, back, left, right, top, iso or AZIMUTH,ELEVATION "
      "(degrees, e.g. 30,20)",
      view);
}

// The options report and render share: the meshes, the page and the run.
void add_page_options(CLI::App& app, ReportArgs& args) {
  app.add_option("INPUT", args.input, "Input mesh (.obj .off .ply .stl)")
      ->type_name("PATH")
      ->required();
  app.add_option("OUTPUT", args.output_mesh,
                 "A mesh made from INPUT (e.g. by delmesh make): compare the two instead of "
                 "running make. INPUT's vertices keep their indices in it, so the vertices past "
                 "INPUT's count are the added ones (their kind is then unknown)")
      ->type_name("PATH");
  app.add_option("--max-faces", args.max_faces,
                 "Face budget per mesh: above it the surface is shown as a preview (vertex "
                 "clustering) while the highlighted elements stay exact; the page says so")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--view", args.view,
                 "Initial camera: front, back, left, right, top, iso, or AZIMUTH,ELEVATION in "
                 "degrees")
      ->check(CLI::Validator(view_error, "VIEW"))
      ->type_name("VIEW")
      ->capture_default_str();
  app.add_flag("--surface-report", args.surface_report,
               "Also find the self-intersecting faces of both meshes (exact, CGAL; as make "
               "--surface-report). Folded edges are always shown");
  app.add_flag("--measure-error", args.measure_error,
               "Fill the Error column of the Table 1 row (as make --measure-error)");
  app.add_flag("-q,--quiet", args.quiet, "No summary line on stderr");
  add_force_flag(app, args.force);
  // make's options that change the run (make --help says more).
  args.feature_threshold_option =
      app.add_option("--feature-threshold", args.feature_threshold, "As make --feature-threshold")
          ->check(not_empty())
          ->type_name("T");
  app.add_flag("--preserve-geometry", args.preserve_geometry, "As make --preserve-geometry");
  args.split_rule_option = app.add_option("--split-rule", args.split_rule, "As make --split-rule")
                               ->check(CLI::IsMember({"lens", "shell"}))
                               ->type_name("RULE");
  app.add_option("--tolerance", args.tolerance, "As make --tolerance")
      ->check(not_empty())
      ->type_name("D");
  app.add_option("--boundary", args.boundary, "As make --boundary (split or keep)")
      ->check(CLI::IsMember({"split", "keep"}))
      ->type_name("MODE");
  app.add_option("--max-passes", args.max_passes, "As make --max-passes")
      ->check(non_negative_integer())
      ->type_name("N");
  app.add_option("--max-operations", args.max_operations, "As make --max-operations")
      ->check(non_negative_integer())
      ->type_name("N");
  app.add_option("--max-vertices", args.max_vertices, "As make --max-vertices")
      ->check(non_negative_integer())
      ->type_name("N");
  app.add_flag("--repair", args.repair,
               "Repair the input first, as make --repair does (the page then shows the "
               "repaired input)");
  args.repair_option_list = add_repair_options(app, args.repair_options, true);
  add_threads_option(app, args.threads);
}

// --- delmesh render: the page in headless Chromium, as a PNG ---------------

struct RenderArgs {
  ReportArgs page;
  std::string png;
  std::string size = "1200x600";
  std::string sides = "both";
  std::string layers = "nld,added";
  std::string color = "none";
};

// Chromium: $DELMESH_CHROMIUM, else the first of the usual names on PATH.
std::string find_chromium() {
  if (const char* given = std::getenv("DELMESH_CHROMIUM"); given && *given) {
    if (::access(given, X_OK) != 0)
      throw UsageError(fmt::format("render: DELMESH_CHROMIUM={} is not an executable", given));
    return given;
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable",
                           "chrome-headless-shell"}) {
    std::size_t from = 0;
    while (from <= dirs.size()) {
      const std::size_t to = std::min(dirs.find(':', from), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(from, to - from)) / name;
      if (to > from && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      from = to + 1;
    }
  }
  throw UsageError(
      "render: no Chromium found (install Debian's chromium, or set DELMESH_CHROMIUM to a "
      "Chromium or Chrome binary)");
}

// A temporary folder, removed with everything in it when done.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "delmesh-render-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw IoError(fmt::format("cannot make a temporary folder: {}", std::strerror(errno)));
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The signal that stopped a render while Chromium ran (0: none), set by
// the handler SignalsDuringRender installs.
volatile std::sig_atomic_t render_signal = 0;
constexpr std::array<int, 8> kRenderSignals = {SIGINT,  SIGTERM, SIGHUP,  SIGPIPE,
                                               SIGXFSZ, SIGALRM, SIGUSR1, SIGUSR2};

// While it lives, the signals that end delmesh only note themselves, so that
// run_quietly can kill Chromium's whole process group and the temporary
// folder can go before delmesh dies of the signal (raise_if_signalled):
// killed at once, Chromium went on under pid 1 and wrote into the folder
// left behind.
class SignalsDuringRender {
 public:
  SignalsDuringRender() {
    struct sigaction note {};
    note.sa_handler = [](int sig) { render_signal = sig; };
    sigemptyset(&note.sa_mask);
    for (std::size_t i = 0; i < kRenderSignals.size(); ++i)
      ::sigaction(kRenderSignals[i], &note, &before_[i]);
  }
  ~SignalsDuringRender() {
    for (std::size_t i = 0; i < kRenderSignals.size(); ++i)
      ::sigaction(kRenderSignals[i], &before_[i], nullptr);
  }
  SignalsDuringRender(const SignalsDuringRender&) = delete;
  SignalsDuringRender& operator=(const SignalsDuringRender&) = delete;

 private:
  std::array<struct sigaction, kRenderSignals.size()> before_{};
};

// Thrown by run_quietly when a signal came (Chromium's group is killed).
struct RenderStopped {
  int signal = 0;
};

// Dies of the signal that stopped the render, through delmesh's own
// handlers again (they remove pending temporary files).
void raise_if_signalled() {
  if (const int sig = render_signal; sig != 0) std::raise(sig);
}

// Runs `argv` in a process group of its own with stdout and stderr to
// /dev/null; kills the group after `seconds` or when a signal came (a
// helper process Chromium started would otherwise outlive it).
int run_quietly(const std::vector<std::string>& argv, double seconds) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (err != 0) throw IoError(fmt::format("cannot run {}: {}", argv[0], std::strerror(err)));
  const Stopwatch clock;
  int status = 0;
  const auto kill_group = [&] {
    ::kill(-pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  };
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      ::kill(-pid, SIGKILL);  // what it left running
      break;
    }
    if (render_signal != 0) {
      kill_group();
      throw RenderStopped{render_signal};
    }
    if (clock.seconds() > seconds) {
      kill_group();
      throw IoError(fmt::format("{} did not finish within {:.0f} s", argv[0], seconds));
    }
    ::usleep(20000);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run_render(const RenderArgs& args) {
  const Stopwatch clock;
  check_plain_output_path(args.png, {"-o", "render writes a PNG picture", {".png"}, true},
                          input_paths(args.page), {}, args.page.force);
  int width = 0, height = 0;
  if (std::sscanf(args.size.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 ||
      width > 8192 || height > 8192)
    throw UsageError(
        fmt::format("render: --size {}: give WIDTHxHEIGHT in pixels, 16 to 8192", args.size));
  json layers = json::object();
  std::size_t from = 0;
  while (from < args.layers.size()) {
    const std::size_t to = std::min(args.layers.find(',', from), args.layers.size());
    const std::string name = args.layers.substr(from, to - from);
    if (!std::set<std::string>{"wireframe", "nld", "added", "folded", "selfint", "voronoi", ""}
             .contains(name))
      throw UsageError(fmt::format(
          "render: --layers: unknown layer '{}' (wireframe, nld, added, folded, selfint, voronoi)",
          name));
    if (!name.empty()) layers[name] = true;
    from = to + 1;
  }
  for (const char* name : {"wireframe", "nld", "added", "folded", "selfint", "voronoi"})
    if (!layers.contains(name)) layers[name] = false;
  if (layers["selfint"] && !args.page.surface_report)
    print_warnings(
        {"--layers selfint draws nothing without --surface-report (the "
         "self-intersections are found only then)"});
  const std::string chromium = find_chromium();

  BuiltPage page = build_page(args.page, clock);
  const json sides =
      args.sides == "both" ? json::array({"input", "output"}) : json::array({args.sides});
  page.data["render"] = {
      {"sides", sides}, {"view", args.page.view}, {"layers", layers}, {"color", args.color}};
  std::string png;
  int code = 0;
  {
    const SignalsDuringRender signals;
    const TempDir dir;
    const fs::path html = dir.path() / "page.html";
    const fs::path shot = dir.path() / "shot.png";
    {
      std::ofstream out(html, std::ios::binary);
      write_page(out, page.data, page.blobs);
      out.close();
      if (!out) throw IoError(fmt::format("cannot write {}", html.string()));
    }
    std::vector<std::string> argv = {chromium,
                                     "--headless",
                                     "--use-angle=swiftshader",
                                     "--enable-unsafe-swiftshader",
                                     "--hide-scrollbars",
                                     "--no-first-run",
                                     "--disable-extensions",
                                     "--user-data-dir=" + (dir.path() / "profile").string(),
                                     fmt::format("--window-size={},{}", width, height),
                                     "--screenshot=" + shot.string()};
    if (::geteuid() == 0) argv.emplace_back("--no-sandbox");  // Chromium refuses root otherwise
    argv.push_back("file://" + html.string());
    try {
      code = run_quietly(argv, 300.0);
    } catch (const RenderStopped&) {
    }
    if (render_signal == 0) {
      std::ifstream in(shot, std::ios::binary);
      png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }  // the folder is gone, the handlers are delmesh's again
  raise_if_signalled();
  if (code != 0 || png.size() < 8 || png.compare(1, 3, "PNG") != 0)
    throw IoError(fmt::format("{} exited with {} and wrote no screenshot", chromium, code));
  write_text(args.png, png, args.page.force);
  if (!args.page.quiet)
    std::cerr << fmt::format("delmesh: rendered {} ({}x{}, {:.2f} s)\n",
                             is_stdout(args.png) ? std::string("to standard output") : args.png,
                             width, height, clock.seconds())
              << std::flush;
  return exit_status(page, args.png);
}
}  // namespace

Command add_report_command(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* app = parent.add_subcommand(
      "report",
      "Write one self-contained HTML page (no network needed to view it) that shows INPUT and "
      "the Delaunay mesh made from it (or OUTPUT) side by side in 3D with one camera: the "
      "input's NLD edges in red, the added vertices by kind, folded edges, self-intersecting "
      "faces, the output's Voronoi cells, colouring by angle, cotan-weight sign and distance "
      "to the input, angle histograms, the Table 1 row and the statistics");
  add_page_options(*app, *args);
  app->add_option("-o,--output", args->html,
                  "The page (.html or .htm; another extension is refused), written as make -o is "
                  "(atomically; '-' for stdout)")
      ->type_name("PAGE")
      ->required();
  app->add_flag("--json", args->json,
                "Print the statistics the page embeds on stdout: {\"report\": {version, three, "
                "mode (make|compare), input_path, output_path, html, input and output "
                "{vertices, faces, shown_faces, decimated}, nld_edges {input, output}, "
                "added_vertices {total, tetrefine, boundary, feature, preserve, added}, "
                "folded_edges {input, output}, self_intersecting_faces {input, output} (with "
                "--surface-report, else null), self_intersecting_pairs (the same), "
                "voronoi_segments (segments "
                "of the Voronoi polylines, null "
                "above 50000 output faces), max_distance_to_input, max_faces, table (the "
                "Table 1 row as Markdown, null when comparing), notes, seconds {make, layers, "
                "write, total}}, \"make\": make's --stats object (null when comparing)}");
  app->footer(
      "The page embeds three.js and the data (Float32/Uint32 arrays in base64): about 1.5 MB "
      "plus 30 to 60 bytes per face. Open it in any browser with WebGL; it needs no network.\n"
      "Exit status: 0 written; 1 internal or write error; 2 bad input or usage, nothing "
      "written (also when this delmesh was built without the page); 3 make did not converge "
      "(the page is written anyway).");
  return {app, [args] { return run_guarded([&] { return run_report(*args); }); }};
}

Command add_render_command(CLI::App& parent) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* app = parent.add_subcommand(
      "render",
      "Write a PNG picture of INPUT and the Delaunay mesh made from it (or OUTPUT), drawn by "
      "the report page in headless Chromium (Debian's chromium; DELMESH_CHROMIUM names "
      "another): for scripts and docs");
  add_page_options(*app, args->page);
  app->add_option("-o,--output", args->png, "The picture (.png), written as make -o is")
      ->type_name("PNG")
      ->required();
  app->add_option("--size", args->size, "Picture size in pixels")
      ->type_name("WxH")
      ->capture_default_str();
  app->add_option("--sides", args->sides, "Which meshes: both (side by side), input or output")
      ->check(CLI::IsMember({"both", "input", "output"}))
      ->type_name("SIDES")
      ->capture_default_str();
  app->add_option("--layers", args->layers,
                  "Comma-separated layers to draw: wireframe, nld, added, folded, selfint "
                  "(needs --surface-report), voronoi")
      ->type_name("LIST")
      ->capture_default_str();
  app->add_option("--color", args->color, "Colouring: none, angle, sign or distance")
      ->check(CLI::IsMember({"none", "angle", "sign", "distance"}))
      ->type_name("MODE")
      ->capture_default_str();
  app->footer(
      "Exit status: 0 written; 1 internal or write error, or Chromium failed; 2 bad input or "
      "usage, or no Chromium (nothing written); 3 make did not converge (the picture is "
      "written anyway).");
  return {app, [args] { return run_guarded([&] { return run_render(*args); }); }};
}

}  // namespace delmesh::cli
