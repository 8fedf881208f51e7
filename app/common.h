#pragma once
// Helpers shared by the delmesh commands: exit codes, the error classes that
// map onto them, path checks, loading a mesh, and writing text atomically.

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/repair/repair.h"

namespace CLI {
class Option;
}  // namespace CLI

namespace delmesh::cli {

/// Process exit codes: 3 is "the result does not have the property" (make
/// did not converge, check found a non-Delaunay mesh), never an error.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNotConverged = 3;
inline constexpr int kExitNotDelaunay = 3;

/// Bad usage or bad input detected by the CLI itself (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Wall-clock seconds since construction.
class Stopwatch {
 public:
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// Prints "delmesh: error: <message>" on stderr.
void print_error(std::string_view message);
/// Prints each warning as "delmesh: warning: <warning>" on stderr.
void print_warnings(const std::vector<std::string>& warnings);

/// True if both paths name the same file: std::filesystem::equivalent when
/// both exist, otherwise a comparison of their weakly canonical forms.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Checks a mesh output path before any work is done: a known format, not
/// the same file as any of `inputs`, and a path that the writer accepts
/// (delmesh::classify_output_path: no directory, dangling link, link loop,
/// block device or missing folder; a write-protected file only with `force`,
/// the --force flag). The format is `mesh_format` (--mesh-format: obj, off,
/// ply, stl) if not empty, else the extension; `-` (standard output) needs
/// --mesh-format, and a known extension must agree with it.
/// \returns the format to write.
/// \throws UsageError or delmesh::InputError (both exit 2).
MeshFormat check_output_path(const std::filesystem::path& output,
                             const std::vector<std::filesystem::path>& inputs, bool force,
                             const std::string& mesh_format);

/// What a non-mesh output holds, for the check of its name: a file named as
/// a mesh (lap.obj) would be taken for one by whoever opens it, delmesh too.
struct PlainOutput {
  std::string_view option;  ///< as on the command line ("-o", "--mass"), for the message
  /// What is written, as the message's "but ... there": "laplacian writes
  /// the mass matrix in Matrix Market format".
  std::string_view content;
  /// The extensions that fit it, lower case with the dot; at least one: the
  /// first is the one the message suggests.
  std::vector<std::string_view> fits;
  /// Refuse every other extension too, not only a mesh format's (report's
  /// page, render's picture, voronoi's OBJ polylines).
  bool only_fits = false;
};

/// Same for a non-mesh output file (stats, matrices, areas, page, picture):
/// `-` (standard output) is accepted; a name whose extension (any case) is a
/// mesh format's (format_from_path: .obj .off .ply .stl) is refused unless it
/// is in `what.fits`, and with `what.only_fits` any extension not there; a
/// name without an extension (/dev/stdout, /dev/null, a FIFO) is accepted.
/// `outputs` are the run's other output files, which it must not clobber (nor
/// share stdout with).
/// \throws UsageError or delmesh::InputError (both exit 2).
void check_plain_output_path(const std::filesystem::path& output, const PlainOutput& what,
                             const std::vector<std::filesystem::path>& inputs,
                             const std::vector<std::filesystem::path>& outputs, bool force);

/// A mesh read from a file and turned into a halfedge mesh.
/// One short phrase per attribute a mesh carries ("vertex color", "corner
/// texcoord", "2 materials", "mtllib cube.mtl"), for messages and JSON.
std::vector<std::string> attribute_phrases(const MeshAttributes& attributes);

struct LoadedMesh {
  HalfedgeMesh mesh;
  Positions positions;
  MeshAttributes attributes;  ///< as read (ReadResult::attributes), or repaired
  /// With LoadRepair::options: what repair() did, and the file's counts.
  std::optional<RepairReport> repair;
  std::size_t file_vertices = 0, file_faces = 0;
  std::vector<std::string> warnings;
  double seconds_read = 0.0;
  double seconds_build = 0.0;
};

/// How much load_mesh asks of the geometry.
enum class InputRule {
  validated,  ///< validate_input: what every algorithm needs (the default)
  lenient,    ///< only what reading checks: for `distance`, which samples any surface
};

/// What the command does with the file's attributes (LoadedMesh::attributes).
enum class AttributeUse {
  dropped,  ///< not carried to an output: load_mesh warns, naming them (the default)
  kept,     ///< written or reported by the command: no warning
};

/// Whether load_mesh repairs (delmesh/repair/repair.h), and otherwise what
/// an error that a repair would fix says to do.
struct LoadRepair {
  const RepairOptions* options = nullptr;  ///< repair with these, or not at all
  /// Appended to an error repair would fix (polygons, non-manifold, badly
  /// oriented, duplicate or zero-area faces), e.g. "make --repair fixes this".
  std::string hint = "`delmesh repair` fixes this";
};

/// read_mesh + HalfedgeMesh::from_triangles + validate_input (unless
/// lenient). Read warnings are printed on stderr. A file that cannot be read
/// is a bad input: IoError from reading is rethrown as UsageError so that it
/// exits 2; a validation failure is an InputError naming the file (exit 2).
/// With a repair: read with polygons, repair() (its summary on stderr), then
/// the same.
LoadedMesh load_mesh(const std::filesystem::path& path, InputRule rule = InputRule::validated,
                     AttributeUse use = AttributeUse::dropped, const LoadRepair& repair = {});

/// True if output `target` goes to standard output: `-`, or a name of
/// descriptor 1 (`/dev/stdout`, `/dev/fd/1`), so that a command keeps its
/// report off a stdout that carries a file.
bool is_stdout(const std::string& target);

/// Writes what `write` puts in the stream to stdout if `target` is "-", else
/// with delmesh::write_file_atomically (`force`: --force).
/// \throws IoError if it does not get there.
void write_output(const std::string& target, const std::function<void(std::ostream&)>& write,
                  bool force);

/// write_output for a text.
void write_text(const std::string& target, const std::string& text, bool force);

/// Runs `write`, the writing of a later output of a run whose earlier output
/// is already in place. If it fails, the IoError (exit 1) ends with `note`
/// in parentheses, e.g. "the mesh WAS written to out.obj; the statistics were
/// not", so that the failure does not read as "nothing was written".
void write_after(const std::string& note, const std::function<void()>& write);

/// --tolerance D: a finite number >= 0, and only with --preserve-geometry
/// (which it relaxes). \throws UsageError otherwise.
void check_tolerance(double tolerance, bool preserve_geometry);

/// --feature-threshold T: any number (T > 1: never move the surface), not NaN,
/// and not with --preserve-geometry, which never moves the surface anyway.
/// \throws UsageError otherwise.
void check_feature_threshold(double threshold, bool preserve_geometry);

/// The options of make that change the run, as make, table and report take
/// them (each command registers its own, with its own help text).
struct MakeRunArgs {
  double feature_threshold = 0.0;
  std::string boundary = "split";
  bool preserve_geometry = false;
  std::string split_rule = "lens";
  bool no_prune = false;
  std::string boundary_split = "interval";
  int max_passes = MakeDelaunayOptions{}.max_passes;
  std::size_t max_operations = 0;
  std::size_t max_vertices = 0;
  int threads = 0;
  double tolerance = 0.0;
  CLI::Option* feature_threshold_option = nullptr;
  /// Whether --feature-threshold was given (its default means "off").
  [[nodiscard]] bool threshold_set() const;
};

/// The run's options, after check_feature_threshold and check_tolerance.
/// \throws UsageError as those do, or for an unknown --split-rule.
MakeDelaunayOptions make_delaunay_options(const MakeRunArgs& args);

/// Which of the make and table options that can be without effect were given
/// on the command line, for ignored_option_warnings.
struct GivenOptions {
  bool split_rule = false;
  bool boundary_split = false;
  bool error_samples = false;
  bool no_prune = false;
};

/// One warning per option that was given but changes nothing in this run, so
/// that such an invocation does not pass silently; the rules are one table in
/// common.cpp (kIgnoredOptions), one row per option: --split-rule without
/// --preserve-geometry or --feature-threshold (it places only their splits),
/// --boundary-split with either of them or with --boundary keep (it places
/// only Algorithm 1's boundary splits), --no-prune without --preserve-geometry
/// and the lens rule (only they prune), --error-samples when no error is
/// measured (`error_measured`: make's --measure-error, table without
/// --no-error; `error_flag` names that flag for the message).
std::vector<std::string> ignored_option_warnings(const GivenOptions& given,
                                                 const MakeDelaunayOptions& options,
                                                 bool threshold_set, bool error_measured,
                                                 std::string_view error_flag);

/// "split" or "keep" (validated by the parser) to the enum, and back.
BoundaryMode parse_boundary(const std::string& name);
/// "lens" or "shell" (the --split-rule names); UsageError otherwise.
SplitRule parse_split_rule(const std::string& name);
const char* split_rule_name(SplitRule rule);
const char* boundary_name(BoundaryMode mode);

/// Runs a command body and maps exceptions to exit codes with one line on
/// stderr: UsageError and delmesh::InputError (TopologyError included) -> 2,
/// anything else (IoError while writing, internal errors) -> 1.
int run_guarded(const std::function<int()>& body);

}  // namespace delmesh::cli
