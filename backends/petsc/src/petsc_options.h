#pragma once
// The petsc solver's config keys read into one choice (private to the backend).
#include <string>

#include "sqe/linear_solver.h"

namespace sqe {

/// What a petsc solver does: a direct factorisation (`direct` not empty) or a Krylov method `ksp`
/// with preconditioner `pc` to relative residual `rtol` in at most `max_iterations`.
struct PetscChoice {
  std::string direct;  // "mumps", "petsc" or "" (Krylov)
  std::string ksp, pc;
  double rtol = 1e-10;
  int max_iterations = 10000;
  bool warm_start = true;
};

/// The choice of `options` (see petsc_solver.h for the keys and defaults). Throws InvalidArgument
/// naming the key for an unknown value, a package this PETSc lacks, or direct with ksp or pc.
PetscChoice petsc_choice(const SolverOptions& options);

}  // namespace sqe
