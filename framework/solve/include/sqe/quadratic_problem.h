#pragma once
// The constrained quadratic problem of the paper (eq. 10):
//   minimise ||E u - c||^2_N + sum_s w_s (u_s - t_s)^2   subject to u_h = value_h,
// with N = W_n (or any Norm). E^T N E is formed and the free block factorised once; every solve
// with new targets c, constraint values or soft targets is back-substitution only.
#include <memory>
#include <mutex>
#include <vector>

#include "sqe/cancelling_couplings.h"
#include "sqe/linear_solver.h"
#include "sqe/norm.h"

namespace sqe {

/// Constraints on unknowns. An unknown is a column of E: d*i + c for coupled energies (vertex i,
/// coordinate c), vertex i for per-coordinate energies (the constraint then holds for every
/// right-hand-side column).
struct Constraints {
  /// Unknowns fixed exactly (hard constraints, boundary or interior).
  std::vector<Index> hard;
  /// Unknowns pulled towards a target by a weighted penalty (soft constraints).
  std::vector<Index> soft;
  /// w_s > 0, one per soft unknown.
  std::vector<double> soft_weights;
};

/// A matrix over all unknowns split by the constraints into the block the solve factorises and
/// the block that carries the hard values to the right-hand side.
struct FreeFixedBlocks {
  /// Q_ff + diag(soft weights): rows and columns of the free unknowns, in increasing order of
  /// unknown.                                                            |free| x |free|
  SparseMatrix free_free;
  /// Q_fc: rows of the free unknowns, columns in the order of Constraints::hard. |free| x |hard|
  SparseMatrix free_fixed;
};

/// Splits `Q` (N x N, compressed with sorted rows in every column, e.g. E^T N E) in one pass over
/// its columns; the blocks keep Q's pattern (explicit zeros included), plus a diagonal entry for
/// every soft unknown, minus the entries `cancelling` (may be null) says are zero analytically.
/// Throws InvalidArgument for a non-square Q, a constraint index out of [0, N), a repeated hard
/// index or a soft index that is also hard.
FreeFixedBlocks split_free_fixed(const SparseMatrix& Q, const Constraints& constraints,
                                 const CancellingCouplings* cancelling = nullptr);

struct SolveResult {
  Eigen::MatrixXd solution;  // unknowns x columns (including the fixed ones)
  SolverStatus status;
};

class QuadraticProblem {
 public:
  /// E: R x N energy operator with R = n * norm.sites(); the norm is kept by reference and must
  /// outlive the problem. Forms E^T N E, eliminates the hard unknowns (split_free_fixed) and
  /// factorises with the
  /// solver registered under solver.name.
  /// A norm that is a process's share of a partitioned mesh (Norm::distributed_part) makes every
  /// matrix and right-hand side this process's share: the solver must sum them over the
  /// processes (LinearSolver::sum_over_processes), and the soft terms are rank 0's.
  /// Throws InvalidArgument for shapes that do not match, out-of-range or repeated constraint
  /// indices, an unknown both hard and soft (conflicting), non-positive soft weights, no free
  /// unknown left, or invalid solver options / an unknown solver name. A numerical failure of the
  /// factorisation is not thrown: see factorization_status().
  QuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                   const SolverOptions& solver = {});
  /// The same with a solver the caller made (a user's LinearSolver, or one from
  /// make_linear_solver); the problem owns it and analyses and factorises it here. Throws
  /// InvalidArgument as above, and for a null solver.
  /// `cancelling` (optional, shared with the caller): entries of E^T A_n E that cancel
  /// analytically (Energy::cancelling_couplings); while the norm integrates by measure
  /// (Norm::integrates_by_measure, beta = 0), or at every beta when they also cancel in the
  /// facet jumps (CancellingCouplings::cancel_in_facet_jumps with
  /// Norm::integrates_by_measure_and_facet_jumps), the factorised block and Q_fc leave them
  /// out, and normal_matrix() still holds the assembled round-off.
  QuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                   std::unique_ptr<LinearSolver> solver,
                   std::shared_ptr<const CancellingCouplings> cancelling = nullptr);
  // E and the norm are kept by reference: temporaries would dangle.
  QuadraticProblem(const RowMatrix&& E, const Norm& norm, const Constraints& constraints,
                   const SolverOptions& solver = {}) = delete;
  QuadraticProblem(const RowMatrix& E, const Norm&& norm, const Constraints& constraints,
                   const SolverOptions& solver = {}) = delete;
  QuadraticProblem(const RowMatrix&& E, const Norm& norm, const Constraints& constraints,
                   std::unique_ptr<LinearSolver> solver, std::shared_ptr<const CancellingCouplings> cancelling = nullptr) = delete;
  QuadraticProblem(const RowMatrix& E, const Norm&& norm, const Constraints& constraints,
                   std::unique_ptr<LinearSolver> solver, std::shared_ptr<const CancellingCouplings> cancelling = nullptr) = delete;
  ~QuadraticProblem();
  QuadraticProblem(QuadraticProblem&&) noexcept;

  /// Success, or why E^T N E restricted to the free unknowns could not be factorised.
  const SolverStatus& factorization_status() const { return factorization_status_; }

  /// Solves for targets c (R x m), hard values (|hard| x m, in the order of Constraints::hard) and
  /// soft targets (|soft| x m, may be empty when there are no soft constraints). `initial_guess`
  /// (N x m, or empty): a starting point for an iterative solver with warm_start (its free rows
  /// are used; direct solvers ignore it), e.g. the previous solution. Const and safe to call from
  /// several threads at once. Throws InvalidArgument for mismatched shapes or non-finite values;
  /// solver failures are in the status.
  SolveResult solve(const Eigen::MatrixXd& c, const Eigen::MatrixXd& hard_values,
                    const Eigen::MatrixXd& soft_targets = Eigen::MatrixXd(),
                    const Eigen::MatrixXd& initial_guess = Eigen::MatrixXd()) const;

  /// Many solves follow: the solver may speed up its back-substitution once
  /// (LinearSolver::prepare_repeated_solves), and while the norm integrates by measure (beta = 0)
  /// the right-hand side becomes one sparse product, (E^T N) restricted to the free unknowns
  /// kept as a matrix (libigl's precomputed operator; a copy of E's size, dropped by
  /// refactorize). Later solutions equal earlier ones to rounding. Safe with concurrent solves.
  void prepare_repeated_solves() const;

  Index unknowns() const { return unknowns_; }
  /// Entries of the factorised block (this process's share of it under a partitioned norm).
  Index factorized_nonzeros() const { return static_cast<Index>(analysed_inner_.size()); }
  const LinearSolver& solver() const { return *solver_; }
  /// Number of numeric factorisations so far (1 after construction).
  int factorization_count() const { return solver_->factorization_count(); }
  /// Number of symbolic analyses so far (1 after construction; refactorize keeps it unless the
  /// pattern changed).
  int analysis_count() const { return solver_->analysis_count(); }

  /// For an operator whose values changed in place, pattern kept (an energy discretised on a new
  /// shape at every time step of a flow): E, the matrix this problem references, is read again,
  /// E^T N E formed (a SmoothingNorm refills its values in place: Norm::update_normal_matrix) and
  /// its free block factorised with the symbolic analysis of the first one.
  /// Only a free block with another pattern is analysed again. Returns the new
  /// factorization_status(). Throws InvalidArgument when E's shape changed.
  const SolverStatus& refactorize();
  /// The same for a new norm over the same sites (a SmoothingNorm of another beta, say): the
  /// problem refers to `norm` from now on (it must outlive the problem, or the next
  /// refactorize), forms E^T N E with it and factorises the free block. The symbolic analysis is
  /// kept when the free block's pattern is the analysed one: every beta > 0 of a SmoothingNorm
  /// gives one pattern, beta = 0 (A_n alone) a smaller one, so going from 0 to a beta > 0
  /// analyses once more and every later beta > 0 only factorises. Returns the new
  /// factorization_status(). Throws InvalidArgument when the norm has another number of sites
  /// than the problem's or E's shape changed.
  const SolverStatus& refactorize(const Norm& norm);
  const SolverStatus& refactorize(const Norm&& norm) = delete;  // would dangle
  /// Entries to leave out (at beta = 0, or at every beta when they cancel in the facet jumps)
  /// from the next refactorize on (an energy of another rest mesh, say); null: none.
  void set_cancelling_couplings(std::shared_ptr<const CancellingCouplings> cancelling) {
    cancelling_ = std::move(cancelling);
  }
  /// Whether the factorised block leaves out cancelling entries now (given, and the norm
  /// integrates by measure, or they cancel in the facet jumps of a norm made of them).
  bool leaves_out_cancelling() const { return leaves_out_cancelling_; }
  /// The norm N the problem refers to now.
  const Norm& norm() const { return *norm_; }
  /// E^T N E (before elimination and without soft terms).          N x N
  /// A formation that keeps no refill plan (the first one; every one of a norm without a cache,
  /// Norm::update_normal_matrix) frees E^T N E once its blocks are split off, before the
  /// factorisation (so that the matrix and its factor are never held at once). The next call
  /// forms it again from E and the norm as they are then (the same bits when neither changed
  /// since the factorisation: change E in place after reading it, or refactorize first) and
  /// keeps it until the next formation. Safe with concurrent calls.
  const SparseMatrix& normal_matrix() const;
  /// The columns of E^T N E at the hard unknowns, every row, in the order of constraints().hard
  /// (the assembled values, cancelling round-off included), kept by every formation: what an
  /// edit session (EditableQuadraticProblem) reads of E^T N E.                N x |hard|
  const SparseMatrix& hard_columns() const { return hard_columns_; }
  /// The constraints the problem was built with.
  const Constraints& constraints() const { return constraints_; }
  /// The free unknowns in increasing order: row f of the factorised block is unknown
  /// free_unknowns()[f].                                                    |free|
  const std::vector<Index>& free_unknowns() const { return free_; }
  /// Q_fc: rows of the free unknowns, columns in the order of constraints().hard.  |free| x |hard|
  const SparseMatrix& free_fixed_block() const { return free_fixed_; }

 private:
  const RowMatrix& E_;
  const Norm* norm_;  // rebound by refactorize(norm)
  Index unknowns_;
  Constraints constraints_;
  // E^T N E while held (normal_matrix() forms it again when not), under its own lock (held by
  // pointer: the problem stays movable).
  struct Normal {
    std::mutex mutex;
    SparseMatrix matrix;
    bool held = false;
  };
  std::unique_ptr<Normal> normal_ = std::make_unique<Normal>();
  std::unique_ptr<NormalMatrixCache> normal_cache_;  // lets refactorize refill normal_'s values
  bool formed_ = false;  // normal_ formed once: from now on keep the refill plan
  std::vector<Index> free_;           // free unknown -> unknown
  std::vector<Index> position_;       // unknown -> index among free (or among hard, encoded -1 - k)
  SparseMatrix free_fixed_;           // Q_fc: |free| x |hard|
  SparseMatrix hard_columns_;         // E^T N E at the hard columns: N x |hard|
  std::vector<int> analysed_outer_, analysed_inner_;  // pattern of the analysed free block
  std::unique_ptr<LinearSolver> solver_;
  std::shared_ptr<const CancellingCouplings> cancelling_;
  // (E^T N)_free (|free| x R) once prepare_repeated_solves made it; solve reads it under the
  // lock (held by pointer: the problem stays movable).
  struct RhsOperator {
    std::mutex mutex;
    std::shared_ptr<const RowMatrix> matrix;
  };
  std::unique_ptr<RhsOperator> rhs_operator_ = std::make_unique<RhsOperator>();
  bool leaves_out_cancelling_ = false;
  bool adds_soft_terms_ = true;  // false on the ranks other than 0 of a partitioned norm
  SolverStatus factorization_status_;

  /// E^T N E, its split, and the factorisation of the free block (analysed first when its
  /// pattern is not the analysed one).
  void form_and_factorize();
};

/// Throws InvalidArgument when a connected component of `mesh` has fewer than `needed` vertices
/// with a hard or soft constraint (it would float: the system is singular). `constrained_vertices`
/// lists vertex indices (any order, duplicates allowed). The message names the component, its
/// size and one of its vertices.
void check_components_constrained(const Mesh& mesh, const std::vector<Index>& constrained_vertices, int needed);

/// check_components_constrained, and the constrained vertices of every component must span an
/// affine space of dimension min(needed - 1, mesh dimension) in the rest pose (coincident or
/// collinear handles leave a similarity or a rotation free). Throws InvalidArgument naming the
/// component. Decided from the energy's kernel and the constraints, so every backend refuses
/// the same sets before any factorisation.
void check_constraints_fix_kernel(const Mesh& mesh, const std::vector<Index>& constrained_vertices, int needed);

}  // namespace sqe
