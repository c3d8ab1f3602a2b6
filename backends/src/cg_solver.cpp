// Eigen conjugate gradients with an incomplete-Cholesky or Jacobi preconditioner, a tolerance, an
// iteration cap and an explicit warm start (the caller's previous solution).
#include <Eigen/IterativeLinearSolvers>
#include <sstream>

#include "solvers.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

template <typename Preconditioner>
class CgSolver final : public LinearSolver {
 public:
  explicit CgSolver(const IterativeOptions& options) : options_(options) {}
  std::string name() const override { return "cg"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>&) override { return {}; }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    matrix_ = matrix;
    preconditioner_.compute(matrix_);
    if (preconditioner_.info() != Eigen::Success)
      return SolverStatus::failure("cg: preconditioner set-up failed (matrix not positive definite?)");
    return {};
  }
  // Eigen's ConjugateGradient object keeps its iteration count and error in mutable members, so
  // two threads solving with one object race. The iteration itself (Eigen's
  // internal::conjugate_gradient, what ConjugateGradient calls) with per-call counters only reads
  // the matrix and the preconditioner: safe concurrently.
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    const bool warm = options_.warm_start && solution.rows() == rhs.rows() && solution.cols() == rhs.cols();
    if (!warm) solution = Eigen::MatrixXd::Zero(rhs.rows(), rhs.cols());
    SolverStatus status;
    for (Eigen::Index c = 0; c < rhs.cols(); ++c) {
      const Eigen::VectorXd b = rhs.col(c);
      Eigen::VectorXd x = solution.col(c);
      Eigen::Index iterations = options_.max_iterations;
      double error = options_.tolerance;
      Eigen::internal::conjugate_gradient(matrix_, b, x, preconditioner_, iterations, error);
      solution.col(c) = x;
      status.iterations = std::max(status.iterations, static_cast<int>(iterations));
      status.residual = std::max(status.residual, error);
      if (!(error <= options_.tolerance)) {
        std::ostringstream msg;
        msg << "cg: no convergence in " << iterations << " iterations (relative residual " << error << ", tolerance "
            << options_.tolerance << ") for right-hand side " << c;
        SolverStatus failed = SolverStatus::failure(msg.str());
        failed.iterations = status.iterations;
        failed.residual = status.residual;
        return failed;
      }
    }
    return status;
  }

  IterativeOptions options_;
  Eigen::SparseMatrix<double> matrix_;  // both triangles, as given to factorize
  Preconditioner preconditioner_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options) {
  if (options.iterative.preconditioner == "ichol")
    return std::make_unique<CgSolver<Eigen::IncompleteCholesky<double>>>(options.iterative);
  if (options.iterative.preconditioner == "jacobi")
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(options.iterative);
  throw InvalidArgument("cg: unknown preconditioner '" + options.iterative.preconditioner + "' (known: ichol, jacobi)");
}

}  // namespace sqe
