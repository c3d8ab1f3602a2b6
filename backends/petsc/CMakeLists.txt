# sqe::backend_petsc — the "petsc" solver: PETSc's Krylov methods with algebraic multigrid (GAMG,
# hypre BoomerAMG) and its parallel direct Cholesky (MUMPS), on every process of MPI_COMM_WORLD.
# Built only when PETSc is found (SQE_WITH_PETSC); a static sqe::backends links it privately, a
# shared one loads it on first use (src/petsc_module.h). No PETSc or MPI header is public.
sqe_add_component(backend_petsc
  src/petsc_runtime.cpp
  src/petsc_solver.cpp
  src/petsc_options.cpp
  src/petsc_partition.cpp
  src/petsc_module.cpp)
target_link_libraries(sqe_backend_petsc PUBLIC sqe::solve PRIVATE PkgConfig::PETSC MPI::MPI_CXX)
sqe_add_version(sqe_backend_petsc)
