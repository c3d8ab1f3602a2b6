#pragma once
// The solvers sqe ships, registered under their names in the core's solver registry:
//   "ldlt"    Eigen SimplicialLDLT (AMD ordering)
//   "cholmod" CHOLMOD supernodal Cholesky (builds with SQE_WITH_CHOLMOD)
//   "cg"      Eigen conjugate gradients (incomplete Cholesky or Jacobi preconditioner)
//   "petsc"   PETSc: Krylov + AMG or MUMPS, under MPI (builds with PETSc: sqe/backends/petsc_solver.h)
//   "auto"    cholmod, or ldlt in a build without CHOLMOD
#include "sqe/linear_solver.h"

namespace sqe {

/// Registers the built-in solvers (idempotent, thread-safe); returns true.
bool register_builtin_solvers();

namespace detail {
/// Any program that includes this header registers the built-ins before main(), and the reference
/// keeps the linker from dropping them from a static sqe::backends.
inline const bool builtin_solvers_registered = register_builtin_solvers();
}  // namespace detail

}  // namespace sqe
