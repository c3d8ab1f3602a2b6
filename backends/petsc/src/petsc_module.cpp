#include "petsc_module.h"

#include "sqe/backends/petsc_solver.h"

extern "C" const sqe::PetscBackendModule* sqe_petsc_backend_module() {
  static const sqe::PetscBackendModule module{sqe::kPetscBackendModuleLayout, SQE_VERSION_STRING, sqe::make_petsc_solver,
                                              sqe::petsc_processes, sqe::petsc_element_partitioner};
  return &module;
}
