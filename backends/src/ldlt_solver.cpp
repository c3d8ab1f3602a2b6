// Eigen SimplicialLDLT with AMD ordering.
#include <Eigen/SparseCholesky>
#include <cmath>
#include <sstream>

#include "solvers.h"

namespace sqe {
namespace {

class LdltSolver final : public LinearSolver {
 public:
  explicit LdltSolver(double singular_pivot_ratio) : singular_pivot_ratio_(singular_pivot_ratio) {}
  std::string name() const override { return "ldlt"; }
  SolverStatus analyze(const Eigen::SparseMatrix<double>& matrix) override {
    ldlt_.analyzePattern(matrix);
    analyzed_ = ldlt_.info() == Eigen::Success;
    return analyzed_ ? SolverStatus{} : SolverStatus::failure("ldlt: symbolic analysis failed");
  }
  SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (!analyzed_) return SolverStatus::failure("ldlt: factorize called before analyze");
    ldlt_.factorize(matrix);
    ++factorizations_;
    factored_ = false;
    if (ldlt_.info() != Eigen::Success) return SolverStatus::failure("ldlt: numerical factorisation failed");
    // LDLT also factorises indefinite matrices: positive definiteness needs D > 0.
    const Eigen::VectorXd d = ldlt_.vectorD();
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (!(d(i) > 0.0)) {
        std::ostringstream msg;
        msg << "ldlt: matrix is not positive definite (pivot " << i << " of the permuted matrix is " << d(i)
            << "); an unconstrained component or a degenerate element?";
        return SolverStatus::failure(msg.str());
      }
    // D = diag(L_llt)^2: the same pivot ratio CHOLMOD reports.
    const double rcond = std::sqrt(d.minCoeff() / d.maxCoeff());
    if (!(rcond > singular_pivot_ratio_)) return SolverStatus::failure(singular_message("ldlt", rcond));
    factored_ = true;
    return {};
  }
  SolverStatus solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) override {
    if (!factored_) return SolverStatus::failure("ldlt: no valid factorisation");
    solution = ldlt_.solve(rhs);
    if (ldlt_.info() != Eigen::Success) return SolverStatus::failure("ldlt: solve failed");
    if (!all_finite(solution)) return SolverStatus::failure("ldlt: solution has NaN or Inf entries");
    return {};
  }

 private:
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  double singular_pivot_ratio_;
  bool analyzed_ = false, factored_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options) {
  return std::make_unique<LdltSolver>(options.singular_pivot_ratio);
}

}  // namespace sqe
