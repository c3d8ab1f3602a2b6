// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport; CHOLMOD's headers stay in this file.
#include <Eigen/CholmodSupport>

#include "solvers.h"

namespace sqe {
namespace {

class CholmodSolver final : public LinearSolver {
 public:
  std::string name() const override { return "cholmod"; }
  SolverStatus analyze(const Eigen::SparseMatrix<double>& matrix) override {
    llt_.analyzePattern(matrix);
    analyzed_ = llt_.info() == Eigen::Success;
    return analyzed_ ? SolverStatus{} : SolverStatus::failure("cholmod: symbolic analysis failed");
  }
  SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (!analyzed_) return SolverStatus::failure("cholmod: factorize called before analyze");
    llt_.factorize(matrix);
    ++factorizations_;
    factored_ = llt_.info() == Eigen::Success;
    if (!factored_)
      return SolverStatus::failure(
          "cholmod: matrix is not positive definite; an unconstrained component or a degenerate element?");
    return {};
  }
  SolverStatus solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) override {
    if (!factored_) return SolverStatus::failure("cholmod: no valid factorisation");
    solution = llt_.solve(rhs);
    if (llt_.info() != Eigen::Success) return SolverStatus::failure("cholmod: solve failed");
    if (!all_finite(solution)) return SolverStatus::failure("cholmod: solution has NaN or Inf entries");
    return {};
  }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt_;
  bool analyzed_ = false, factored_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver() { return std::make_unique<CholmodSolver>(); }

}  // namespace sqe
