#pragma once
// An interactive planar deformation session: a linear energy (asap, larap, poisson) whose handle
// set changes (handles added, removed, moved) on one factorisation: a PlanarProblem
// (sqe/apps/problems.h) with the names and messages of an editor.
#include <memory>
#include <vector>

#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/problems.h"

namespace sqe {

class PlanarEditSession {
 public:
  /// `planar_mesh` (validated, 2 coordinates) is copied; `handles`: hard handle vertices and their
  /// positions (|handles| x 2). Uses options.energy (a linear per-element energy: asap, larap,
  /// poisson or a user's), the norm and the solver; regularizer must be energy-smoothness.
  /// Assembles E, W_n and factorises once. Throws MeshError (not planar), InvalidArgument
  /// (another energy or regulariser, handles that do not fix the energy's kernel, bad handles)
  /// or SolverError (the factorisation failed).
  PlanarEditSession(const Mesh& planar_mesh, const HandleSet& handles, const PlanarDeformOptions& options,
                    const EditOptions& edit = {});
  ~PlanarEditSession();

  /// New handles (vertices not handles yet, positions |more| x 2) go to the end of handles().
  /// No refactorisation (see EditOptions::max_extra_unknowns). Throws InvalidArgument (nothing
  /// changed) for a vertex out of range, a handle already, or listed twice.
  void add_handles(const HandleSet& more);
  /// The vertices stop being handles. Throws InvalidArgument (nothing changed) for a vertex that
  /// is not a handle or when the handles left do not fix the energy's kernel.
  void remove_handles(const std::vector<Index>& vertices);
  /// New positions for every handle, in the order of handles() (|handles| x 2).
  void move_handles(const Eigen::MatrixXd& positions);
  /// The handles now: vertices in order (construction's not removed, then added) and positions.
  const HandleSet& handles() const { return problem_->hard(); }

  /// The deformed positions (|V| x 2) for the current handles: back-substitution only. Throws
  /// SolverError when the solve fails.
  Eigen::MatrixXd solve();
  /// Numeric factorisations so far (1 unless an edit went beyond max_extra_unknowns).
  int factorization_count() const { return problem_->factorization_count(); }
  const PlanarProblem& problem() const { return *problem_; }

 private:
  std::unique_ptr<PlanarProblem> problem_;
};

}  // namespace sqe
