// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport; CHOLMOD's headers stay in this file.
#include <Eigen/CholmodSupport>

#include "solvers.h"

namespace sqe {
namespace {

/// Eigen's wrapper plus CHOLMOD's pivot-ratio estimate, which tells a numerically singular
/// matrix (round-off pivots) from a positive definite one.
class SupernodalLlt : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  /// min(diag L) / max(diag L).
  double reciprocal_condition_estimate() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
};

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(double singular_pivot_ratio) : singular_pivot_ratio_(singular_pivot_ratio) {}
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
    const double rcond = llt_.reciprocal_condition_estimate();
    if (!(rcond > singular_pivot_ratio_)) {
      factored_ = false;
      return SolverStatus::failure(singular_message("cholmod", rcond));
    }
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
  SupernodalLlt llt_;
  double singular_pivot_ratio_;
  bool analyzed_ = false, factored_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options) {
  return std::make_unique<CholmodSolver>(options.singular_pivot_ratio);
}

}  // namespace sqe
