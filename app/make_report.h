#pragma once
// What make and table report: the stats JSON (keys fixed by the issues),
// the row in the columns of Table 1 (Section 5) and the progress lines.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/stats/angle_stats.h"
#include "delmesh/stats/distance.h"
#include "delmesh/stats/surface_quality.h"

namespace delmesh::cli {

using json = nlohmann::ordered_json;  // keys in a readable order

struct Timings {
  double read = 0.0;  // reading the file, or generating the demo mesh
  double build = 0.0;
  double delaunay = 0.0;
  double write = 0.0;
  double error = 0.0;
  double statistics = 0.0;  // the angle and area passes of the statistics file
};

double percent(std::size_t part, std::size_t whole);

/// The angles and areas of the statistics by passes of their own around a
/// make_delaunay run (which then skips them: MakeDelaunayOptions::statistics
/// false), so that seconds.delaunay is the run alone. `seconds` is their time.
struct StatisticsPasses {
  int threads = 1;  ///< as MakeDelaunayOptions::threads (the same bits for every count)
  void input(const HalfedgeMesh& mesh, const Positions& positions);
  /// Sets the report's angles_* and area_* (before: input()'s).
  void output(const HalfedgeMesh& mesh, const Positions& positions, MakeDelaunayReport& report);
  SurfaceStats before;
  double seconds = 0.0;
};

/// Boundary edges subtending an obtuse angle (exact): those --boundary keep
/// leaves, which plain `check` counts against the mesh.
std::size_t obtuse_boundary_edges(const HalfedgeMesh& mesh, const Positions& positions);

/// Prints make's progress, one line per pass on stderr (`prefix` before
/// each), but only once `clock` has run for more than a second; earlier
/// lines are held back and printed then, so fast runs stay silent.
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, const Stopwatch& clock, std::string prefix = {})
      : enabled_(enabled), clock_(clock), prefix_(std::move(prefix)) {}
  /// For MakeDelaunayOptions::on_pass.
  void on_pass(const PassProgress& p);

 private:
  bool enabled_;
  const Stopwatch& clock_;
  std::string prefix_;
  bool live_ = false;
  std::vector<std::string> held_;
};

/// "Delaunay mesh", naming the obtuse boundary edges kept, if any: what
/// `check` with the same --boundary says of the output.
std::string delaunay_verdict(BoundaryMode boundary, std::size_t obtuse_kept);

/// The make --stats object. `input` empty means the demo mesh.
json stats_json(const std::string& input, const std::filesystem::path& output,
                const MakeDelaunayOptions& options, bool feature_threshold_set,
                const MakeDelaunayReport& r, const Timings& t, double total_seconds,
                const std::vector<std::string>& warnings);

/// The "error" object of the stats (Metro-style, against the input).
json error_json(const DistanceReport& error);
/// The stderr line of `make --measure-error`: error_json's percentages.
std::string error_summary(const DistanceReport& error, double seconds);

/// The "surface" object of the stats (make --surface-report): folded edges
/// of the output (and input), self-intersecting face pairs of input and
/// output, with examples (output folds as [a, b] vertex pairs of
/// `output_mesh`, intersections as [f, g] face indices of each mesh).
json surface_json(const HalfedgeMesh& output_mesh, const SurfaceQualityReport& input,
                  const SurfaceQualityReport& output);

/// One line for stderr summarizing surface_json's numbers.
std::string surface_summary(const SurfaceQualityReport& input, const SurfaceQualityReport& output);

/// The make --provenance text: a JSON array with one object per record of
/// `r.provenance`, one per line, in its order (every vertex an object refers
/// to is an input vertex or the "vertex" of an earlier one): "vertex" (its
/// index in the output), "kind" (to_string(SplitKind)), and where it lies:
/// "face" (input face index) and "barycentric" [b0, b1, b2] (the face's
/// corners in the input's order), or "edge" [a, b] (input vertices) and "t",
/// or "output_edge" [p, q] (vertices of the output, the edge it split when
/// the surface had moved there) and "t"; the point is (1 - t) a + t b.
std::string provenance_json(const MakeDelaunayReport& r);

/// Markdown header (two lines) and one row in the columns of Table 1.
std::string table_header();
// Seconds in the tables (md and csv): three significant digits.
std::string format_seconds(double seconds);

std::string table_row(const std::string& name, const MakeDelaunayReport& r, double seconds,
                      const std::optional<DistanceReport>& error);

}  // namespace delmesh::cli
