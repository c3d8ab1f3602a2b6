#pragma once
// Loads the petsc backend's module (backends/petsc/src/petsc_module.h) from the folder
// sqe::backends' own shared library is in, once.
#include "petsc_module.h"

namespace sqe {

/// The loaded module's entry points. The first call loads it and declares its partitioner for
/// "petsc" (set_element_partitioner): ask element_partitioner("petsc") after the module is
/// loaded (linear_solver_processes("petsc") loads it) for the partitioner's name and for no
/// partitioner when this PETSc has none. Throws InvalidArgument saying which file did not load and
/// why (the solver then is not available); a later call tries again. Thread-safe.
const PetscBackendModule& petsc_backend_module();

}  // namespace sqe
