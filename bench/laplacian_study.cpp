// delmesh_laplacian_study: for each mesh given on the command line, measures
// the cotan Laplacian of (1) the input, (2) the Delaunay mesh from
// make_delaunay (default options), (3) the intrinsic Delaunay triangulation of
// the input: negative off-diagonal weights and the most negative weight, and
// the condition number of the heat-method system A = M + t L (M the lumped
// mass, t the mean edge length squared of that triangulation), estimated with
// Spectra. Prints one tab-separated row per (mesh, triangulation) on stdout;
// scripts/laplacian.sh turns the rows into docs/laplacian.md.
//
// Usage: delmesh_laplacian_study [--max-cond-vertices N] MESH...

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/delaunay/make_delaunay.h"
#include "delmesh/intrinsic/intrinsic_delaunay.h"
#include "delmesh/io/mesh_io.h"
#include "delmesh/operators/laplacian.h"

namespace {

using delmesh::EdgeData;
using delmesh::HalfedgeMesh;
using SpMat = Eigen::SparseMatrix<double>;

constexpr int kMaxIterations = 300;
constexpr double kTolerance = 1e-6;
/// Weights (cotangent sums, dimensionless) in [-kRounding, 0) are rounding
/// residue of exact ties (e.g. a right angle facing a boundary edge).
constexpr double kRounding = 1e-12;

/// y = A^{-1} x through a sparse LDL^T factorization, for Spectra: the
/// largest eigenvalue of A^{-1} is 1 / lambda_min(A).
class InverseOp {
public:
  using Scalar = double;
  explicit InverseOp(const Eigen::SimplicialLDLT<SpMat>& ldlt, Eigen::Index n) : ldlt_(ldlt), n_(n) {}
  [[nodiscard]] Eigen::Index rows() const { return n_; }
  [[nodiscard]] Eigen::Index cols() const { return n_; }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, n_);
    Eigen::Map<Eigen::VectorXd> y(y_out, n_);
    y = ldlt_.solve(x);
  }

private:
  const Eigen::SimplicialLDLT<SpMat>& ldlt_;
  Eigen::Index n_;
};

/// Largest eigenvalue of a symmetric operator; NaN if Spectra did not converge.
template <class Op>
double largest_eigenvalue(Op& op, Eigen::Index n, Eigen::Index& iterations) {
  const Eigen::Index ncv = std::min<Eigen::Index>(n, 30);
  Spectra::SymEigsSolver<Op> eigs(op, 1, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, kMaxIterations, kTolerance, Spectra::SortRule::LargestAlge);
  iterations = eigs.num_iterations();
  if (eigs.info() != Spectra::CompInfo::Successful || eigs.eigenvalues().size() < 1) {
    return std::nan("");
  }
  return eigs.eigenvalues()[0];
}

struct Row {
  std::string triangulation;
  std::string status;  // converged / not converged / error text
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t faces = 0;
  std::size_t added = 0;
  std::size_t negative = 0;
  std::size_t negative_beyond_rounding = 0;  // w_ij < -kRounding
  double min_weight = 0.0;
  double t = 0.0;
  double mass_min = std::nan("");  // smallest positive lumped mass (a lower bound on lambda_min)
  double lambda_min = std::nan("");
  double lambda_max = std::nan("");
  std::string cond_note = "-";
  double seconds_build = 0.0;
  double seconds_cond = 0.0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Fills the weight and conditioning columns of `row` for (mesh, lengths).
void measure(const HalfedgeMesh& mesh, const EdgeData<double>& lengths, std::size_t max_cond_vertices,
             Row& row) {
  row.vertices = mesh.num_vertices();
  row.edges = mesh.num_edges();
  row.faces = mesh.num_faces();
  const SpMat laplacian = delmesh::cotan_laplacian(mesh, lengths);
  const delmesh::LaplacianSummary summary = delmesh::summarize(laplacian);
  row.negative = summary.negative_weights;
  row.min_weight = summary.min_weight;
  for (int k = 0; k < laplacian.outerSize(); ++k) {
    for (SpMat::InnerIterator it(laplacian, k); it; ++it) {
      if (it.row() < it.col() && -it.value() < -kRounding) ++row.negative_beyond_rounding;
    }
  }

  double sum = 0.0;
  for (std::size_t e = 0; e < mesh.num_edges(); ++e) {
    sum += lengths[delmesh::Edge(static_cast<std::uint32_t>(e))];
  }
  const double mean = mesh.num_edges() > 0 ? sum / static_cast<double>(mesh.num_edges()) : 0.0;
  row.t = mean * mean;

  if (mesh.num_vertices() > max_cond_vertices) {
    row.cond_note = "skipped (size)";
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  // A = M + t L restricted to vertices with positive mass (isolated vertices,
  // which have an empty row in L and zero mass, are left out).
  const Eigen::VectorXd mass = delmesh::lumped_mass(mesh, lengths);
  std::vector<int> index(static_cast<std::size_t>(mass.size()), -1);
  int n = 0;
  for (Eigen::Index i = 0; i < mass.size(); ++i) {
    if (mass[i] > 0.0) index[static_cast<std::size_t>(i)] = n++;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(laplacian.nonZeros()) + static_cast<std::size_t>(n));
  for (int k = 0; k < laplacian.outerSize(); ++k) {
    for (SpMat::InnerIterator it(laplacian, k); it; ++it) {
      const int r = index[static_cast<std::size_t>(it.row())];
      const int c = index[static_cast<std::size_t>(it.col())];
      if (r >= 0 && c >= 0) triplets.emplace_back(r, c, row.t * it.value());
    }
  }
  for (Eigen::Index i = 0; i < mass.size(); ++i) {
    const int r = index[static_cast<std::size_t>(i)];
    if (r >= 0) triplets.emplace_back(r, r, mass[i]);
  }
  row.mass_min = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < mass.size(); ++i) {
    if (mass[i] > 0.0) row.mass_min = std::min(row.mass_min, mass[i]);
  }
  SpMat a(n, n);
  a.setFromTriplets(triplets.begin(), triplets.end());
  if (n < 3) {
    row.cond_note = "too small";
    return;
  }

  Spectra::SparseSymMatProd<double> product(a);
  Eigen::Index it_max = 0;
  row.lambda_max = largest_eigenvalue(product, n, it_max);

  Eigen::SimplicialLDLT<SpMat> ldlt(a);
  Eigen::Index it_min = 0;
  if (ldlt.info() != Eigen::Success) {
    row.cond_note = "factorization failed";
  } else {
    InverseOp inverse(ldlt, n);
    const double inv = largest_eigenvalue(inverse, n, it_min);
    row.lambda_min = 1.0 / inv;
    if (std::isnan(row.lambda_max) || std::isnan(row.lambda_min)) {
      row.cond_note = "not converged";
    } else {
      row.cond_note = "ok (" + std::to_string(it_max) + "+" + std::to_string(it_min) + " restarts)";
    }
  }
  row.seconds_cond = seconds_since(start);
}

void print_row(const std::string& name, const Row& r) {
  const double share = r.edges > 0 ? static_cast<double>(r.negative) / static_cast<double>(r.edges) : 0.0;
  const double kappa = r.lambda_max / r.lambda_min;
  std::printf("%s\t%s\t%s\t%zu\t%zu\t%zu\t%zu\t%zu\t%zu\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%s\t%.3f\t%.3f\n",
              name.c_str(), r.triangulation.c_str(), r.status.c_str(), r.vertices, r.edges, r.faces,
              r.added, r.negative, r.negative_beyond_rounding, share, r.min_weight, r.t, r.lambda_min, r.lambda_max, kappa,
              r.mass_min, r.cond_note.c_str(), r.seconds_build, r.seconds_cond);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t max_cond_vertices = 150000;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-cond-vertices" && i + 1 < argc) {
      max_cond_vertices = static_cast<std::size_t>(std::strtoull(argv[++i], nullptr, 10));
    } else if (arg == "-h" || arg == "--help") {
      std::printf("usage: delmesh_laplacian_study [--max-cond-vertices N] MESH...\n");
      return 0;
    } else {
      files.push_back(arg);
    }
  }
  std::printf("mesh\ttriangulation\tstatus\tV\tE\tF\tadded\tnegative\tnegative_beyond_rounding\tshare\tmin_weight\tt\t"
              "lambda_min\tlambda_max\tkappa\tmass_min\tcond_note\tseconds_build\tseconds_cond\n");
  int failures = 0;
  for (const std::string& file : files) {
    const std::string name = file.substr(file.find_last_of('/') + 1);
    try {
      const delmesh::ReadResult read = delmesh::read_mesh(file);
      const HalfedgeMesh mesh =
          HalfedgeMesh::from_triangles(read.mesh.positions.size(), read.mesh.triangles);
      const delmesh::Positions positions(read.mesh.positions);

      Row input;
      input.triangulation = "input";
      input.status = "-";
      measure(mesh, delmesh::edge_lengths(mesh, positions), max_cond_vertices, input);
      print_row(name, input);

      Row made;
      made.triangulation = "make_delaunay";
      {
        HalfedgeMesh m = mesh;
        delmesh::Positions p = positions;
        const auto start = std::chrono::steady_clock::now();
        try {
          const delmesh::MakeDelaunayReport report = delmesh::make_delaunay(m, p);
          made.seconds_build = seconds_since(start);
          made.status = delmesh::to_string(report.status);
          made.added = report.vertices_added;
          measure(m, delmesh::edge_lengths(m, p), max_cond_vertices, made);
        } catch (const std::exception& error) {
          made.status = std::string("error: ") + error.what();
          made.cond_note = "-";
        }
      }
      print_row(name, made);

      Row intrinsic;
      intrinsic.triangulation = "intrinsic";
      {
        const auto start = std::chrono::steady_clock::now();
        const delmesh::IntrinsicReport report = delmesh::intrinsic_delaunay(mesh, positions);
        intrinsic.seconds_build = seconds_since(start);
        intrinsic.status = delmesh::to_string(report.status);
        measure(report.triangulation.mesh, report.triangulation.lengths, max_cond_vertices, intrinsic);
      }
      print_row(name, intrinsic);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), error.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
