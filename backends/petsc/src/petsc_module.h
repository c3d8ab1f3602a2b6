#pragma once
// The petsc backend as a module that sqe::backends loads on first use (shared builds): PETSc and
// Open MPI bring many shared libraries whose loading costs every process, so a process that does
// not ask for petsc does not load them. sqe::backends finds the module beside itself and calls
// sqe_petsc_backend_module() for the backend's entry points. Private to the two libraries.
#include <memory>
#include <string>
#include <vector>

#include "sqe/element_partitioner.h"
#include "sqe/linear_solver.h"
#include "sqe/version.h"

namespace sqe {

/// The module's entry points (sqe/backends/petsc_solver.h says what each does).
struct PetscBackendModule {
  int layout = 0;                 // kPetscBackendModuleLayout of the module's build
  const char* version = nullptr;  // SQE_VERSION_STRING of the module's build
  std::unique_ptr<LinearSolver> (*make_solver)(const SolverOptions& options) = nullptr;
  SolverProcesses (*processes)() = nullptr;
  ElementPartitioner (*partitioner)() = nullptr;
};

/// Changes whenever PetscBackendModule does; with the version, what the loader checks.
constexpr int kPetscBackendModuleLayout = 1;

/// The petsc solver's config keys, known to the registry before the module is loaded.
inline const std::vector<std::string>& petsc_config_keys() {
  static const std::vector<std::string> keys = {"direct", "ordering", "ksp", "pc", "rtol", "block"};
  return keys;
}

}  // namespace sqe

/// The module's one exported symbol, looked up by name (dlsym).
extern "C" const sqe::PetscBackendModule* sqe_petsc_backend_module();
