// Eigen conjugate gradients with an incomplete-Cholesky or Jacobi preconditioner, a tolerance, an
// iteration cap and a warm start from the previous solution.
#include <Eigen/IterativeLinearSolvers>
#include <sstream>

#include "solvers.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

template <typename Preconditioner>
class CgSolver final : public LinearSolver {
 public:
  explicit CgSolver(const SolverOptions& options) : options_(options) {}
  std::string name() const override { return "cg"; }
  SolverStatus analyze(const Eigen::SparseMatrix<double>&) override {
    analyzed_ = true;
    last_ = Eigen::MatrixXd();
    return {};
  }
  SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (!analyzed_) return SolverStatus::failure("cg: factorize called before analyze");
    // Eigen's iterative solvers keep a reference to the matrix: keep our own copy alive.
    matrix_ = matrix;
    cg_.compute(matrix_);
    ++factorizations_;
    factored_ = cg_.info() == Eigen::Success;
    if (!factored_) return SolverStatus::failure("cg: preconditioner set-up failed (matrix not positive definite?)");
    cg_.setTolerance(options_.tolerance);
    cg_.setMaxIterations(options_.max_iterations > 0 ? options_.max_iterations : 2 * static_cast<int>(matrix.rows()));
    return {};
  }
  SolverStatus solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) override {
    if (!factored_) return SolverStatus::failure("cg: no valid preconditioner");
    const bool warm = options_.warm_start && last_.rows() == rhs.rows() && last_.cols() == rhs.cols();
    solution.resize(rhs.rows(), rhs.cols());
    SolverStatus status;
    for (Eigen::Index c = 0; c < rhs.cols(); ++c) {
      const Eigen::VectorXd b = rhs.col(c);
      solution.col(c) = warm ? Eigen::VectorXd(cg_.solveWithGuess(b, last_.col(c))) : Eigen::VectorXd(cg_.solve(b));
      status.iterations = std::max(status.iterations, static_cast<int>(cg_.iterations()));
      status.residual = std::max(status.residual, cg_.error());
      if (cg_.info() != Eigen::Success) {
        std::ostringstream msg;
        msg << "cg: no convergence in " << cg_.iterations() << " iterations (relative residual " << cg_.error()
            << ", tolerance " << options_.tolerance << ") for right-hand side " << c;
        return SolverStatus::failure(msg.str());
      }
    }
    if (!all_finite(solution)) return SolverStatus::failure("cg: solution has NaN or Inf entries");
    last_ = solution;
    return status;
  }

 private:
  SolverOptions options_;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
  Eigen::SparseMatrix<double> matrix_;
  Eigen::MatrixXd last_;
  bool analyzed_ = false, factored_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options) {
  if (options.preconditioner == "ichol")
    return std::make_unique<CgSolver<Eigen::IncompleteCholesky<double>>>(options);
  if (options.preconditioner == "jacobi")
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(options);
  throw InvalidArgument("cg: unknown preconditioner '" + options.preconditioner + "' (known: ichol, jacobi)");
}

}  // namespace sqe
