// delmesh idt: the intrinsic Delaunay triangulation of a mesh's surface (Lawson
// flips on edge lengths) and whether it is proper (Section 3.3), i.e. by
// Theorem 2 whether the Voronoi diagram of the vertices is well formed.

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/intrinsic/proper.h"

namespace delmesh::cli {

namespace {

using json = nlohmann::ordered_json;

struct IdtArgs {
  std::string mesh;
  bool json = false;
};

// At most this many elements per list in the text output (JSON lists all).
constexpr std::size_t kTextListLimit = 10;

template <class Range, class Format>
std::string list_text(const Range& items, Format&& format) {
  if (items.empty()) return {};
  std::string out = " (";
  std::size_t n = 0;
  for (const auto& item : items) {
    if (n == kTextListLimit) {
      out += fmt::format(", ... {} more", items.size() - n);
      break;
    }
    out += (n == 0 ? "" : ", ") + format(item);
    ++n;
  }
  return out + ")";
}

int run_idt(const IdtArgs& args) {
  const Stopwatch clock;
  const LoadedMesh loaded = load_mesh(args.mesh);
  const IntrinsicReport r = intrinsic_delaunay(loaded.mesh, loaded.positions);
  const Stopwatch proper_clock;
  const ProperReport p = check_proper(r.triangulation);
  const double proper_seconds = proper_clock.seconds();

  if (args.json) {
    json triangles = json::array(), low = json::array(), multi = json::array();
    for (const auto& t : p.repeated_vertex_triangles) {
      triangles.push_back(json::array({t[0].idx(), t[1].idx(), t[2].idx()}));
    }
    for (const Vertex v : p.low_valence_vertices) low.push_back(v.idx());
    for (const auto& [a, b] : p.multi_edges) multi.push_back(json::array({a.idx(), b.idx()}));
    const json j = {{"path", args.mesh},
                    {"status", to_string(r.status)},
                    {"flips", r.flips},
                    {"proper", p.is_proper()},
                    {"violations",
                     {{"repeated_vertex_triangles", p.repeated_vertex_triangles.size()},
                      {"low_valence_vertices", p.low_valence_vertices.size()},
                      {"multi_edges", p.multi_edges.size()}}},
                    {"details",
                     {{"repeated_vertex_triangles", triangles},
                      {"low_valence_vertices", low},
                      {"multi_edges", multi}}},
                    {"ties", p.ties.size()},
                    {"nld_edges_remaining", r.nld_edges_remaining},
                    {"vertices", r.triangulation.mesh.num_vertices()},
                    {"edges", r.triangulation.mesh.num_edges()},
                    {"faces", r.triangulation.mesh.num_faces()},
                    {"seconds",
                     {{"read", loaded.seconds_read},
                      {"build", loaded.seconds_build},
                      {"setup", r.seconds_setup},
                      {"flips", r.seconds_flips},
                      {"verify", r.seconds_verify},
                      {"proper", proper_seconds},
                      {"total", clock.seconds()}}}};
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else {
    std::string text = fmt::format(
        "{}: intrinsic Delaunay triangulation after {} intrinsic flips ({})\n"
        "  vertices {}, edges {}, faces {}\n"
        "  {}\n",
        args.mesh, r.flips, to_string(r.status), r.triangulation.mesh.num_vertices(),
        r.triangulation.mesh.num_edges(), r.triangulation.mesh.num_faces(),
        p.is_proper() ? "proper triangulation: the Voronoi diagram of the vertices is well formed"
                      : "NOT proper: the Voronoi diagram of the vertices is not well formed");
    text += fmt::format(
        "  triangles with a repeated vertex: {}{}\n"
        "    (Voronoi: a cell that is not a disk)\n",
        p.repeated_vertex_triangles.size(),
        list_text(p.repeated_vertex_triangles, [](const auto& t) {
          return fmt::format("[{} {} {}]", t[0].idx(), t[1].idx(), t[2].idx());
        }));
    text += fmt::format(
        "  interior vertices of valence < 3: {}{}\n"
        "    (Voronoi: a cell with fewer than three neighbours)\n",
        p.low_valence_vertices.size(),
        list_text(p.low_valence_vertices, [](Vertex v) { return std::to_string(v.idx()); }));
    text += fmt::format(
        "  vertex pairs joined by more than one edge: {}{}\n"
        "    (Voronoi: two cells meeting along two edges)\n",
        p.multi_edges.size(), list_text(p.multi_edges, [](const auto& e) {
          return fmt::format("[{} {}]", e.first.idx(), e.second.idx());
        }));
    text += fmt::format("  ties (cocircular, not in general position): {}{}\n", p.ties.size(),
                        p.ties.empty() ? "" : " (Theorem 2 assumes general position)");
    std::cout << text << std::flush;
  }
  return r.converged() ? kExitOk : kExitNotConverged;
}

}  // namespace

Command add_idt_command(CLI::App& parent) {
  auto args = std::make_shared<IdtArgs>();
  CLI::App* app = parent.add_subcommand(
      "idt",
      "Compute the intrinsic Delaunay triangulation of the mesh's surface (edge flips on "
      "lengths, exact predicate) and report whether it is proper (Section 3.3): no triangle "
      "with a repeated vertex, no interior vertex of valence < 3, no two edges between the same "
      "vertices; equivalently (Theorem 2) whether the Voronoi diagram is well formed");
  app->add_option("MESH", args->mesh, "Mesh (.obj .off .ply .stl)")->type_name("PATH")->required();
  app->add_flag("--json", args->json,
                "Print JSON on stdout: path, status, flips, proper, violations.{"
                "repeated_vertex_triangles, low_valence_vertices, multi_edges} (counts), "
                "details.{same keys} (lists: [a,b,c], v, [a,b]), ties, nld_edges_remaining, "
                "vertices, edges, faces, seconds.{read, build, setup, flips, verify, proper, total} "
                "(setup: copies, edge lengths and the queue; flips: the flip loop; verify: the "
                "final exact check; proper: the properness check; total: the whole command)");
  app->footer(
      "Exit status: 0 done (proper or not); 2 unreadable or invalid input; 3 not Delaunay: "
      "the flip bound was reached (status max_flips_reached), or no flip was left but edges "
      "are still not Delaunay (nld_edges_remain: rounded lengths on near-degenerate input).");
  return {app, [args] { return run_guarded([&] { return run_idt(*args); }); }};
}

}  // namespace delmesh::cli
