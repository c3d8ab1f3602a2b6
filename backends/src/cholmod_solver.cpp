// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport, whole or split in two halves
// (cholmod_bisected.h); CHOLMOD's headers stay in the backend's private files.
#include <Eigen/CholmodSupport>
#include <algorithm>
#include <limits>
#include <mutex>
#include <string>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "cholmod_bisected.h"
#include "cholmod_support.h"
#include "openblas_threads.h"
#include "solvers.h"
#include "sqe/parallelism.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

/// Eigen's wrapper plus CHOLMOD's pivot-ratio estimate, which tells a numerically singular
/// matrix (round-off pivots) from a positive definite one.
class SupernodalLlt : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  SupernodalLlt() = default;
  SupernodalLlt(const SupernodalLlt&) = delete;
  SupernodalLlt& operator=(const SupernodalLlt&) = delete;
  ~SupernodalLlt() { cholmod_free_factor(&symbolic_, &cholmod()); }

  /// (min diag L / max diag L)^2 of the LL^T factor (cholmod_rcond), which is min D / max D of
  /// the equivalent LDL^T factor: the measure the ldlt backend reports.
  double pivot_ratio() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
  /// The values the numeric factor stores (SolverStatus::factor_entries).
  long long factor_entries() const { return factor_values(m_cholmodFactor); }

  /// True once to_simplicial() has run on the current factor.
  bool is_simplicial() const { return m_cholmodFactor && !m_cholmodFactor->is_super; }

  /// X = A^-1 B on the current factor with the workspace of `common` (not necessarily this
  /// object's own: solves with different commons may run at the same time, the factor is only
  /// read). False when CHOLMOD fails.
  bool solve_with(cholmod_common& common, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> X) const {
    Eigen::MatrixXd copy = B;  // CHOLMOD takes a non-const view
    cholmod_dense b = Eigen::viewAsCholmod(copy);
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, m_cholmodFactor, &b, &common);
    if (!x) return false;
    X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), B.rows(), B.cols());
    cholmod_free_dense(&x, &common);
    return true;
  }

  /// analyzePattern, and a copy of the symbolic supernodal factor (its structure only: small)
  /// for the factorisations after a to_simplicial().
  void analyze_and_keep(const Eigen::SparseMatrix<double>& matrix) {
    cholmod_free_factor(&symbolic_, &cholmod());
    analyzePattern(matrix);
    if (info() == Eigen::Success) symbolic_ = cholmod_copy_factor(m_cholmodFactor, &cholmod());
  }
  /// Frees the analysis (and any factor): the solver factorises some other way now.
  void release() {
    cholmod_free_factor(&symbolic_, &cholmod());
    if (m_cholmodFactor) cholmod_free_factor(&m_cholmodFactor, &cholmod());
    m_cholmodFactor = nullptr;
    m_isInitialized = false;
  }
  /// factorize on the supernodal analysis, also after a to_simplicial().
  void factorize_supernodal(const Eigen::SparseMatrix<double>& matrix) {
    restore_supernodal_analysis(m_cholmodFactor, symbolic_, &cholmod());
    factorize(matrix);
  }
  /// The numeric supernodal factor as a simplicial LL^T one without the relaxed supernodes'
  /// zeros (make_simplicial_without_zeros).
  void to_simplicial() { make_simplicial_without_zeros(m_cholmodFactor, &cholmod()); }

 private:
  cholmod_factor* symbolic_ = nullptr;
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

/// "auto" orders with nested dissection from this many flops of AMD's factor per unknown on.
constexpr double kNestedDissectionFlopsPerUnknown = 6e4;

/// split=auto splits the factorisation in two halves (cholmod_bisected.h) from this many
/// unknowns on, when ordering is auto. Below it METIS's bisection costs about what the second
/// thread saves (docs/benchmarks.md). The choice reads the size alone: on an idle machine the
/// split wins on every system measured, on a loaded one it loses a little (its extra CPU).
constexpr Eigen::Index kSplitFromUnknowns = 50000;
/// The largest separator split=auto takes: its dense blocks (S and the two T_k) take 24 s^2
/// bytes; the separators of the meshes the benchmarks run are well below it (docs/benchmarks.md).
constexpr Eigen::Index kLargestAutoSeparator = 4000;
/// split=auto also factorises whole when the separator's dense step (~s^3 flops) would exceed
/// this share of the halves' factorisation flops.
constexpr double kLargestDenseShare = 0.25;
/// The largest separator split=always takes (memory: 24 s^2 bytes).
constexpr Eigen::Index kLargestSeparator = 6000;

/// `matrix`, or a compressed copy of it kept in `copy` when it is not: the split reads the
/// arrays of a compressed matrix, and the positions of its values.
const Eigen::SparseMatrix<double>& compressed(const Eigen::SparseMatrix<double>& matrix,
                                              Eigen::SparseMatrix<double>& copy) {
  if (matrix.isCompressed()) return matrix;
  copy = matrix;
  copy.makeCompressed();
  return copy;
}

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver(const DirectOptions& options, const std::string& ordering, const std::string& split)
      : options_(options), ordering_(ordering), split_mode_(split) {
    llt_.cholmod().print = 0;  // a refused matrix is a status, not a message on stderr
    cholmod_start(&second_common_);
    second_common_.print = 0;
  }
  ~CholmodSolver() override { cholmod_finish(&second_common_); }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;
  std::string name() const override { return "cholmod"; }

 private:
  /// The split factorisation of `matrix` (split=always: any separator; auto: the limits above),
  /// null when it is not made (`why_not` says why).
  std::unique_ptr<BisectedCholesky> analyze_split(const Eigen::SparseMatrix<double>& matrix, std::string* why_not) const {
    const bool always = split_mode_ == "always";
    Eigen::SparseMatrix<double> copy;
    return BisectedCholesky::analyze(compressed(matrix, copy), always ? kLargestSeparator : kLargestAutoSeparator,
                                     always ? std::numeric_limits<double>::infinity() : kLargestDenseShare,
                                     kNestedDissectionFlopsPerUnknown, why_not);
  }

  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    split_.reset();
    if (split_mode_ == "always") {
      std::string why_not;
      split_ = analyze_split(matrix, &why_not);
      if (split_) return {};
      return SolverStatus::failure("cholmod: split=always: " + why_not);
    }
    const FewerOpenMpThreads openmp;
    // split=auto: the split for a large matrix (the choice depends on the matrix alone: the
    // same bits for any thread count); the whole factorisation when the split declines.
    if (split_mode_ == "auto" && ordering_ == "auto" && matrix.rows() >= kSplitFromUnknowns) {
      std::string why_not;
      split_ = analyze_split(matrix, &why_not);
      if (split_) return {};
    }
    set_ordering(llt_.cholmod(), ordering_);
    llt_.analyze_and_keep(matrix);
    const double rows = static_cast<double>(matrix.rows());
    const cholmod_common& common = llt_.cholmod();
    // "auto": nested dissection when AMD's factorisation would cost more than about 60 000
    // flops per unknown. Its analysis takes time in proportion to the unknowns (several times
    // AMD's), what it saves in proportion to the flops, so it pays only for dense enough
    // factors (docs/benchmarks.md has the systems this threshold was chosen on).
    if (ordering_ == "auto" && llt_.info() == Eigen::Success && common.fl >= kNestedDissectionFlopsPerUnknown * rows) {
      set_ordering(llt_.cholmod(), "nesdis");
      llt_.analyze_and_keep(matrix);
    }
    if (llt_.info() == Eigen::Success) return {};
    if (llt_.cholmod().status == CHOLMOD_NOT_INSTALLED)
      return SolverStatus::failure("cholmod: symbolic analysis failed: the ordering needs METIS, which this CHOLMOD lacks");
    return SolverStatus::failure("cholmod: symbolic analysis failed");
  }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (split_) {
      Eigen::SparseMatrix<double> copy;
      return split_->factorize(compressed(matrix, copy), options_);
    }
    const FewerOpenMpThreads openmp;
    const SingleThreadedBlas blas;
    llt_.factorize_supernodal(matrix);
    if (llt_.info() != Eigen::Success)
      return SolverStatus::failure(
          "cholmod: matrix is not positive definite; an unconstrained component or a degenerate element?");
    SolverStatus status = pivot_ratio_status("cholmod", llt_.pivot_ratio(), options_, matrix.rows());
    status.factor_entries = llt_.factor_entries();
    return status;
  }
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    // cholmod_solve writes to the cholmod_common (status, workspace) and Eigen's wrapper to its
    // info flag: one solve at a time.
    std::lock_guard<std::mutex> lock(solve_mutex_);
    if (split_) {
      if (!split_->solve(rhs, solution)) return SolverStatus::failure("cholmod: solve failed");
      return {};
    }
    if (llt_.is_simplicial() && rhs.cols() >= 2 && active_thread_count() >= 2) {
      // The simplicial solve is serial and gives every column the same bits whether it is
      // solved alone or with others (test): two threads take half the columns each, one with
      // the second workspace.
      const Eigen::Index first = (rhs.cols() + 1) / 2, rest = rhs.cols() - first;
      solution.resize(rhs.rows(), rhs.cols());
      bool ok[2] = {false, false};
      // Isolated: while it waits, this thread (holding solve_mutex_) must not pick up another
      // task of the caller's, which could be a solve on this solver.
      tbb::this_task_arena::isolate([&] {
        tbb::parallel_invoke(
            [&] { ok[0] = llt_.solve_with(llt_.cholmod(), rhs.leftCols(first), solution.leftCols(first)); },
            [&] { ok[1] = llt_.solve_with(second_common_, rhs.rightCols(rest), solution.rightCols(rest)); });
      });
      if (!ok[0] || !ok[1]) return SolverStatus::failure("cholmod: solve failed");
      return {};
    }
    solution = llt_.solve(rhs);
    if (llt_.info() != Eigen::Success) return SolverStatus::failure("cholmod: solve failed");
    return {};
  }
  void do_prepare_repeated_solves() const override {
    std::lock_guard<std::mutex> lock(solve_mutex_);
    if (split_)
      split_->make_simplicial();
    else
      llt_.to_simplicial();
  }

  DirectOptions options_;
  std::string ordering_;
  std::string split_mode_;                   // "auto", "always", "never"
  std::unique_ptr<BisectedCholesky> split_;  // the split factorisation, when analyze made one
  mutable SupernodalLlt llt_;  // to_simplicial changes the factor's form under solve_mutex_
  mutable std::mutex solve_mutex_;
  mutable cholmod_common second_common_;  // workspace of the second thread's columns, under solve_mutex_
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
  std::string split = "auto";
  if (auto it = options.backend.find("split"); it != options.backend.end()) {
    if (it->second != "auto" && it->second != "always" && it->second != "never")
      throw InvalidArgument("cholmod: unknown split '" + it->second + "' (known: auto, always, never)");
    split = it->second;
  }
  if (split == "always" && ordering != "auto")
    throw InvalidArgument("cholmod: split=always orders the halves itself (AMD or nested dissection); it takes no ordering=" +
                          ordering);
  return std::make_unique<CholmodSolver>(options.direct, ordering, split);
}

}  // namespace sqe
