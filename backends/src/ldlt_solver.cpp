// Eigen SimplicialLDLT with AMD ordering.
#include <Eigen/SparseCholesky>
#include <sstream>

#include "solvers.h"

namespace sqe {
namespace {

class LdltSolver final : public LinearSolver {
 public:
  explicit LdltSolver(const DirectOptions& options) : options_(options) {}
  std::string name() const override { return "ldlt"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    ldlt_.analyzePattern(matrix);
    return ldlt_.info() == Eigen::Success ? SolverStatus{} : SolverStatus::failure("ldlt: symbolic analysis failed");
  }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    ldlt_.factorize(matrix);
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
    // min D / max D, no square root: the number cholmod_rcond gives for CHOLMOD's LL^T factor.
    SolverStatus status = pivot_ratio_status("ldlt", d.minCoeff() / d.maxCoeff(), options_, matrix.rows());
    status.factor_entries = ldlt_.matrixL().nestedExpression().nonZeros() + d.size();
    return status;
  }
  // SimplicialLDLT's solve only reads the factor: safe concurrently.
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    solution = ldlt_.solve(rhs);
    if (ldlt_.info() != Eigen::Success) return SolverStatus::failure("ldlt: solve failed");
    return {};
  }

  DirectOptions options_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options) {
  return std::make_unique<LdltSolver>(options.direct);
}

}  // namespace sqe
