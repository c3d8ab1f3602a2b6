// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport; CHOLMOD's headers stay in this file.
#include <Eigen/CholmodSupport>
#include <algorithm>
#include <mutex>
#include <string>

#include "solvers.h"
#include "sqe/errors.h"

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

/// Makes cholmod_analyze use the ordering `name` of cholmod_orderings(); "auto" starts with amd.
void set_ordering(cholmod_common& common, const std::string& name) {
  if (name == "default") {
    common.nmethods = 0;  // CHOLMOD's own strategy: AMD, then METIS when AMD's fill looks high
    return;
  }
  common.nmethods = 1;
  common.method[0].ordering = name == "metis" ? CHOLMOD_METIS : name == "nesdis" ? CHOLMOD_NESDIS : CHOLMOD_AMD;
  common.postorder = 1;
}

/// nnz of the lower triangle (diagonal included) of a matrix that stores both triangles.
double lower_nonzeros(const Eigen::SparseMatrix<double>& matrix) {
  double count = 0;
  for (Eigen::Index col = 0; col < matrix.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, col); it; ++it) count += it.row() >= col;
  return count;
}

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver(const DirectOptions& options, const std::string& ordering) : options_(options), ordering_(ordering) {
    llt_.cholmod().print = 0;  // a refused matrix is a status, not a message on stderr
  }
  std::string name() const override { return "cholmod"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    set_ordering(llt_.cholmod(), ordering_);
    llt_.analyzePattern(matrix);
    // "auto": CHOLMOD's own test of AMD's fill (its default then tries METIS as well); nested
    // dissection alone is then faster to compute and fills as little (docs/benchmarks.md).
    const cholmod_common& common = llt_.cholmod();
    if (ordering_ == "auto" && llt_.info() == Eigen::Success && common.fl >= 500 * common.lnz &&
        common.lnz >= 5 * lower_nonzeros(matrix)) {
      set_ordering(llt_.cholmod(), "nesdis");
      llt_.analyzePattern(matrix);
    }
    if (llt_.info() == Eigen::Success) return {};
    if (llt_.cholmod().status == CHOLMOD_NOT_INSTALLED)
      return SolverStatus::failure("cholmod: symbolic analysis failed: the ordering needs METIS, which this CHOLMOD lacks");
    return SolverStatus::failure("cholmod: symbolic analysis failed");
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
  std::string ordering_;
  SupernodalLlt llt_;
  mutable std::mutex solve_mutex_;
};

}  // namespace

const char* const default_cholmod_ordering = "auto";

std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options) {
  std::string ordering = default_cholmod_ordering;
  if (auto it = options.backend.find("ordering"); it != options.backend.end()) {
    const auto& names = cholmod_orderings();
    if (std::find(names.begin(), names.end(), it->second) == names.end()) {
      std::string known;
      for (const std::string& name : names) known += (known.empty() ? "" : ", ") + name;
      throw InvalidArgument("cholmod: unknown ordering '" + it->second + "' (known: " + known + ")");
    }
    ordering = it->second;
  }
  return std::make_unique<CholmodSolver>(options.direct, ordering);
}

}  // namespace sqe
