// delmesh laplacian: the cotan Laplacian (and optionally the lumped Voronoi
// mass matrix) of a mesh, or of its intrinsic Delaunay triangulation, written
// as Matrix Market files.

#include <filesystem>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/operators/laplacian.h"

namespace delmesh::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct LaplacianArgs {
  std::string mesh;
  std::string output;
  std::string mass;
  bool intrinsic = false;
  bool json = false;
  bool force = false;
};

// Matrix Market coordinate format, 1-based, shortest round-trip doubles.
void write_market(std::ostream& os, const Eigen::SparseMatrix<double>& m) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf),
                 "%%MatrixMarket matrix coordinate real general\n{} {} {}\n", m.rows(), m.cols(),
                 m.nonZeros());
  for (Eigen::Index outer = 0; outer < m.outerSize(); ++outer) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, outer); it; ++it) {
      fmt::format_to(std::back_inserter(buf), "{} {} {}\n", it.row() + 1, it.col() + 1, it.value());
    }
    if (buf.size() > (1u << 16)) {
      os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

Eigen::SparseMatrix<double> diagonal_matrix(const Eigen::VectorXd& d) {
  Eigen::SparseMatrix<double> m(d.size(), d.size());
  m.reserve(Eigen::VectorXi::Ones(d.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) m.insert(i, i) = d[i];
  m.makeCompressed();
  return m;
}

int run_laplacian(const LaplacianArgs& args) {
  check_plain_output_path(
      args.output, {"-o", "laplacian writes the Laplacian in Matrix Market format", {".mtx"}},
      {fs::path(args.mesh)}, {}, args.force);
  if (!args.mass.empty()) {
    check_plain_output_path(
        args.mass, {"--mass", "laplacian writes the mass matrix in Matrix Market format", {".mtx"}},
        {fs::path(args.mesh)}, {fs::path(args.output)}, args.force);
  }
  const LoadedMesh loaded = load_mesh(args.mesh);

  Eigen::SparseMatrix<double> laplacian;
  Eigen::VectorXd mass;
  bool mass_ok = true;
  std::size_t flips = 0;
  if (args.intrinsic) {
    const IntrinsicReport r = intrinsic_delaunay(loaded.mesh, loaded.positions);
    if (!r.converged()) {
      print_warnings(
          {fmt::format("the intrinsic Delaunay flips did not converge ({}); {} edges "
                       "are not Delaunay",
                       to_string(r.status), r.nld_edges_remaining)});
    }
    flips = r.flips;
    const IntrinsicTriangulation& tri = r.triangulation;
    // The sign intrinsic_delaunay flips by; a boundary edge's only where its
    // face is an input face (its angle then is the extrinsic one).
    laplacian = cotan_laplacian(tri.mesh, tri.lengths, [&](Edge e) -> std::optional<Sign> {
      if (!tri.mesh.is_boundary(e)) return intrinsic_delaunay_sign(tri, e);
      Halfedge h = HalfedgeMesh::halfedge(e, 0);
      if (tri.mesh.is_boundary(h)) h = HalfedgeMesh::twin(h);
      if (tri.is_input_edge.size() != tri.mesh.num_edges()) return std::nullopt;
      for (const Halfedge g : {h, tri.mesh.next(h), tri.mesh.next(tri.mesh.next(h))})
        if (!tri.is_input_edge[HalfedgeMesh::edge(g)]) return std::nullopt;
      return delaunay_edge_sign(tri.mesh, tri.positions, e);
    });
    mass = lumped_mass(r.triangulation.mesh, r.triangulation.lengths);
  } else {
    // From the positions: accurate on caps and thin strips, signed by the
    // exact predicate; a value beyond the double range is an InputError.
    laplacian = cotan_laplacian(loaded.mesh, loaded.positions);
    try {
      mass = lumped_mass(loaded.mesh, loaded.positions);
    } catch (const InputError& e) {
      // Refused when it is to be written; otherwise only the report's total
      // is missing (null), and L is still written.
      if (!args.mass.empty()) throw;
      print_warnings({fmt::format("no mass_total: {}", e.what())});
      mass_ok = false;
    }
  }
  const LaplacianSummary s = summarize(laplacian);

  write_output(
      args.output, [&](std::ostream& os) { write_market(os, laplacian); }, args.force);
  if (!args.mass.empty()) {
    const Eigen::SparseMatrix<double> m = diagonal_matrix(mass);
    write_after(
        fmt::format("the Laplacian WAS written to {}; the mass matrix was not", args.output), [&] {
          write_output(
              args.mass, [&](std::ostream& os) { write_market(os, m); }, args.force);
        });
  }
  // A matrix on stdout keeps it to itself: the report goes to stderr then.
  std::ostream& report = is_stdout(args.output) || is_stdout(args.mass) ? std::cerr : std::cout;

  const double mass_total = mass_ok ? mass.sum() : std::numeric_limits<double>::quiet_NaN();
  if (args.json) {
    json j = {{"path", args.mesh},           {"output", args.output},
              {"intrinsic", args.intrinsic}, {"rows", s.rows},
              {"nonzeros", s.nonzeros},      {"negative_weights", s.negative_weights},
              {"min_weight", s.min_weight},  {"symmetric", s.symmetric},
              {"mass_total", mass_total}};
    if (!args.mass.empty()) j["mass"] = args.mass;
    if (args.intrinsic) j["intrinsic_flips"] = flips;
    report << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
  } else {
    std::string text = fmt::format(
        "{}: cotan Laplacian of the {} -> {}\n"
        "  rows {}, nonzeros {}, {}\n"
        "  negative edge weights: {} (min weight {})\n"
        "  lumped mass total (surface area): {}{}\n",
        args.mesh,
        args.intrinsic ? fmt::format("intrinsic Delaunay triangulation ({} flips)", flips)
                       : std::string("mesh"),
        args.output, s.rows, s.nonzeros, s.symmetric ? "symmetric" : "NOT symmetric",
        s.negative_weights, s.min_weight, mass_total,
        args.mass.empty() ? std::string() : fmt::format(" -> {}", args.mass));
    report << text << std::flush;
  }
  return kExitOk;
}

}  // namespace

Command add_laplacian_command(CLI::App& parent) {
  auto args = std::make_shared<LaplacianArgs>();
  CLI::App* app = parent.add_subcommand(
      "laplacian",
      "Write the cotan Laplacian L (L_ij = -(cot a + cot b)/2, rows summing to zero) of the "
      "mesh, or of its intrinsic Delaunay triangulation, as a Matrix Market file; optionally "
      "the lumped mixed-Voronoi mass matrix (diagonal) too");
  app->add_option("MESH", args->mesh, "Mesh (.obj .off .ply .stl)")->type_name("PATH")->required();
  app->add_option("-o,--output", args->output,
                  "Laplacian, Matrix Market (coordinate real general): a .mtx name (a mesh's "
                  "extension is refused), or '-' for stdout (the report then goes to stderr). "
                  "Written as make -o is")
      ->type_name("PATH|-")
      ->required();
  app->add_option("--mass", args->mass,
                  "Also write the lumped mass matrix (diagonal), Matrix Market (a mesh's "
                  "extension is refused, as for -o); '-' for stdout")
      ->type_name("PATH|-");
  add_force_flag(*app, args->force);
  app->add_flag("--intrinsic", args->intrinsic,
                "Use the intrinsic Delaunay triangulation of the surface (edge lengths only): "
                "non-negative weights on closed meshes");
  app->add_flag(
      "--json", args->json,
      "Print JSON on stdout: path, output, intrinsic, rows, nonzeros, negative_weights "
      "(edge weights -L_ij < 0, once per pair; signed by the exact predicate, so 0 "
      "exactly when 'check' says Delaunay), min_weight, symmetric, mass_total (null, with a "
      "warning, when a mass is beyond the double range and --mass is not given), "
      "mass (if written), intrinsic_flips (with --intrinsic)");
  app->footer(
      "Exit status: 0 written; 2 unreadable or invalid input (also: a face too flat for doubles, "
      "or an entry of L or of the mass matrix beyond the double range), bad or refused output "
      "path, "
      "write-protected output without --force (nothing written); 1 write or internal error (if "
      "the mass matrix fails after the Laplacian, the message says the Laplacian was written).");
  return {app, [args] { return run_guarded([&] { return run_laplacian(*args); }); }};
}

}  // namespace delmesh::cli
