#pragma once
// The petsc backend as a module sqe::backends loads on first use (shared builds): PETSc and Open
// MPI bring ~90 shared libraries whose loading and relocation cost every `sqe` process ~50 ms,
// so a run that does not ask for petsc does not load them. sqe::backends finds the module beside
// itself and calls sqe_petsc_backend_module() for the backend's entry points.
#include <memory>

#include "sqe/element_partitioner.h"
#include "sqe/linear_solver.h"

namespace sqe {

/// The module's entry points (sqe/backends/petsc_solver.h says what each does).
struct PetscBackendModule {
  /// kPetscBackendModuleVersion of the module's build: a module of another build is refused.
  int version = 0;
  std::unique_ptr<LinearSolver> (*make_solver)(const SolverOptions& options) = nullptr;
  SolverProcesses (*processes)() = nullptr;
  ElementPartitioner (*partitioner)() = nullptr;
};

/// Changes whenever PetscBackendModule does.
constexpr int kPetscBackendModuleVersion = 1;

}  // namespace sqe

/// The module's one exported symbol, looked up by name (dlsym).
extern "C" const sqe::PetscBackendModule* sqe_petsc_backend_module();
