#include "sqe/backends/petsc_solver.h"

#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <type_traits>

#include "petsc_options.h"
#include "petsc_runtime.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

static_assert(std::is_same_v<PetscScalar, double>, "the petsc backend needs PETSc built with real double scalars");

/// A direct solve whose relative residual |A x - b| / |b| is above this is reported as failed:
/// the factorisation of a (numerically) singular matrix, whose pivots MUMPS does not report.
constexpr double direct_residual_limit = 1e-6;

/// The rows [begin, end) of an n-row matrix this process owns: PETSc's default split of the
/// n / block blocks of `block` rows, blocks / size each and one more on the first blocks % size
/// ranks (n is a multiple of block).
struct OwnedRows {
  PetscInt begin = 0, end = 0;
};

OwnedRows owned_rows(PetscInt n, const SolverProcesses& p, PetscInt block) {
  const PetscInt blocks = n / block, base = blocks / p.size, extra = blocks % p.size;
  OwnedRows rows;
  rows.begin = block * (p.rank * base + std::min<PetscInt>(p.rank, extra));
  rows.end = rows.begin + block * (base + (p.rank < extra ? 1 : 0));
  return rows;
}

/// True when the pattern of `matrix` (n x n, symmetric) is made of b x b blocks: n is a multiple
/// of b and the columns b k .. b k + b - 1 have the same rows once divided by b. Then the b
/// unknowns of a block are taken for one node's (x, y[, z]) by AMG.
bool pattern_has_blocks(const Eigen::SparseMatrix<double>& matrix, Eigen::Index b) {
  const Eigen::Index n = matrix.cols();
  if (n < b || n % b != 0) return false;
  std::vector<Eigen::Index> first, other;
  auto block_rows = [&](Eigen::Index column, std::vector<Eigen::Index>& rows) {
    rows.clear();
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, column); it; ++it)
      if (rows.empty() || rows.back() != it.row() / b) rows.push_back(it.row() / b);
  };
  for (Eigen::Index k = 0; k < n; k += b) {
    block_rows(k, first);
    for (Eigen::Index j = 1; j < b; ++j) {
      block_rows(k + j, other);
      if (other != first) return false;
    }
  }
  return true;
}

/// MUMPS's name of its ICNTL(7) / INFOG(7) ordering code.
std::string mumps_ordering_name(PetscInt code) {
  for (const auto& o : mumps_orderings())
    if (o.parallel_tool == 0 && o.icntl7 == code) return o.name;
  return "code " + std::to_string(code);
}

/// "petsc: what: message" as a failure status.
SolverStatus failed(const std::string& what) { return SolverStatus::failure("petsc: " + what); }

/// A PETSc option (no prefix) set for the life of this object and removed after, unless the
/// options (PETSC_OPTIONS) have it already: PETSC_OPTIONS's choice wins, and nothing is left
/// for other solvers. `name` null: nothing.
class TemporaryOption {
 public:
  TemporaryOption(const char* name, const std::string& value) {
    if (!name) return;
    PetscBool given = PETSC_FALSE;
    petsc_check(PetscOptionsHasName(nullptr, nullptr, name, &given), "PetscOptionsHasName");
    if (given) return;
    petsc_check(PetscOptionsSetValue(nullptr, name, value.c_str()), "PetscOptionsSetValue");
    name_ = name;
  }
  TemporaryOption(TemporaryOption&& other) noexcept : name_(std::move(other.name_)) { other.name_.clear(); }
  TemporaryOption(const TemporaryOption&) = delete;
  TemporaryOption& operator=(const TemporaryOption&) = delete;
  TemporaryOption& operator=(TemporaryOption&&) = delete;
  ~TemporaryOption() {
    if (!name_.empty()) PetscOptionsClearValue(nullptr, name_.c_str());
  }

 private:
  std::string name_;
};

class PetscSolver final : public LinearSolver {
 public:
  explicit PetscSolver(PetscChoice choice) : choice_(std::move(choice)), processes_(petsc_processes()) {}
  ~PetscSolver() override { release(); }
  std::string name() const override { return "petsc"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    try {
      release();
      if (choice_.direct == "petsc" && processes_.size > 1)
        return failed("direct=petsc is PETSc's sequential Cholesky: use direct=mumps on " +
                      std::to_string(processes_.size) + " processes");
      const auto n = static_cast<PetscInt>(matrix.rows());
      block_ = agreed_block_size(matrix);
      if (n % block_ != 0)
        return failed("block=" + std::to_string(block_) + " does not divide the " + std::to_string(n) + " unknowns");
      rows_ = owned_rows(n, processes_, block_);
      if (sums_) {
        create_summed_matrix(matrix);
      } else {
        create_owned_rows_matrix(matrix);
      }
      petsc_check(MatSetOption(A_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
      petsc_check(MatSetOption(A_, MAT_SPD, PETSC_TRUE), "MatSetOption");
      petsc_check(MatSetOption(A_, MAT_SPD_ETERNAL, PETSC_TRUE), "MatSetOption");
      petsc_check(MatCreateVecs(A_, &x_, &b_), "MatCreateVecs");
      petsc_check(VecDuplicate(b_, &r_), "VecDuplicate");
      petsc_check(VecScatterCreateToAll(x_, &to_all_, &all_), "VecScatterCreateToAll");
      petsc_check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
      configure_ksp();
      return {};
    } catch (const Error& e) {
      release();
      return SolverStatus::failure(e.what());
    }
  }

  bool do_sum_over_processes() override {
    sums_ = true;
    return true;
  }

  /// A_ for a global matrix of which this process keeps its rows, preallocated from them.
  void create_owned_rows_matrix(const Eigen::SparseMatrix<double>& matrix) {
    const auto n = static_cast<PetscInt>(matrix.rows());
    // Row i of the symmetric matrix is its column i (both triangles stored).
    const PetscInt local = rows_.end - rows_.begin;
    std::vector<PetscInt> diagonal(local, 0), off_diagonal(local, 0);
    for (PetscInt i = rows_.begin; i < rows_.end; ++i)
      for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, i); it; ++it) {
        const bool own = it.row() >= rows_.begin && it.row() < rows_.end;
        ++(own ? diagonal : off_diagonal)[i - rows_.begin];
      }
    petsc_check(MatCreateAIJ(PETSC_COMM_WORLD, local, local, n, n, 0, diagonal.data(), 0, off_diagonal.data(), &A_),
                "MatCreateAIJ");
    petsc_check(MatSetBlockSize(A_, block_), "MatSetBlockSize");
  }

  /// The block size of choice_ for `matrix` (the whole matrix, or this process's share of it),
  /// the same on every process: a block size found from the pattern only when every process's
  /// pattern has it.
  PetscInt agreed_block_size(const Eigen::SparseMatrix<double>& matrix) const {
    if (choice_.block > 0) return choice_.block;
    for (int b : {2, 3}) {
      int has = pattern_has_blocks(matrix, b) ? 1 : 0;
      if (processes_.size > 1)
        petsc_check(MPI_Allreduce(MPI_IN_PLACE, &has, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD), "MPI_Allreduce");
      if (has) return b;
    }
    return 1;
  }

  /// A_ for the sum over the processes of their shares: preallocated from the union of the
  /// shares' patterns (PETSc's preallocator sends the entries of other processes' rows to them).
  void create_summed_matrix(const Eigen::SparseMatrix<double>& share) {
    const auto n = static_cast<PetscInt>(share.rows());
    const PetscInt local = rows_.end - rows_.begin;
    Mat pattern = nullptr;
    petsc_check(MatCreate(PETSC_COMM_WORLD, &pattern), "MatCreate");
    try {
      petsc_check(MatSetSizes(pattern, local, local, n, n), "MatSetSizes");
      petsc_check(MatSetBlockSize(pattern, block_), "MatSetBlockSize");
      petsc_check(MatSetType(pattern, MATPREALLOCATOR), "MatSetType");
      petsc_check(MatSetUp(pattern), "MatSetUp");
      add_share(pattern, share);
      petsc_check(MatAssemblyBegin(pattern, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
      petsc_check(MatAssemblyEnd(pattern, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
      petsc_check(MatCreate(PETSC_COMM_WORLD, &A_), "MatCreate");
      petsc_check(MatSetSizes(A_, local, local, n, n), "MatSetSizes");
      petsc_check(MatSetBlockSize(A_, block_), "MatSetBlockSize");
      petsc_check(MatSetType(A_, MATAIJ), "MatSetType");
      petsc_check(MatPreallocatorPreallocate(pattern, PETSC_TRUE, A_), "MatPreallocatorPreallocate");
    } catch (...) {
      MatDestroy(&pattern);
      throw;
    }
    MatDestroy(&pattern);
  }

  /// Adds this process's share (symmetric, both triangles: column j is row j) into `target`,
  /// rows of other processes included (PETSc stashes and sends them at assembly).
  static void add_share(Mat target, const Eigen::SparseMatrix<double>& share) {
    std::vector<PetscInt> columns;
    std::vector<PetscScalar> values;
    for (PetscInt j = 0; j < static_cast<PetscInt>(share.cols()); ++j) {
      columns.clear();
      values.clear();
      for (Eigen::SparseMatrix<double>::InnerIterator it(share, j); it; ++it) {
        columns.push_back(static_cast<PetscInt>(it.row()));
        values.push_back(it.value());
      }
      if (columns.empty()) continue;
      petsc_check(MatSetValues(target, 1, &j, static_cast<PetscInt>(columns.size()), columns.data(), values.data(),
                               ADD_VALUES),
                  "MatSetValues (a pattern other than the analysed one?)");
    }
  }

  void configure_ksp() {
    PC pc = nullptr;
    petsc_check(KSPGetPC(ksp_, &pc), "KSPGetPC");
    if (!choice_.direct.empty()) {
      petsc_check(KSPSetType(ksp_, KSPPREONLY), "KSPSetType");
      petsc_check(PCSetType(pc, PCCHOLESKY), "PCSetType");
      if (choice_.direct == "mumps") {
        petsc_check(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
      } else {
        petsc_check(PCFactorSetMatSolverType(pc, MATSOLVERPETSC), "PCFactorSetMatSolverType");
        petsc_check(PCFactorSetMatOrderingType(pc, MATORDERINGND), "PCFactorSetMatOrderingType");
      }
    } else {
      petsc_check(KSPSetType(ksp_, KSPCG), "KSPSetType");
      // rtol on |A x - b| / |b|, as the other iterative backend measures it.
      petsc_check(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
      petsc_check(KSPSetTolerances(ksp_, choice_.rtol, 0.0, PETSC_DEFAULT, choice_.max_iterations), "KSPSetTolerances");
      if (choice_.pc == "gamg") {
        petsc_check(PCSetType(pc, PCGAMG), "PCSetType");
      } else if (choice_.pc == "hypre") {
        petsc_check(PCSetType(pc, PCHYPRE), "PCSetType");
        petsc_check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
      } else {
        petsc_check(PCSetType(pc, choice_.pc == "jacobi" ? PCJACOBI : PCNONE), "PCSetType");
      }
    }
    // BoomerAMG coarsens the nodes of `block_` unknowns together (GAMG reads the matrix's block
    // size itself); PCHYPRE has this only as an option.
    const bool nodal = choice_.pc == "hypre" && block_ > 1;
    const TemporaryOption nodal_coarsening(nodal ? "-pc_hypre_boomeramg_nodal_coarsen" : nullptr, "1");
    petsc_check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
  }

  /// The options that set MUMPS's ordering of choice_, read by its first analysis (options, not
  /// MatMumpsSetIcntl: PETSc 3.18 resets a cached ICNTL(7) to 7 on one process).
  std::vector<TemporaryOption> mumps_ordering_options() const {
    std::vector<TemporaryOption> options;
    const MumpsOrdering& ordering = mumps_ordering(choice_.ordering);
    if (ordering.parallel_tool > 0) {
      options.emplace_back("-mat_mumps_icntl_28", "2");
      options.emplace_back("-mat_mumps_icntl_29", std::to_string(ordering.parallel_tool));
    } else {
      options.emplace_back("-mat_mumps_icntl_7", std::to_string(ordering.icntl7));
    }
    return options;
  }

  /// Empty when MUMPS ordered with the ordering asked for (auto: any), else why not: a sequential
  /// ordering this MUMPS was built without falls back to another (INFOG(7) tells which).
  std::string mumps_ordering_mismatch(PC pc) const {
#ifdef PETSC_HAVE_MUMPS
    const MumpsOrdering& asked = mumps_ordering(choice_.ordering);
    if (asked.parallel_tool > 0 || asked.icntl7 == 7) return "";
    Mat factor = nullptr;
    PetscInt used = 0, icntl7 = 0;
    petsc_check(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
    petsc_check(MatMumpsGetInfog(factor, 7, &used), "MatMumpsGetInfog");
    petsc_check(MatMumpsGetIcntl(factor, 7, &icntl7), "MatMumpsGetIcntl");
    if (icntl7 != asked.icntl7 || used == asked.icntl7) return "";  // PETSC_OPTIONS chose another
    return "ordering=" + asked.name + " is not in this MUMPS (it ordered with " + mumps_ordering_name(used) +
           " instead): use one it has, e.g. ordering=amf";
#else
    (void)pc;
    return "";
#endif
  }

  SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (!A_) return failed("factorize without a successful analyze");
    try {
      std::vector<PetscInt> columns;
      std::vector<PetscScalar> values;
      if (sums_) {
        petsc_check(MatZeroEntries(A_), "MatZeroEntries");
        add_share(A_, matrix);
      }
      for (PetscInt i = rows_.begin; !sums_ && i < rows_.end; ++i) {
        columns.clear();
        values.clear();
        for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, i); it; ++it) {
          columns.push_back(static_cast<PetscInt>(it.row()));
          values.push_back(it.value());
        }
        petsc_check(MatSetValues(A_, 1, &i, static_cast<PetscInt>(columns.size()), columns.data(), values.data(),
                                 INSERT_VALUES),
                    "MatSetValues (a pattern other than the analysed one?)");
      }
      petsc_check(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
      petsc_check(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
      // Same matrix, new values: the PC keeps its symbolic analysis (ordering, MUMPS's analysis).
      petsc_check(KSPSetOperators(ksp_, A_, A_), "KSPSetOperators");
      PC pc = nullptr;
      petsc_check(KSPGetPC(ksp_, &pc), "KSPGetPC");
      std::vector<TemporaryOption> ordering;
      if (choice_.direct == "mumps" && !mumps_analysed_) ordering = mumps_ordering_options();
      mumps_analysed_ = true;
      const std::string step = choice_.direct.empty()       ? "preconditioner set-up"
                               : choice_.direct == "mumps" ? "factorisation (MUMPS, ordering=" + choice_.ordering + ")"
                                                           : "factorisation";
      petsc_check(KSPSetUp(ksp_), step.c_str());
      ordering.clear();
      PCFailedReason reason = PC_NOERROR;
      petsc_check(PCGetFailedReason(pc, &reason), "PCGetFailedReason");
      if (reason != PC_NOERROR) {
        factored_ = false;
        if (choice_.direct == "mumps" && mumps_infog(pc, 1) == -38)  // MUMPS: the ordering tool is missing
          return failed("ordering=" + choice_.ordering + " is not in this MUMPS (INFOG(1) = -38): use a sequential one, e.g. ordering=amf");
        return failed(std::string(choice_.direct.empty() ? "preconditioner set-up" : "factorisation") +
                      " failed (" + PCFailedReasons[reason] + "): matrix not positive definite or singular?");
      }
      if (choice_.direct == "mumps") {
        const std::string mismatch = mumps_ordering_mismatch(pc);
        if (!mismatch.empty()) {
          factored_ = false;
          return failed(mismatch);
        }
      }
      if (choice_.direct == "mumps" && negative_pivots(pc) > 0) {
        factored_ = false;
        return failed("factorisation has negative pivots: matrix not positive definite");
      }
      factored_ = true;
      return {};
    } catch (const Error& e) {
      factored_ = false;
      return SolverStatus::failure(e.what());
    }
  }

  /// MUMPS's INFOG(`which`) of the factor of `pc` (0 without MUMPS).
  static PetscInt mumps_infog(PC pc, PetscInt which) {
    PetscInt value = 0;
#ifdef PETSC_HAVE_MUMPS
    Mat factor = nullptr;
    petsc_check(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
    petsc_check(MatMumpsGetInfog(factor, which, &value), "MatMumpsGetInfog");
#else
    (void)pc, (void)which;
#endif
    return value;
  }

  /// MUMPS's number of negative pivots of the factor of `pc` (INFOG(12)).
  static PetscInt negative_pivots(PC pc) { return mumps_infog(pc, 12); }

  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!factored_) return failed("solve without a valid factorisation");
    try {
      const Eigen::Index n = rhs.rows(), m = rhs.cols();
      const bool warm = choice_.direct.empty() && choice_.warm_start && solution.rows() == n && solution.cols() == m;
      Eigen::MatrixXd result(n, m);
      SolverStatus status;
      for (Eigen::Index c = 0; c < m; ++c) {
        if (sums_)
          set_summed(b_, rhs.col(c));
        else
          set_owned(b_, rhs.col(c));
        if (warm) set_owned(x_, solution.col(c));
        petsc_check(KSPSetInitialGuessNonzero(ksp_, warm ? PETSC_TRUE : PETSC_FALSE), "KSPSetInitialGuessNonzero");
        petsc_check(KSPSolve(ksp_, b_, x_), "KSPSolve");
        KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
        PetscInt iterations = 0;
        petsc_check(KSPGetConvergedReason(ksp_, &reason), "KSPGetConvergedReason");
        petsc_check(KSPGetIterationNumber(ksp_, &iterations), "KSPGetIterationNumber");
        status.iterations = std::max(status.iterations, static_cast<int>(iterations));
        const double residual = relative_residual();
        status.residual = std::max(status.residual, residual);
        if (reason < 0)
          return failed(std::string("no convergence (") + KSPConvergedReasons[reason] + ") after " +
                        std::to_string(iterations) + " iterations, relative residual " + std::to_string(residual));
        if (!std::isfinite(residual) || (!choice_.direct.empty() && residual > direct_residual_limit))
          return failed("relative residual " + std::to_string(residual) +
                        " after the direct solve: matrix numerically singular?");
        gather(result.col(c));
      }
      if (!all_finite(result)) return failed("solution has NaN or Inf entries");
      solution = std::move(result);
      if (choice_.direct.empty()) return status;
      return SolverStatus{};
    } catch (const Error& e) {
      return SolverStatus::failure(e.what());
    }
  }

  /// The owned rows of `v` from the global column `values`.
  void set_owned(Vec v, const Eigen::Ref<const Eigen::VectorXd>& values) const {
    PetscScalar* data = nullptr;
    petsc_check(VecGetArray(v, &data), "VecGetArray");
    std::copy(values.data() + rows_.begin, values.data() + rows_.end, data);
    petsc_check(VecRestoreArray(v, &data), "VecRestoreArray");
  }

  /// `v` = the sum over the processes of their `share`s (global columns): the nonzero entries
  /// of this process's share are added, PETSc sends those of other processes' rows.
  void set_summed(Vec v, const Eigen::Ref<const Eigen::VectorXd>& share) const {
    std::vector<PetscInt> rows;
    std::vector<PetscScalar> values;
    for (Eigen::Index i = 0; i < share.size(); ++i)
      if (share(i) != 0.0) {
        rows.push_back(static_cast<PetscInt>(i));
        values.push_back(share(i));
      }
    petsc_check(VecSet(v, 0.0), "VecSet");
    petsc_check(VecSetValues(v, static_cast<PetscInt>(rows.size()), rows.data(), values.data(), ADD_VALUES),
                "VecSetValues");
    petsc_check(VecAssemblyBegin(v), "VecAssemblyBegin");
    petsc_check(VecAssemblyEnd(v), "VecAssemblyEnd");
  }

  /// |A x - b| / |b| of the last solve (0 for b = 0), on every process.
  double relative_residual() const {
    PetscReal b_norm = 0, r_norm = 0;
    petsc_check(MatMult(A_, x_, r_), "MatMult");
    petsc_check(VecAYPX(r_, -1.0, b_), "VecAYPX");
    petsc_check(VecNorm(r_, NORM_2, &r_norm), "VecNorm");
    petsc_check(VecNorm(b_, NORM_2, &b_norm), "VecNorm");
    return b_norm > 0 ? r_norm / b_norm : r_norm;
  }

  /// The whole of x on every process, into `out`.
  void gather(Eigen::Ref<Eigen::VectorXd> out) const {
    petsc_check(VecScatterBegin(to_all_, x_, all_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
    petsc_check(VecScatterEnd(to_all_, x_, all_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
    const PetscScalar* data = nullptr;
    petsc_check(VecGetArrayRead(all_, &data), "VecGetArrayRead");
    std::copy(data, data + out.size(), out.data());
    petsc_check(VecRestoreArrayRead(all_, &data), "VecRestoreArrayRead");
  }

  void release() {
    factored_ = false;
    mumps_analysed_ = false;
    if (petsc_finalized()) return;  // PETSc freed everything at exit already
    KSPDestroy(&ksp_);
    VecScatterDestroy(&to_all_);
    VecDestroy(&all_);
    VecDestroy(&r_);
    VecDestroy(&b_);
    VecDestroy(&x_);
    MatDestroy(&A_);
  }

  PetscChoice choice_;
  SolverProcesses processes_;
  OwnedRows rows_;
  PetscInt block_ = 1;            // the matrix's block size (unknowns per node)
  bool mumps_analysed_ = false;   // MUMPS's first factorisation (its analysis) was asked for
  Mat A_ = nullptr;
  KSP ksp_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, r_ = nullptr, all_ = nullptr;
  VecScatter to_all_ = nullptr;
  bool factored_ = false;
  bool sums_ = false;  // the matrices and right-hand sides are this process's shares of their sums
  mutable std::mutex mutex_;  // PETSc objects are not thread-safe: one solve at a time
};

}  // namespace

std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions& options) {
  return std::make_unique<PetscSolver>(petsc_choice(options));
}

}  // namespace sqe
