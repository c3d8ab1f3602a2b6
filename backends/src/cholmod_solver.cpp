// CHOLMOD supernodal Cholesky through Eigen's CholmodSupport; CHOLMOD's headers stay in this file.
#include <Eigen/CholmodSupport>
#include <algorithm>
#include <mutex>
#include <string>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#ifdef SQE_CHOLMOD_OPENMP_API
#include <omp.h>
#endif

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
  /// factorize on the supernodal analysis, also after a to_simplicial().
  void factorize_supernodal(const Eigen::SparseMatrix<double>& matrix) {
    if (symbolic_ && !m_cholmodFactor->is_super) {
      cholmod_free_factor(&m_cholmodFactor, &cholmod());
      m_cholmodFactor = cholmod_copy_factor(symbolic_, &cholmod());
    }
    factorize(matrix);
  }
  /// The numeric supernodal factor as a simplicial LL^T one (the same numbers), without the
  /// entries that the relaxed supernodes store as exact zeros. CHOLMOD's simplicial solve with
  /// 1-3 columns runs about twice as fast as its supernodal one (BLAS calls on small blocks).
  void to_simplicial() {
    cholmod_factor* L = m_cholmodFactor;
    if (!L || !L->is_super || L->xtype != CHOLMOD_REAL) return;
    if (!cholmod_change_factor(CHOLMOD_REAL, /*to_ll=*/1, /*to_super=*/0, /*to_packed=*/1, /*to_monotonic=*/1, L,
                               &cholmod()))
      return;  // out of memory: CHOLMOD leaves the factor as it was
    // Structurally zero entries of a relaxed supernode come out of the factorisation as exact
    // zeros (sums of products with zeros); the diagonal, first in every column, stays.
    int* p = static_cast<int*>(L->p);
    int* i = static_cast<int*>(L->i);
    int* nz = static_cast<int*>(L->nz);
    double* x = static_cast<double*>(L->x);
    int next = 0;
    for (size_t j = 0; j < L->n; ++j) {
      const int begin = p[j], end = p[j] + nz[j];
      p[j] = next;
      for (int q = begin; q < end; ++q)
        if (q == begin || x[q] != 0.0) {
          i[next] = i[q];
          x[next++] = x[q];
        }
      nz[j] = next - p[j];
    }
    p[L->n] = next;
    cholmod_reallocate_factor(static_cast<size_t>(next), L, &cholmod());  // gives the rest back
  }

 private:
  cholmod_factor* symbolic_ = nullptr;
};

/// While alive, lets OpenMP give the calling thread's parallel regions fewer threads than they
/// ask for (dynamic adjustment: no more than the idle cores). CHOLMOD's factorisation asks for
/// CHOLMOD_OMP_NUM_THREADS (4 in Debian's build) in its gather and scatter loops whatever the
/// machine; on 2 cores beside oneTBB's workers the surplus threads spin and wait (LSCM set-up
/// of a 91k-triangle disk: ~12 % of it). Those loops write disjoint entries, so the factor has
/// the same bits for any team size. The thread's setting is restored afterwards.
class FewerOpenMpThreads {
 public:
#ifdef SQE_CHOLMOD_OPENMP_API
  FewerOpenMpThreads() : was_dynamic_(omp_get_dynamic()) { omp_set_dynamic(1); }
  ~FewerOpenMpThreads() { omp_set_dynamic(was_dynamic_); }
#else
  FewerOpenMpThreads() = default;
#endif
  FewerOpenMpThreads(const FewerOpenMpThreads&) = delete;
  FewerOpenMpThreads& operator=(const FewerOpenMpThreads&) = delete;

 private:
#ifdef SQE_CHOLMOD_OPENMP_API
  int was_dynamic_;
#endif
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

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver(const DirectOptions& options, const std::string& ordering) : options_(options), ordering_(ordering) {
    llt_.cholmod().print = 0;  // a refused matrix is a status, not a message on stderr
    cholmod_start(&second_common_);
    second_common_.print = 0;
  }
  ~CholmodSolver() override { cholmod_finish(&second_common_); }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;
  std::string name() const override { return "cholmod"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    const FewerOpenMpThreads openmp;
    set_ordering(llt_.cholmod(), ordering_);
    llt_.analyze_and_keep(matrix);
    // "auto": nested dissection when AMD's factorisation would cost more than about 60 000
    // flops per unknown. Its analysis takes time in proportion to the unknowns (5-12x AMD's),
    // what it saves in proportion to the flops; on the measured systems (ASAP 250k / 1M at
    // beta 0 and 0.4, LSCM 160k / 640k, docs/benchmarks.md) AMD wins below 47 000 flops per
    // unknown and nested dissection above 70 000.
    const cholmod_common& common = llt_.cholmod();
    if (ordering_ == "auto" && llt_.info() == Eigen::Success &&
        common.fl >= kNestedDissectionFlopsPerUnknown * static_cast<double>(matrix.rows())) {
      set_ordering(llt_.cholmod(), "nesdis");
      llt_.analyze_and_keep(matrix);
    }
    if (llt_.info() == Eigen::Success) return {};
    if (llt_.cholmod().status == CHOLMOD_NOT_INSTALLED)
      return SolverStatus::failure("cholmod: symbolic analysis failed: the ordering needs METIS, which this CHOLMOD lacks");
    return SolverStatus::failure("cholmod: symbolic analysis failed");
  }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    const FewerOpenMpThreads openmp;
    llt_.factorize_supernodal(matrix);
    if (llt_.info() != Eigen::Success)
      return SolverStatus::failure(
          "cholmod: matrix is not positive definite; an unconstrained component or a degenerate element?");
    return pivot_ratio_status("cholmod", llt_.pivot_ratio(), options_, matrix.rows());
  }
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    // cholmod_solve writes to the cholmod_common (status, workspace) and Eigen's wrapper to its
    // info flag: one solve at a time.
    std::lock_guard<std::mutex> lock(solve_mutex_);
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
    llt_.to_simplicial();
  }

  DirectOptions options_;
  std::string ordering_;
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
  return std::make_unique<CholmodSolver>(options.direct, ordering);
}

}  // namespace sqe
