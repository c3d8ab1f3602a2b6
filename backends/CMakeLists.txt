# sqe::backends — one adapter per linear solver (Eigen LDLT, CHOLMOD, CG, PETSc), registered by name in
# sqe::solve's registry. CHOLMOD stays private: no SuiteSparse header is public.
sqe_add_component(backends
  src/builtin_solvers.cpp
  src/ldlt_solver.cpp
  src/cg_solver.cpp)
target_link_libraries(sqe_backends PUBLIC sqe::solve)
# petsc/src/petsc_module.h: the petsc solver's config keys (every build) and the module's entry.
target_include_directories(sqe_backends PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/petsc/src")
sqe_add_version(sqe_backends)
if(SQE_WITH_CHOLMOD)
  target_sources(sqe_backends PRIVATE src/cholmod_solver.cpp src/cholmod_bisected.cpp src/cholmod_support.cpp
    src/openblas_threads.cpp)
  target_link_libraries(sqe_backends PRIVATE SuiteSparse::CHOLMOD ${CMAKE_DL_LIBS})
  target_compile_definitions(sqe_backends PRIVATE SQE_WITH_CHOLMOD)
  # CHOLMOD's own OpenMP loops: with OpenMP's API the adapter caps their team at the idle cores
  # (cholmod_solver.cpp). Optional: without it (a compiler with no OpenMP) nothing else changes.
  find_package(OpenMP QUIET COMPONENTS CXX)
  # sqeConfig.cmake finds OpenMP too when the installed static library links it.
  set(SQE_BACKENDS_OPENMP OFF CACHE INTERNAL "sqe::backends links OpenMP")
  if(OpenMP_CXX_FOUND)
    target_link_libraries(sqe_backends PRIVATE OpenMP::OpenMP_CXX)
    target_compile_definitions(sqe_backends PRIVATE SQE_CHOLMOD_OPENMP_API)
    # CHOLMOD's own OpenMP regions as plain calls under the guard (openmp_inline_regions.cpp).
    target_sources(sqe_backends PRIVATE src/openmp_inline_regions.cpp)
    target_link_libraries(sqe_backends PRIVATE ${CMAKE_DL_LIBS})
    set(SQE_BACKENDS_OPENMP ON CACHE INTERNAL "sqe::backends links OpenMP")
  endif()
endif()
if(SQE_WITH_PETSC)
  add_subdirectory(petsc)
  target_compile_definitions(sqe_backends PRIVATE SQE_WITH_PETSC)
  if(BUILD_SHARED_LIBS)
    # Shared: a module loaded on first use, from the folder libsqe_backends is in (built there
    # too), so that a process that does not solve with petsc does not load PETSc and MPI.
    add_dependencies(sqe_backends sqe_backend_petsc)
    set_target_properties(sqe_backend_petsc PROPERTIES LIBRARY_OUTPUT_DIRECTORY "$<TARGET_FILE_DIR:sqe_backends>")
    target_sources(sqe_backends PRIVATE src/petsc_module_loader.cpp)
    target_compile_definitions(sqe_backends PRIVATE "SQE_PETSC_MODULE_FILE=\"$<TARGET_SONAME_FILE_NAME:sqe_backend_petsc>\"")
    target_link_libraries(sqe_backends PRIVATE ${CMAKE_DL_LIBS})
  else()
    target_link_libraries(sqe_backends PRIVATE sqe::backend_petsc)
  endif()
endif()
