#pragma once
// PETSc started once per process, and its error codes as exceptions (private to the backend).
#include <petscsys.h>

#include <string>

namespace sqe {

/// Starts PETSc once (see petsc_processes in sqe/backends/petsc_solver.h); cheap afterwards.
void ensure_petsc_started();

/// Throws Error "petsc: `what`: PETSc's message" when `code` is not 0.
void petsc_check(PetscErrorCode code, const char* what);

/// True once PetscFinalize ran (objects must not be destroyed after it).
bool petsc_finalized();

}  // namespace sqe
