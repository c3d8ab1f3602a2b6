#pragma once
// Interchangeable sparse symmetric positive definite solvers behind one interface:
// analyze (pattern) / factorize (values) / solve (several right-hand sides), created by name.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sqe {

/// Outcome of a numerical step. Failures (not positive definite, no convergence, NaN) are values,
/// not exceptions: callers decide.
struct SolverStatus {
  bool success = true;
  std::string message;  // empty on success
  int iterations = 0;   // iterative solvers: the largest over the right-hand sides
  double residual = 0;  // iterative solvers: the largest relative residual |A x - b| / |b|
  static SolverStatus failure(std::string why) {
    SolverStatus s;
    s.success = false;
    s.message = std::move(why);
    return s;
  }
};

struct SolverOptions {
  /// "ldlt" (Eigen SimplicialLDLT, AMD ordering), "cholmod" (CHOLMOD supernodal Cholesky),
  /// "cg" (Eigen conjugate gradients), "auto" (cholmod, or ldlt in a build without CHOLMOD).
  std::string name = "auto";
  /// cg: relative residual tolerance |A x - b| / |b|.
  double tolerance = 1e-10;
  /// cg: iteration cap per right-hand side (0: 2 x the matrix size). The default keeps a badly
  /// conditioned system from running for hours: it fails with a status instead.
  int max_iterations = 10000;
  /// cg: "ichol" (incomplete Cholesky) or "jacobi" (diagonal).
  std::string preconditioner = "ichol";
  /// cg: start each column from the previous solution of the same column.
  bool warm_start = true;
  /// ldlt, cholmod: a factorisation whose min(diag L) / max(diag L) is at most this is reported
  /// as numerically singular (pivots at round-off level: an unconstrained component measures
  /// about 1e-8 with ldlt and 1e-15 with cholmod; well-posed problems with 1M unknowns about
  /// 1e-3). 0 disables the check.
  double singular_pivot_ratio = 1e-6;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  /// Symbolic step on the pattern of `matrix` (symmetric, both triangles stored). Kept until the
  /// next analyze; factorize() may be called any number of times with the same pattern.
  virtual SolverStatus analyze(const Eigen::SparseMatrix<double>& matrix) = 0;
  /// Numeric factorisation (direct) or preconditioner set-up (cg).
  virtual SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix) = 0;
  /// X = A^{-1} B for every column of B (n x m); no refactorisation.
  virtual SolverStatus solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) = 0;
  /// How many numeric factorisations this solver has performed.
  int factorization_count() const { return factorizations_; }

 protected:
  int factorizations_ = 0;
};

/// Makes a solver from its options; registered under a name with register_linear_solver.
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>(const SolverOptions&)>;

/// Adds (or replaces) a solver in the process-wide registry that make_linear_solver, the
/// pipelines and the program's --solver option look names up in. The built-in backends register
/// themselves the same way (sqe/backends.h). Thread-safe. Throws InvalidArgument for an empty name
/// or a name with ':' or ',' (the config syntax uses them).
void register_linear_solver(const std::string& name, LinearSolverFactory factory);

/// Names in the registry, in registration order.
std::vector<std::string> linear_solver_names();

/// Creates a solver by options.name from the registry. Throws InvalidArgument for an unknown name
/// (the message lists the names that exist) or an invalid option.
std::unique_ptr<LinearSolver> make_linear_solver(const SolverOptions& options);

/// Parses a solver config "NAME[:key=value,...]", keys tolerance, max_iterations, preconditioner,
/// warm_start, singular_pivot_ratio (e.g. "cg:tolerance=1e-10,preconditioner=jacobi"). Throws InvalidArgument.
SolverOptions parse_solver_config(const std::string& config);

/// The config string of `options` in the form parse_solver_config reads; parse_solver_config of
/// it gives back the same options (the program records it in run reports).
std::string solver_config_string(const SolverOptions& options);

/// True when every entry is finite; solvers use it to report NaN results.
bool all_finite(const Eigen::MatrixXd& m);

}  // namespace sqe
