#pragma once
// A constrained quadratic problem (sqe/quadratic_problem.h) whose hard constraints can be edited
// (a handle vertex added or removed) without a new factorisation.
//
// The factor of the free block K = Q_ff of the problem as built (free set F0, hard set H0) is kept.
// After edits, A (subset of F0) is hard as well and R (subset of H0) is free again. With the
// Lagrange multipliers lambda of x_A = a and the released unknowns y = u_R, the bordered system
//   [K    B   C^T] [x     ]   [f]        B = Q_{F0,R}           |F0| x |R|
//   [B^T  D   0  ] [y     ] = [g]        D = Q_{R,R}            |R| x |R|
//   [C    0   0  ] [lambda]   [a]        C selects A from F0    |A| x |F0|
// is solved with the kept factor through the Schur complement of K (M = [B, C^T], Z = K^{-1} M):
//   S = [D 0; 0 0] - M^T Z       (p x p, p = |R| + |A| "extra unknowns", dense)
//   S [y; lambda] = [g; a] - M^T K^{-1} f,   x = K^{-1} f - Z [y; lambda].
// An edit costs one back-substitution per new extra unknown (Z's new columns) and a dense p x p
// decomposition; a solve costs one back-substitution, a p x p solve and |F0| x p products (two
// back-substitutions when Z is too large to keep, see EditOptions). Only LinearSolver::solve is
// used, so every backend (ldlt, cholmod, cg, a user's) supports it; accuracy follows the backend's
// solve (cg: its tolerance).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "sqe/quadratic_problem.h"

namespace sqe {

struct EditOptions {
  /// Refactorise (build the problem again for the current constraints, which become the new
  /// construction-time constraints, extra unknowns 0) when an edit would make p = |released| +
  /// |added| exceed this. Each extra unknown costs one back-substitution at the edit and makes
  /// every solve a little slower; around a factorisation's worth of back-substitutions the new
  /// factorisation is cheaper (docs/handles.md measures where). >= 0; 0 refactorises on every edit.
  Index max_extra_unknowns = 64;
  /// Z = K^{-1} M (|F0| x p) is kept while |F0| * p <= this many doubles (default 16M);
  /// beyond, a solve back-substitutes twice instead of multiplying by Z. >= 0.
  Index kept_columns_budget = Index(1) << 24;
  /// An edit that leaves the system singular (the constraints no longer fix the energy's kernel)
  /// is refused: S scaled by sqrt(Q_hh) for a released h and by sqrt((K^{-1})_uu) for an added u
  /// (its released block is then at most I, its added block has unit diagonal) must have |R|
  /// eigenvalues above this and |A| below minus this (times max(1, largest modulus)). In (0, 1).
  double singular_tolerance = 1e-10;
};

/// A QuadraticProblem with edits of its hard constraints: add_hard / remove_hard change which
/// unknowns are fixed, solve then gives what a QuadraticProblem built with the edited constraints
/// (hard() in that order, the soft constraints of construction) gives, without a new numeric
/// factorisation until EditOptions::max_extra_unknowns is exceeded. Unknowns as in Constraints
/// (d*i + c for coupled energies, vertex i for per-coordinate ones).
class EditableQuadraticProblem {
 public:
  /// As QuadraticProblem(E, norm, constraints, solver) (same shapes, same errors); E and the norm
  /// are kept by reference and must outlive the problem. Throws InvalidArgument as that
  /// constructor does and for invalid edit options.
  EditableQuadraticProblem(const RowMatrix& E, const Norm& norm, const Constraints& constraints,
                           const SolverOptions& solver = {}, const EditOptions& edit = {});
  EditableQuadraticProblem(const RowMatrix&& E, const Norm& norm, const Constraints& constraints,
                           const SolverOptions& solver = {}, const EditOptions& edit = {}) = delete;
  EditableQuadraticProblem(const RowMatrix& E, const Norm&& norm, const Constraints& constraints,
                           const SolverOptions& solver = {}, const EditOptions& edit = {}) = delete;
  /// Adopts `base`, a problem the caller built on `E` and `norm` (with a solver object of its
  /// own, say), as the kept factorisation: no new factorisation; its constraints are those of
  /// construction. `solver` is what a refactorisation beyond max_extra_unknowns builds. Throws
  /// InvalidArgument for a null base or invalid edit options.
  EditableQuadraticProblem(std::unique_ptr<QuadraticProblem> base, const RowMatrix& E, const Norm& norm,
                           const SolverOptions& solver, const EditOptions& edit = {});
  ~EditableQuadraticProblem();
  EditableQuadraticProblem(EditableQuadraticProblem&&) noexcept;

  /// Makes `unknowns` hard; they go to the end of hard() in the given order. Throws
  /// InvalidArgument (and changes nothing) for an index out of [0, N), an unknown that is hard
  /// already or listed twice, an unknown with a soft constraint, or no free unknown left.
  void add_hard(const std::vector<Index>& unknowns);
  /// Frees `unknowns` (hard now); the others keep their order in hard(). Throws InvalidArgument
  /// (and changes nothing) for an index out of [0, N), an unknown that is not hard or listed
  /// twice, or when the constraints left do not fix the energy's kernel (the edited system is
  /// singular, see EditOptions::singular_tolerance).
  void remove_hard(const std::vector<Index>& unknowns);
  /// Refactorises now for the current constraints (extra unknowns become 0). Returns the new
  /// factorization_status().
  const SolverStatus& refactorize_for_edits();
  /// E's values changed in place, pattern kept (QuadraticProblem::refactorize): without extra
  /// unknowns the kept factorisation is refactorised with its symbolic analysis; with them the
  /// problem is built again for the current constraints. Returns the new factorization_status().
  const SolverStatus& refactorize();
  /// The same for a new norm over the same sites (QuadraticProblem::refactorize(norm)); the
  /// problem refers to `norm` from now on (it must outlive the problem or the next refactorize).
  const SolverStatus& refactorize(const Norm& norm);
  const SolverStatus& refactorize(const Norm&& norm) = delete;  // would dangle

  /// As QuadraticProblem::solve with hard_values in the order of hard() (|hard()| x m). Const
  /// and safe to call from several threads at once. Throws InvalidArgument for mismatched shapes
  /// or non-finite values.
  SolveResult solve(const Eigen::MatrixXd& c, const Eigen::MatrixXd& hard_values,
                    const Eigen::MatrixXd& soft_targets = Eigen::MatrixXd(),
                    const Eigen::MatrixXd& initial_guess = Eigen::MatrixXd()) const;

  /// The hard unknowns now: construction's that were not removed, in their order, then the added
  /// ones in order of addition.
  const std::vector<Index>& hard() const { return hard_; }
  /// The current constraints (hard(), the soft constraints of construction).
  Constraints constraints() const;
  /// p = |released| + |added| relative to the kept factorisation.
  Index extra_unknowns() const { return static_cast<Index>(extra_.size()); }
  /// Whether Z = K^{-1} M is kept (see EditOptions::kept_columns_budget).
  bool keeps_solved_columns() const { return kept_; }
  /// Numeric factorisations so far, over every refactorisation (1 after construction; an edit
  /// within max_extra_unknowns adds none).
  int factorization_count() const { return factorizations_before_ + base_->factorization_count(); }
  /// Back-substitution columns spent on edits so far (one per new extra unknown).
  Index edit_solves() const { return edit_solves_; }
  const SolverStatus& factorization_status() const { return base_->factorization_status(); }
  Index unknowns() const { return base_->unknowns(); }
  /// The problem whose factorisation is kept (built with the constraints of construction or of
  /// the last refactorisation).
  const QuadraticProblem& base() const { return *base_; }

 private:
  /// An unknown whose status differs from the base: released (hard in the base, free now) or
  /// added (free in the base, hard now).
  struct Extra {
    Index unknown;
    bool released;
    Index base_index;  // released: index in base hard; added: row among the base's free unknowns
  };

  const RowMatrix& E_;
  const Norm* norm_;  // rebound by refactorize(norm)
  SolverOptions solver_options_;
  EditOptions options_;
  std::unique_ptr<QuadraticProblem> base_;
  std::vector<Index> base_hard_position_;  // unknown -> index in base hard, or -1
  std::vector<Index> base_free_position_;  // unknown -> row among base free, or -1
  std::vector<char> soft_;                 // unknown has a soft constraint
  std::vector<Index> hard_;
  std::vector<Extra> extra_;
  Eigen::MatrixXd schur_;               // S                                         p x p
  Eigen::MatrixXd schur_vectors_;       // S~ = V diag(l) V^T, S~ = D^{-1} S D^{-1}   p x p
  Eigen::VectorXd schur_values_;        //                                           p
  Eigen::VectorXd schur_scale_;         // D                                         p
  Eigen::MatrixXd solved_columns_;      // Z = K^{-1} M, when kept                   |F0| x p
  bool kept_ = true;
  int factorizations_before_ = 0;
  Index edit_solves_ = 0;

  /// `next` becomes hard(): an update of the extras, or a refactorisation beyond
  /// max_extra_unknowns (or when the kept factorisation failed).
  void apply(const std::vector<Index>& next);
  /// A new base problem with hard unknowns `hard` (a numeric factorisation). Throws
  /// InvalidArgument (state unchanged) when that factorisation fails and the old one had not.
  void rebuild_base(const std::vector<Index>& hard);
  /// Throws InvalidArgument unless the edit options are valid.
  static void check_options(const EditOptions& edit);
  /// Positions of the base's free and hard unknowns, no extras.
  void rebuild_positions();
  void clear_extras();
  /// Brings the extras, S and Z to `hard` (the new current hard list): solves for new extras only.
  /// Throws (state unchanged) when the result is singular.
  void update(const std::vector<Index>& hard);
  /// M's column of one extra unknown as a dense |F0| vector.
  Eigen::VectorXd border_column(const Extra& extra) const;
  /// M_i^T z for a dense |F0| vector z.
  double border_dot(const Extra& extra, const Eigen::Ref<const Eigen::VectorXd>& z) const;
};

}  // namespace sqe
