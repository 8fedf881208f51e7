#include "common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>
#include <system_error>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "commands.h"
#include "delmesh/core/errors.h"
#include "delmesh/io/atomic_file.h"

namespace delmesh::cli {

namespace fs = std::filesystem;

void print_error(std::string_view message) {
  std::cerr << "delmesh: error: " << message << '\n' << std::flush;
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "delmesh: warning: " << w << '\n';
  std::cerr << std::flush;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool equal = fs::equivalent(a, b, ec);
    if (!ec) return equal;
  }
  // Absolute first: weakly_canonical leaves a relative path none of whose
  // parts exists as it is ("o.obj" against "./o.obj" or "$PWD/o.obj").
  const auto key = [](const fs::path& p) {
    std::error_code e;
    const fs::path abs = fs::absolute(p, e).lexically_normal();
    if (e) return p.lexically_normal();
    const fs::path canonical = fs::weakly_canonical(abs, e);
    return e ? abs : canonical;
  };
  return key(a) == key(b);
}

namespace {

// Where any output may be written, mesh or not (check_output_path and
// check_plain_output_path): the rules of the README's "Every command's outputs".
void check_output_target(const fs::path& output, const std::vector<fs::path>& inputs,
                         const std::vector<fs::path>& outputs, bool force) {
  if (output.empty()) throw UsageError("empty output path");
  if (is_stdout(output.string())) {
    for (const auto& other : outputs) {
      if (is_stdout(other.string()))
        throw UsageError("two outputs would go to standard output; give one a file");
    }
    if (output == "-") {
      // As /dev/stdout is refused when descriptor 1 is closed: before any work.
      if (::fcntl(STDOUT_FILENO, F_GETFD) == -1)
        throw UsageError("-: standard output is closed; give a file");
      // `> input` or `>> input` in the shell: the input would be written to.
      struct stat out {};
      if (::fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode)) {
        for (const auto& in : inputs) {
          struct stat st {};
          if (!in.empty() && ::stat(in.c_str(), &st) == 0 && st.st_dev == out.st_dev &&
              st.st_ino == out.st_ino)
            throw UsageError(fmt::format(
                "-: standard output is the input {}; writing would overwrite it", in.string()));
        }
      }
      return;
    }
  }
  // The writer's own rule, applied before any work (InputError: exit 2).
  const OutputTarget target = classify_output_path(output);
  // Whatever the output is, the input must not be written to: through a
  // path to the same file, or one such as /dev/fd/3 that the writer takes
  // for a device because it leads there through /proc.
  for (const auto& in : inputs) {
    if (!in.empty() && same_file(output, in)) {
      throw UsageError(
          fmt::format("{}: the output would overwrite the input {}; choose another "
                      "output path",
                      output.string(), in.string()));
    }
  }
  // Only a file that is replaced can clobber an input or another output; a
  // device is merely written to (`-o /dev/null --stats /dev/null`). A FIFO or
  // socket, though, would get two outputs one after the other in one stream.
  if (target.kind == OutputKind::stream) {
    struct stat st {};
    if (::stat(target.file.c_str(), &st) == 0 && !S_ISCHR(st.st_mode)) {
      for (const auto& other : outputs) {
        if (!other.empty() && other != "-" && same_file(output, other))
          throw UsageError(fmt::format(
              "{}: the same FIFO or socket as the output {}; the two would run together in it",
              output.string(), other.string()));
      }
    }
  }
  if (target.kind != OutputKind::new_file && target.kind != OutputKind::regular_file) return;
  // The temporary file goes beside the target: a folder we cannot write to
  // would fail only after all the work (exit 1); say so before it (exit 2).
  {
    fs::path folder = target.file.parent_path();
    if (folder.empty()) folder = ".";
    if (::access(folder.c_str(), W_OK | X_OK) != 0 && (errno == EACCES || errno == EROFS)) {
      const int error = errno;
      throw UsageError(fmt::format("{}: cannot write in the folder {} ({})", output.string(),
                                   folder.string(), std::strerror(error)));
    }
    // Nor could the rename replace a file in a sticky folder (/tmp) unless
    // we own the file or the folder, or are root.
    struct stat dir {};
    struct stat file {};
    if (target.kind == OutputKind::regular_file && ::geteuid() != 0 &&
        ::stat(folder.c_str(), &dir) == 0 && (dir.st_mode & S_ISVTX) != 0 &&
        dir.st_uid != ::geteuid() && ::stat(target.file.c_str(), &file) == 0 &&
        file.st_uid != ::geteuid()) {
      throw UsageError(
          fmt::format("{}: cannot replace another user's file in the sticky folder {} (only the "
                      "file's owner, the folder's owner or root may); choose another path",
                      output.string(), folder.string()));
    }
  }
  for (const auto& other : outputs) {
    if (!other.empty() && other != "-" && same_file(output, other)) {
      throw UsageError(fmt::format("{}: the same file as the output {}; choose another path",
                                   output.string(), other.string()));
    }
  }
  if (target.write_protected && !force) {
    std::error_code ec;
    const auto mode = static_cast<unsigned>(fs::status(target.file, ec).permissions());
    throw UsageError(
        fmt::format("{}: the file is write-protected (mode {:04o}); give --force to replace it",
                    output.string(), mode & 07777u));
  }
}

// A name the output's content does not fit. The mesh formats are the
// readers' own list, so that a format added there is refused here too.
// `shown` is the name the user gave (output itself, or a link to it).
void check_plain_output_name(const fs::path& output, const PlainOutput& what,
                             const fs::path& shown) {
  std::string ext = output.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext.empty() || std::find(what.fits.begin(), what.fits.end(), ext) != what.fits.end()) return;
  bool mesh = true;
  try {
    (void)format_from_path(output);
  } catch (const InputError&) {
    mesh = false;
  }
  if (!mesh && !what.only_fits) return;
  throw UsageError(fmt::format(
      "{} {}: that name is {}, but {} there; name it {} (or '-' for standard output, or a name "
      "without an extension)",
      what.option,
      shown == output ? output.string() : fmt::format("{} (a link to {})", shown.string(), output.string()),
      mesh ? "a mesh's" : fmt::format("a '{}' file's", ext),
      what.content, what.fits.front()));
}

}  // namespace

void check_plain_output_path(const fs::path& output, const PlainOutput& what,
                             const std::vector<fs::path>& inputs,
                             const std::vector<fs::path>& outputs, bool force) {
  check_plain_output_name(output, what, output);
  check_output_target(output, inputs, outputs, force);
  // A link is written through: the names it leads to count too (up to a
  // device or /proc, as /dev/stdout leads to whatever the shell opened).
  fs::path at = output;
  for (int depth = 0; depth < 40; ++depth) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(at, ec)) || ec) break;
    fs::path next = fs::read_symlink(at, ec);
    if (ec) break;
    if (next.is_relative()) next = at.parent_path() / next;
    const std::string text = next.lexically_normal().string();
    if (text.starts_with("/dev/") || text.starts_with("/proc/")) break;
    check_plain_output_name(next, what, output);
    at = next;
  }
}

MeshFormat check_output_path(const fs::path& output, const std::vector<fs::path>& inputs,
                             bool force, const std::string& mesh_format) {
  MeshFormat format{};
  if (mesh_format.empty()) {
    if (output == "-") {
      throw UsageError(
          "-: a mesh on standard output needs --mesh-format obj|off|ply|stl (a file's format is "
          "its extension)");
    }
    format = format_from_path(output);  // throws InputError for an unknown extension
  } else {
    format = format_from_path(fs::path("x." + mesh_format));  // validated by the parser
    std::optional<MeshFormat> by_extension;
    try {
      by_extension = format_from_path(output);
    } catch (const InputError&) {  // "-", a FIFO, /dev/stdout: the option says
    }
    if (by_extension && *by_extension != format) {
      throw UsageError(fmt::format("{}: the extension says {}, --mesh-format says {}; give one",
                                   output.string(), to_string(*by_extension), mesh_format));
    }
  }
  check_output_target(output, inputs, {}, force);
  return format;
}

std::vector<std::string> attribute_phrases(const MeshAttributes& a) {
  std::vector<std::string> out;
  for (const VertexAttribute& v : a.vertex) out.push_back("vertex " + v.name);
  for (const CornerAttribute& c : a.corner) out.push_back("corner " + c.name);
  if (!a.materials.empty())
    out.push_back(
        fmt::format("{} material{}", a.materials.size(), a.materials.size() == 1 ? "" : "s"));
  for (const std::string& lib : a.material_libraries) out.push_back("mtllib " + lib);
  return out;
}

LoadedMesh load_mesh(const fs::path& path, InputRule rule, AttributeUse use,
                     const LoadRepair& repair) {
  LoadedMesh result;
  Stopwatch read_clock;
  ReadResult read;
  const auto with_hint = [&](const std::string& what) {
    return fmt::format("{}; {}", what, repair.hint);
  };
  try {
    read = read_mesh(path, {.polygons = repair.options != nullptr});
  } catch (const IoError& e) {
    throw UsageError(e.what());
  } catch (const InputError& e) {
    // A face of more than three vertices is the one reading error a repair
    // fixes: the file reads with polygons kept.
    bool polygons = false;
    try {
      polygons = repair.options == nullptr && !read_mesh(path, {.polygons = true}).polygons.empty();
    } catch (const Error&) {
    }
    if (polygons) throw InputError(with_hint(e.what()));
    throw;
  }
  result.seconds_read = read_clock.seconds();
  print_warnings(read.warnings);
  result.warnings = std::move(read.warnings);
  result.file_vertices = read.mesh.positions.size();
  result.file_faces = read.mesh.triangles.size();
  for (const PolygonFan& p : read.polygons) result.file_faces -= p.size - 3;

  Stopwatch build_clock;
  if (repair.options != nullptr) {
    RepairResult r = delmesh::repair(read.mesh, read.polygons, read.attributes, *repair.options);
    if (r.mesh.triangles.empty())
      throw InputError(fmt::format(
          "{}: no face is left after the repair: all {} were dropped (zero area, a repeated "
          "vertex, duplicates or small components)",
          path.string(), result.file_faces));
    for (const auto& [name, count] : r.report.merged_attributes) {
      std::string w = fmt::format(
          "{}: welding merged vertices whose '{}' values differ ({} vertices; a seam stored as "
          "coincident vertices): each kept the values of the vertex it was welded into "
          "(--weld-tolerance -1 welds none)",
          path.string(), name, count);
      print_warnings({w});
      result.warnings.push_back(std::move(w));
    }
    read.mesh = std::move(r.mesh);
    read.attributes = std::move(r.attributes);
    result.repair = std::move(r.report);
  }
  try {
    result.mesh = HalfedgeMesh::from_triangles(read.mesh.positions.size(), read.mesh.triangles);
  } catch (const TopologyError& e) {
    if (repair.options != nullptr)  // repair's promise broken: a bug, not bad input
      throw std::runtime_error(
          fmt::format("{}: the repaired mesh is not valid: {}", path.string(), e.what()));
    // The library counts from 0; OBJ's own indices start at 1.
    throw TopologyError(with_hint(fmt::format(
        "{}: {} (faces and vertices counting from 0, in file order)", path.string(), e.what())));
  }
  result.positions = Positions(std::move(read.mesh.positions));
  result.attributes = std::move(read.attributes);
  if (use == AttributeUse::dropped && !result.attributes.empty()) {
    std::string w = fmt::format(
        "{}: this command does not carry attributes to its output; "
        "dropped: {}",
        path.string(), describe_attributes(result.attributes));
    print_warnings({w});
    result.warnings.push_back(std::move(w));
  }
  try {
    if (rule == InputRule::validated) validate_input(result.mesh, result.positions);
  } catch (const InputError& e) {
    // validate_input's errors are zero-area faces, which a repair removes.
    const std::string what = fmt::format("{}: {}", path.string(), e.what());
    if (repair.options != nullptr)
      throw std::runtime_error(fmt::format("the repaired mesh is not valid: {}", what));
    throw InputError(with_hint(what));
  }
  result.seconds_build = build_clock.seconds();
  // Kept, with their indices, so that per-vertex data still lines up; worth
  // saying, since they change the Euler characteristic and any vertex count.
  std::size_t isolated = 0;
  std::uint32_t first = 0;
  for (std::uint32_t v = 0; v < result.mesh.num_vertices(); ++v) {
    if (!result.mesh.is_isolated(Vertex(v))) continue;
    if (isolated++ == 0) first = v;
  }
  if (isolated > 0) {
    std::string w = fmt::format(
        "{}: {} vertices that no face uses (the first: vertex {}, counting from 0) are kept "
        "with their indices and left alone",
        path.string(), isolated, first);
    print_warnings({w});
    result.warnings.push_back(std::move(w));
  }
  return result;
}

bool is_stdout(const std::string& target) {
  if (target == "-") return true;
  try {
    const OutputTarget t = classify_output_path(target);
    return t.kind == OutputKind::descriptor && t.descriptor == 1;
  } catch (const Error&) {  // refused: not stdout, and the path check says why
    return false;
  }
}

void write_output(const std::string& target, const std::function<void(std::ostream&)>& write,
                  bool force) {
  if (target == "-") {
    write(std::cout);
    std::cout.flush();
    if (!std::cout) throw IoError("cannot write to standard output");
    return;
  }
  write_file_atomically(fs::path(target), write, {.force = force});
}

void write_text(const std::string& target, const std::string& text, bool force) {
  write_output(
      target,
      [&](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); },
      force);
}

void write_after(const std::string& note, const std::function<void()>& write) {
  try {
    write();
  } catch (const Error& e) {  // IoError, or a path refused since the up-front check
    throw IoError(fmt::format("{} ({})", e.what(), note));
  }
}

void check_tolerance(double tolerance, bool preserve_geometry) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw UsageError(fmt::format("--tolerance: expected a finite number >= 0, got {}", tolerance));
  if (tolerance > 0 && !preserve_geometry)
    throw UsageError(
        "--tolerance needs --preserve-geometry (it lets that mode move the surface by at most "
        "D; without it every swap moves the surface as it must)");
}

void check_feature_threshold(double threshold, bool preserve_geometry) {
  if (std::isnan(threshold)) throw UsageError("--feature-threshold: expected a number, got nan");
  if (preserve_geometry) {
    throw UsageError(
        "--feature-threshold has no effect with --preserve-geometry, which never moves the "
        "surface; give one of them");
  }
}

namespace {

// What a run of make or table does, as the table below asks it.
struct RunModes {
  const MakeDelaunayOptions& options;
  bool threshold_set;
  bool error_measured;
  std::string_view error_flag;
  [[nodiscard]] bool conforming() const { return options.preserve_geometry || threshold_set; }
};

// The one table of options that can be given and do nothing: which option,
// when the run ignores it, and the warning that says why. Rows in the order
// the warnings are printed (and listed in the stats).
struct IgnoredOption {
  bool GivenOptions::*given;
  bool (*ignored)(const RunModes&);
  std::string (*warning)(const RunModes&);
};

constexpr IgnoredOption kIgnoredOptions[] = {
    {&GivenOptions::split_rule, [](const RunModes& r) { return !r.conforming(); },
     [](const RunModes&) {
       return std::string(
           "--split-rule has no effect without --preserve-geometry or --feature-threshold "
           "(Algorithm 1 splits only swap tets and boundary edges, at their own points)");
     }},
    {&GivenOptions::boundary_split,
     [](const RunModes& r) { return r.conforming() || r.options.boundary == BoundaryMode::keep; },
     [](const RunModes& r) {
       return fmt::format(
           "--boundary-split has no effect with {} (it places only Algorithm 1's boundary splits)",
           r.options.preserve_geometry ? "--preserve-geometry"
           : r.threshold_set           ? "--feature-threshold"
                                       : "--boundary keep");
     }},
    {&GivenOptions::no_prune,
     [](const RunModes& r) {
       return !(r.options.preserve_geometry && r.options.split_rule == SplitRule::lens);
     },
     [](const RunModes&) {
       return std::string(
           "--no-prune has no effect without --preserve-geometry and --split-rule lens (only "
           "they remove added vertices again)");
     }},
    {&GivenOptions::error_samples, [](const RunModes& r) { return !r.error_measured; },
     [](const RunModes& r) {
       return fmt::format("--error-samples has no effect {}", r.error_flag);
     }},
};

}  // namespace

std::vector<std::string> ignored_option_warnings(const GivenOptions& given,
                                                 const MakeDelaunayOptions& options,
                                                 bool threshold_set, bool error_measured,
                                                 std::string_view error_flag) {
  const RunModes run{options, threshold_set, error_measured, error_flag};
  std::vector<std::string> out;
  for (const IgnoredOption& row : kIgnoredOptions) {
    if (given.*row.given && row.ignored(run)) out.push_back(row.warning(run));
  }
  return out;
}

bool MakeRunArgs::threshold_set() const {
  return feature_threshold_option->count() > 0;
}

MakeDelaunayOptions make_delaunay_options(const MakeRunArgs& args) {
  MakeDelaunayOptions options;
  if (args.threshold_set()) {
    check_feature_threshold(args.feature_threshold, args.preserve_geometry);
    options.feature_threshold = args.feature_threshold;
  }
  options.boundary = parse_boundary(args.boundary);
  options.preserve_geometry = args.preserve_geometry;
  options.split_rule = parse_split_rule(args.split_rule);
  options.prune = !args.no_prune;
  options.boundary_split =
      args.boundary_split == "bisector" ? BoundarySplit::bisector : BoundarySplit::interval;
  options.max_passes = args.max_passes;
  options.max_operations = args.max_operations;
  options.max_vertices = args.max_vertices;
  options.threads = args.threads;
  check_tolerance(args.tolerance, args.preserve_geometry);
  options.tolerance = args.tolerance;
  return options;
}

BoundaryMode parse_boundary(const std::string& name) {
  if (name == "split") return BoundaryMode::split;
  if (name == "keep") return BoundaryMode::keep;
  throw UsageError(fmt::format("--boundary: expected 'split' or 'keep', got '{}'", name));
}

SplitRule parse_split_rule(const std::string& name) {
  if (name == "lens") return SplitRule::lens;
  if (name == "shell") return SplitRule::shell;
  throw UsageError(fmt::format("--split-rule: expected 'lens' or 'shell', got '{}'", name));
}

const char* split_rule_name(SplitRule rule) {
  return rule == SplitRule::shell ? "shell" : "lens";
}

const char* boundary_name(BoundaryMode mode) {
  return mode == BoundaryMode::keep ? "keep" : "split";
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        const bool digits = !value.empty() && value.size() <= 19 &&
                            std::all_of(value.begin(), value.end(),
                                        [](unsigned char ch) { return std::isdigit(ch) != 0; });
        return digits ? std::string() : "expected a non-negative integer, got '" + value + "'";
      },
      "N>=0");
}

CLI::Validator seed_integer() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        static const std::string most = "18446744073709551615";  // 2^64 - 1
        const bool digits =
            !value.empty() && std::all_of(value.begin(), value.end(),
                                          [](unsigned char ch) { return std::isdigit(ch) != 0; });
        const std::size_t lead = std::min(value.find_first_not_of('0'), value.size());
        const std::string_view v = std::string_view(value).substr(lead);
        const bool fits = v.size() < most.size() || (v.size() == most.size() && v <= most);
        return digits && fits
                   ? std::string()
                   : "expected a non-negative integer up to 18446744073709551615, got '" + value + "'";
      },
      "0<=S<2^64");
}

CLI::Validator not_empty() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        return value.empty() ? "expected a number, got an empty string" : std::string();
      },
      "");
}

CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        return value.empty() ? "expected a path (or '-'), got an empty string" : std::string();
      },
      "");
}

CLI::Option* add_boundary_split_option(CLI::App& app, std::string& target) {
  return app
      .add_option("--boundary-split", target,
                  "Split point of obtuse boundary edges (swap mode): 'interval' (default: the "
                  "middle of the points that keep every new and neighbouring boundary edge "
                  "non-obtuse) or 'bisector' (the paper's angle bisector)")
      ->check(CLI::IsMember({"interval", "bisector"}))
      ->type_name("POINT");
}

CLI::Option* add_force_flag(CLI::App& app, bool& target) {
  return app.add_flag("--force", target,
                      "Replace an output file that is write-protected (no write permission for "
                      "you, or none at all). Without it such a file is refused: exit 2, nothing "
                      "written");
}

CLI::Option* add_threads_option(CLI::App& app, int& target) {
  return app
      .add_option("--threads", target,
                  "Threads for the scans and the parallel first pass: 0 (default) = every CPU "
                  "the process may use, 1 = one; above the CPU count at most 4 per CPU (or 64) "
                  "are started. The output is the same for every N, byte for byte")
      ->check(non_negative_integer())
      ->type_name("N")
      ->capture_default_str();
}

namespace {
constexpr int kMaxThreadsPerCpu = 4;
}  // namespace

ThreadAllowance::ThreadAllowance(int threads) {
  const auto limit = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  // More threads than CPUs are allowed (the output is the same for every
  // count), up to kMaxThreadsPerCpu per CPU: TBB would try to start a
  // hundred thousand (and abort when it cannot) or allocate for a billion.
  const int most = std::max(
      64, kMaxThreadsPerCpu * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  threads = std::min(threads, most);
  if (threads > limit)
    control_ = std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     static_cast<std::size_t>(threads));
  if (threads != 1 && limit > 1) warm_up_ = std::thread([] { tbb::task_arena(2).initialize(); });
}

ThreadAllowance::~ThreadAllowance() {
  if (warm_up_.joinable()) warm_up_.join();
}

CLI::Option* add_mesh_format_option(CLI::App& app, std::string& target) {
  return app
      .add_option("--mesh-format", target,
                  "Format of the output mesh: obj, off, ply or stl. Needed for '-' (stdout); "
                  "for a path without a known extension (a FIFO, /dev/stdout) it says the "
                  "format; otherwise it must agree with the extension")
      ->check(CLI::IsMember({"obj", "off", "ply", "stl"}))
      ->type_name("FORMAT");
}

CLI::Option* add_error_samples_option(CLI::App& app, std::size_t& target, const std::string& what) {
  return app
      .add_option("--error-samples", target,
                  what +
                      "; 0 (default) = max(10 x faces, 100000), capped at 10^7; a given N is taken "
                      "as it is")
      ->check(CLI::NonNegativeNumber)
      ->type_name("N");
}

int run_guarded(const std::function<int()>& body) {
  try {
    const int status = body();
    // Results printed to stdout (--json, tables) that did not get there are
    // a failed write, e.g. a full disk behind a redirection.
    std::cout.flush();
    if (!std::cout) throw IoError("cannot write to standard output");
    return status;
  } catch (const UsageError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const InputError& e) {  // TopologyError included
    print_error(e.what());
    return kExitBadInput;
  } catch (const IoError& e) {  // reading errors were turned into UsageError
    print_error(e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    print_error(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}

}  // namespace delmesh::cli
