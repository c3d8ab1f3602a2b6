// A user-supplied linear solver in sqe: Eigen's SparseLU behind the LinearSolver interface,
// registered by name with an option of its own, selected through the same solver config string
// the built-in backends use ("sparselu:pivot_threshold=1"), and checked against the built-in
// ldlt on an ARAP deformation. docs/backends.md quotes the regions between the snippet markers.
#include <Eigen/SparseLU>
#include <cstdio>
#include <cstdlib>

#include "sqe/apps/planar_deformation.h"
#include "sqe/backends.h"
#include "sqe/mesh_generators.h"

// [snippet:backend]
// The backend implements the numerics only: LinearSolver's public analyze / factorize / solve
// check shapes and finiteness and count factorisations, then call these.
class SparseLuSolver final : public sqe::LinearSolver {
 public:
  explicit SparseLuSolver(double pivot_threshold) { lu_.setPivotThreshold(pivot_threshold); }
  std::string name() const override { return "sparselu"; }

 private:
  sqe::SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    lu_.analyzePattern(matrix);
    return {};
  }
  sqe::SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    lu_.factorize(matrix);
    if (lu_.info() != Eigen::Success) return sqe::SolverStatus::failure("sparselu: " + lu_.lastErrorMessage());
    return {};
  }
  // Const: SparseLU's solve only reads the factors, so concurrent solves are safe.
  sqe::SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    solution = lu_.solve(rhs);
    return {};
  }

  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
};

// Registered like the built-ins; "pivot_threshold" arrives in SolverOptions::backend.
void register_sparselu() {
  sqe::register_linear_solver("sparselu",
                              [](const sqe::SolverOptions& options) {
                                const auto key = options.backend.find("pivot_threshold");
                                const double threshold =
                                    key == options.backend.end() ? 1.0 : std::atof(key->second.c_str());
                                return std::make_unique<SparseLuSolver>(threshold);
                              },
                              {"pivot_threshold"});
}
// [/snippet:backend]

int main() {
  register_sparselu();
  // [snippet:select]
  const sqe::Mesh mesh = sqe::planar_grid(30, 10, 3.0, 1.0);
  sqe::HandleSet handles;
  handles.vertices = {0, 10 * 31, 30, 10 * 31 + 30};  // the four corners: the right end bends up
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 0, 1, 2.6, 1.2, 2.4, 2.1;
  sqe::PlanarDeformOptions options;
  options.energy = "arap";
  options.norm.beta = 0.3;
  options.iteration.iterations = 10;
  options.solver = sqe::parse_solver_config("sparselu:pivot_threshold=1");
  const sqe::PlanarDeformResult mine = sqe::deform_planar(mesh, handles, options);
  options.solver = sqe::parse_solver_config("ldlt");
  const sqe::PlanarDeformResult builtin = sqe::deform_planar(mesh, handles, options);
  const double difference = (mine.result.positions - builtin.result.positions).cwiseAbs().maxCoeff();
  // [/snippet:select]
  std::printf("%-9s %-14s %-14s\n", "solver", "factorizations", "energy");
  std::printf("%-9s %-14d %.12g\n", mine.solver.c_str(), mine.factorizations, mine.result.energy);
  std::printf("%-9s %-14d %.12g\n", builtin.solver.c_str(), builtin.factorizations, builtin.result.energy);
  std::printf("largest coordinate difference: %.3g\n", difference);
  if (mine.solver != "sparselu" || mine.factorizations != 1 || !(difference < 1e-9)) {
    std::fprintf(stderr, "custom backend disagrees with ldlt\n");
    return 1;
  }
  return 0;
}
