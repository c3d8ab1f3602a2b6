// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport; CHOLMOD's headers stay in this file.
#include <Eigen/CholmodSupport>
#include <mutex>

#include "solvers.h"

namespace sqe {
namespace {

/// Eigen's wrapper plus CHOLMOD's pivot-ratio estimate, which tells a numerically singular
/// matrix (round-off pivots) from a positive definite one.
class SupernodalLlt : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  /// (min diag L / max diag L)^2 of the LL^T factor (cholmod_rcond), which is min D / max D of
  /// the equivalent LDL^T factor: the measure the ldlt backend reports.
  double pivot_ratio() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
};

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const DirectOptions& options) : options_(options) {
    llt_.cholmod().print = 0;  // a refused matrix is a status, not a message on stderr
  }
  std::string name() const override { return "cholmod"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    llt_.analyzePattern(matrix);
    return llt_.info() == Eigen::Success ? SolverStatus{} : SolverStatus::failure("cholmod: symbolic analysis failed");
  }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    llt_.factorize(matrix);
    if (llt_.info() != Eigen::Success)
      return SolverStatus::failure(
          "cholmod: matrix is not positive definite; an unconstrained component or a degenerate element?");
    return pivot_ratio_status("cholmod", llt_.pivot_ratio(), options_, matrix.rows());
  }
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    // cholmod_solve writes to the cholmod_common (status, workspace) and Eigen's wrapper to its
    // info flag: one solve at a time.
    std::lock_guard<std::mutex> lock(solve_mutex_);
    solution = llt_.solve(rhs);
    if (llt_.info() != Eigen::Success) return SolverStatus::failure("cholmod: solve failed");
    return {};
  }

  DirectOptions options_;
  SupernodalLlt llt_;
  mutable std::mutex solve_mutex_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options) {
  return std::make_unique<CholmodSolver>(options.direct);
}

}  // namespace sqe
