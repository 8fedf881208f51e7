// The words and JSON keys of a repair report (stable: scripts read them).

#include "repair_report.h"

#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.h"

namespace delmesh::cli {

std::vector<CLI::Option*> add_repair_options(CLI::App& app, RepairOptions& options,
                                            bool for_make) {
  const std::string with = for_make ? " (with --repair)" : "";
  std::vector<CLI::Option*> added;
  added.push_back(app.add_option("--weld-tolerance", options.weld_tolerance,
                 "Weld vertices closer than T times the bounding-box diagonal" + with +
                     ". Default 0: only vertices at identical positions; negative: none")
      ->type_name("T")
      ->capture_default_str());
  added.push_back(app.add_option("--min-component-faces", options.min_component_faces,
                                 "Drop connected components of fewer than N faces" + with +
                                     ". Default 0: keep every component")
                      ->type_name("N")
                      ->check(CLI::NonNegativeNumber));
  added.push_back(app.add_flag("--compact", options.compact,
                               "Remove the vertices no face uses, renumbering the others" + with +
                                   ". By default every input vertex keeps its index"));
  added.push_back(app.add_flag_callback(
      "--keep-orientation", [&options] { options.orient_outward = false; },
      "Do not turn closed components outward" + with +
          " (the orientation is still made consistent, keeping most faces' own)"));
  return added;
}

std::vector<std::string> repair_option_warnings(const std::vector<CLI::Option*>& options,
                                                bool repair) {
  std::vector<std::string> out;
  if (repair) return out;
  for (const CLI::Option* o : options)
    if (o->count() > 0) out.push_back(fmt::format("{} has no effect without --repair", o->get_name()));
  return out;
}

std::string repair_summary(const RepairReport& r) {
  std::vector<std::string> parts;
  const auto add = [&](std::size_t n, const char* one, const char* many) {
    if (n > 0) parts.push_back(fmt::format(fmt::runtime(n == 1 ? one : many), n));
  };
  add(r.welded.size(), "{} vertex welded", "{} vertices welded");
  add(r.triangulated.size(), "{} polygon triangulated", "{} polygons triangulated");
  add(r.repeated_vertex_faces.size(), "{} face with a repeated vertex dropped",
      "{} faces with a repeated vertex dropped");
  add(r.duplicate_faces.size(), "{} duplicate face dropped", "{} duplicate faces dropped");
  add(r.zero_area_faces.size(), "{} zero-area face removed", "{} zero-area faces removed");
  add(r.nonmanifold_edges.size(), "{} edge with more than two faces split apart",
      "{} edges with more than two faces split apart");
  add(r.cut_edges.size(), "{} edge cut to make a non-orientable part orientable",
      "{} edges cut to make non-orientable parts orientable");
  add(r.flipped_faces.size(), "{} face reversed", "{} faces reversed");
  add(r.split_vertices.size(), "{} vertex split into one per fan", "{} vertices split into one per fan");
  add(r.dropped_component_faces.size(), "{} face of small components dropped",
      "{} faces of small components dropped");
  add(r.removed_vertices.size(), "{} unused vertex removed", "{} unused vertices removed");
  if (parts.empty()) return "nothing to repair";
  return "repaired: " + fmt::format("{}", fmt::join(parts, ", "));
}

nlohmann::json repair_json(const RepairReport& r, bool origins) {
  using json = nlohmann::json;
  json j;
  j["changed"] = r.changed();
  const auto list = [&](const char* key, const char* items, const auto& v) {
    j[key] = {{"count", v.size()}, {items, v}};
  };
  list("welded", "vertices", r.welded);  // [vertex, welded into]
  list("triangulated", "faces", r.triangulated);
  list("repeated_vertex_faces", "faces", r.repeated_vertex_faces);
  list("duplicate_faces", "faces", r.duplicate_faces);
  list("zero_area_faces", "faces", r.zero_area_faces);
  list("nonmanifold_edges", "edges", r.nonmanifold_edges);
  list("detached_faces", "faces", r.detached_faces);
  list("cut_edges", "edges", r.cut_edges);
  list("flipped_faces", "faces", r.flipped_faces);
  list("split_vertices", "vertices", r.split_vertices);
  list("dropped_component_faces", "faces", r.dropped_component_faces);
  list("removed_vertices", "vertices", r.removed_vertices);
  // {name: output vertices where welded vertices' values differed}
  j["merged_attributes"] = json::object();
  for (const auto& [name, count] : r.merged_attributes) j["merged_attributes"][name] = count;
  j["components"] = r.components;
  j["closed_components"] = r.closed_components;
  if (origins) {
    j["vertex_origin"] = r.vertex_origin;
    j["face_origin"] = r.face_origin;
  }
  return j;
}

}  // namespace delmesh::cli
