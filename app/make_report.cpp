// The make statistics and the Table 1 row, shared by make and table.

#include "make_report.h"

#include <fmt/format.h>
#include <iostream>
#include <iterator>

#include "common.h"
#include "delmesh/generate/generate.h"

namespace delmesh::cli {

// Three significant digits: two fixed decimals printed 0.00 for every mesh
// below 5 ms (most of the corpus).
std::string format_seconds(double seconds) {
  return seconds >= 100 ? fmt::format("{:.0f}", seconds) : fmt::format("{:.3g}", seconds);
}

namespace {

namespace fs = std::filesystem;

json counts_json(const MeshCounts& c) {
  return {{"vertices", c.vertices},
          {"edges", c.edges},
          {"faces", c.faces},
          {"isolated_vertices", c.isolated_vertices}};
}

json angles_json(const AngleStats& a) {
  return {{"min", a.min_deg},
          {"max", a.max_deg},
          {"pct_below_30", a.pct_below_30},
          {"pct_above_120", a.pct_above_120},
          {"corners", a.corners}};
}

}  // namespace

void StatisticsPasses::input(const HalfedgeMesh& mesh, const Positions& positions) {
  const Stopwatch clock;
  before = surface_stats(mesh, positions, threads);
  seconds += clock.seconds();
}

void StatisticsPasses::output(const HalfedgeMesh& mesh, const Positions& positions,
                              MakeDelaunayReport& report) {
  const Stopwatch clock;
  const SurfaceStats after = surface_stats(mesh, positions, threads);
  report.angles_before = before.angles;
  report.area_before = before.area;
  report.angles_after = after.angles;
  report.area_after = after.area;
  seconds += clock.seconds();
}

double percent(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}



std::size_t obtuse_boundary_edges(const HalfedgeMesh& mesh, const Positions& positions) {
  std::size_t n = 0;
  for (std::uint32_t e = 0; e < mesh.num_edges(); ++e)
    n += mesh.is_boundary(Edge(e)) && !is_locally_delaunay(mesh, positions, Edge(e));
  return n;
}

std::string delaunay_verdict(BoundaryMode boundary, std::size_t obtuse_kept) {
  if (boundary == BoundaryMode::split || obtuse_kept == 0) return "Delaunay mesh";
  return fmt::format(
      "Delaunay mesh with {} obtuse boundary edge{} kept (--boundary keep; 'delmesh check "
      "--boundary keep' agrees, plain 'check' counts them)",
      obtuse_kept, obtuse_kept == 1 ? "" : "s");
}

json stats_json(const std::string& input, const fs::path& output, const MakeDelaunayOptions& options,
                bool feature_threshold_set, const MakeDelaunayReport& r, const Timings& t,
                double total_seconds, const std::vector<std::string>& warnings) {
  json j;
  j["version"] = DELMESH_VERSION;
  j["status"] = to_string(r.status);
  j["converged"] = r.converged();
  j["mode"] = options.preserve_geometry ? "preserve-geometry" : "swap";
  if (input.empty()) {
    j["input_path"] = nullptr;
    j["input_generated"] = {{"family", to_string(Family::torus_knot)}, {"options", "defaults"}};
  } else {
    j["input_path"] = input;
  }
  j["output_path"] = output.string();
  j["input"] = counts_json(r.input);
  j["output"] = counts_json(r.output);
  j["swaps"] = r.swaps;
  j["parallel_swaps"] = r.parallel_swaps;
  j["passes"] = r.passes;
  j["vertices_added"] = r.vertices_added;
  j["vertices_removed"] = r.vertices_removed;
  j["refined"] = {{"exposed2", r.refined.exposed2}, {"exposed3", r.refined.exposed3},
                  {"exposed4", r.refined.exposed4}, {"boundary", r.refined.boundary},
                  {"feature", r.refined.feature},   {"total", r.refined.total()}};
  if (r.conforming) {
    const SplitPointCounts& sp = r.split_points;
    j["split_points"] = {{"lens_shell", sp.lens_shell}, {"lens_free", sp.lens_free},
                         {"shell", sp.shell},           {"midpoint", sp.midpoint},
                         {"crossing", sp.crossing},     {"total", sp.total()}};
    j["surface_swaps"] = r.surface_swaps;
    j["surface_swaps_exhausted"] = r.surface_swaps_exhausted;
    if (options.tolerance > 0) j["surface_error_bound"] = r.surface_error_bound;
  }
  j["nld_edges"] = {{"before", r.nld_edges_before}, {"after", r.nld_edges_remaining}};
  if (r.status == MakeDelaunayStatus::split_not_representable) {
    j["unsplittable_edge"] = {r.unsplittable[0].idx(), r.unsplittable[1].idx()};
    j["unsplittable_reason"] = to_string(r.unsplittable_reason);
  }
  j["angles"] = {{"before", angles_json(r.angles_before)}, {"after", angles_json(r.angles_after)}};
  j["area"] = {{"before", r.area_before}, {"after", r.area_after}};
  j["seconds"] = {
      {"read", t.read},         {"build", t.build},           {"delaunay", t.delaunay},
      {"swap", r.seconds_swap}, {"refine", r.seconds_refine}, {"verify", r.seconds_verify},
      {"statistics", t.statistics}, {"write", t.write}, {"total", total_seconds}};
  json opts;
  if (feature_threshold_set) {
    opts["feature_threshold"] = options.feature_threshold;
  } else {
    opts["feature_threshold"] = nullptr;
  }
  opts["boundary"] = boundary_name(options.boundary);
  opts["preserve_geometry"] = options.preserve_geometry;
  opts["split_rule"] = split_rule_name(options.split_rule);
  opts["prune"] = options.prune;
  opts["tolerance"] = options.tolerance;
  opts["boundary_split"] =
      options.boundary_split == BoundarySplit::bisector ? "bisector" : "interval";
  opts["max_passes"] = options.max_passes;
  opts["max_operations"] = options.max_operations;  // 0: the library's default bound
  opts["max_operations_used"] = r.max_operations;    // the bound that applied
  opts["max_vertices"] = options.max_vertices;       // 0: the library's default bound
  opts["max_vertices_used"] = r.max_vertices;
  j["options"] = std::move(opts);
  j["warnings"] = warnings;
  return j;
}

std::string table_header() {
  return "| Mesh | #E | Swaps (# %) | #P | #3/2-exp | Min angle before/after | Max angle "
         "before/after | % Small before/after | % Large before/after | Vertices added | Seconds | "
         "Error |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
}

namespace {
// A mesh name as one Markdown table cell.
std::string markdown_cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|' || c == '\\') out += '\\';  // a bare | would end the cell
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out;
}
}  // namespace

// #3/2-exp counts 3- and 4-exposed repairs, then 2-exposed ones, as Table 1.
std::string table_row(const std::string& name, const MakeDelaunayReport& r, double seconds,
                      const std::optional<DistanceReport>& error) {
  const AngleStats& b = r.angles_before;
  const AngleStats& a = r.angles_after;
  return fmt::format(
      "| {} | {} | {} ({:.1f}%) | {} | {}/{} | {:.1f} / {:.1f} | {:.1f} / {:.1f} | {:.1f} / {:.1f} "
      "| {:.1f} / {:.1f} | {} | {} | {} |\n",
      markdown_cell(name), r.input.edges, r.swaps, percent(r.swaps, r.input.edges), r.passes,
      r.refined.exposed3 + r.refined.exposed4, r.refined.exposed2, b.min_deg, a.min_deg, b.max_deg,
      a.max_deg, b.pct_below_30, a.pct_below_30, b.pct_above_120, a.pct_above_120, r.vertices_added,
      format_seconds(seconds),
      error ? fmt::format("{:.3f}%", error->hausdorff_pct) : std::string("n/a"));
}

std::string error_summary(const DistanceReport& error, double seconds) {
  return fmt::format(
      "delmesh: geometric error against the input: Hausdorff {:.3g}%, mean {:.3g}%, rms {:.3g}% "
      "of the bounding-box diagonal ({} samples, {:.2f} s)\n",
      error.hausdorff_pct, error.mean_pct, error.rms_pct,
      error.forward.samples + error.backward.samples, seconds);
}

json error_json(const DistanceReport& error) {
  return {{"hausdorff_pct", error.hausdorff_pct}, {"mean_pct", error.mean_pct},
          {"rms_pct", error.rms_pct},             {"hausdorff", error.hausdorff},
          {"forward", error.forward.max},         {"backward", error.backward.max},
          {"samples", error.forward.samples + error.backward.samples}};
}

namespace {

json face_pairs_json(const SelfIntersectionReport& r) {
  json pairs = json::array();
  for (const auto& [f, g] : r.examples) pairs.push_back(json::array({f.idx(), g.idx()}));
  return pairs;
}

}  // namespace

json surface_json(const HalfedgeMesh& output_mesh, const SurfaceQualityReport& input,
                  const SurfaceQualityReport& output) {
  json folded = json::array();
  for (const Edge e : output.folded_examples) {
    const Halfedge h = HalfedgeMesh::halfedge(e, 0);
    folded.push_back(json::array({output_mesh.tail(h).idx(), output_mesh.tip(h).idx()}));
  }
  return {{"folded_edges", output.folded_edges},
          {"folded_edges_input", input.folded_edges},
          {"folded_examples", std::move(folded)},
          {"self_intersections",
           {{"input", input.self_intersections.intersecting_pairs},
            {"output", output.self_intersections.intersecting_pairs}}},
          {"self_intersection_examples",
           {{"input", face_pairs_json(input.self_intersections)},
            {"output", face_pairs_json(output.self_intersections)}}},
          {"degenerate_faces",
           {{"input", input.self_intersections.degenerate_faces},
            {"output", output.self_intersections.degenerate_faces}}}};
}

std::string surface_summary(const SurfaceQualityReport& input, const SurfaceQualityReport& output) {
  return fmt::format(
      "delmesh: surface: {} folded edges (input {}), self-intersecting face pairs: input {}, "
      "output {}\n",
      output.folded_edges, input.folded_edges, input.self_intersections.intersecting_pairs,
      output.self_intersections.intersecting_pairs);
}

std::string provenance_json(const MakeDelaunayReport& r) {
  // Written directly: a run can add a million vertices, and a json tree of
  // them costs several times the text.
  std::string out = "[";
  out.reserve(96 * r.provenance.size() + 4);
  const char* sep = "\n";
  for (const SurfacePoint& p : r.provenance) {
    out += sep;
    sep = ",\n";
    fmt::format_to(std::back_inserter(out), R"({{"vertex": {}, "kind": "{}", )", p.vertex.idx(),
                   to_string(p.kind));
    switch (p.on) {
      case SurfacePointOn::input_face:
        fmt::format_to(std::back_inserter(out), R"("face": {}, "barycentric": [{}, {}, {}]}})",
                       p.face.idx(), p.weights[0], p.weights[1], p.weights[2]);
        break;
      case SurfacePointOn::input_edge:
      case SurfacePointOn::current_edge:
        fmt::format_to(std::back_inserter(out), R"("{}": [{}, {}], "t": {}}})",
                       p.on == SurfacePointOn::input_edge ? "edge" : "output_edge",
                       p.from[0].idx(), p.from[1].idx(), p.weights[1]);
        break;
    }
  }
  out += "\n]\n";
  return out;
}

void ProgressPrinter::on_pass(const PassProgress& p) {
  if (!enabled_) return;
  std::string line =
      prefix_ +
      (p.done ? fmt::format("pass {}: {} swaps, {} refinements, {} vertices, {:.2f} s", p.pass,
                            p.swaps, p.refinements, p.vertices, p.seconds)
              : fmt::format("pass {} (running): {} swaps so far, {} refinements, {} vertices, "
                            "{:.2f} s",
                            p.pass, p.swaps, p.refinements, p.vertices, p.seconds));
  if (!live_ && clock_.seconds() > 1.0) {
    live_ = true;
    for (const auto& held : held_) std::cerr << held << '\n';
    held_.clear();
  }
  if (live_) {
    std::cerr << line << '\n' << std::flush;
  } else {
    held_.push_back(std::move(line));
  }
}

}  // namespace delmesh::cli
