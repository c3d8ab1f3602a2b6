# sqe::backends — one adapter per linear solver (Eigen LDLT, CHOLMOD, CG), registered by name in
# the core's registry. CHOLMOD stays private: no SuiteSparse header is public.
sqe_add_component(backends
  src/builtin_solvers.cpp
  src/ldlt_solver.cpp
  src/cg_solver.cpp)
target_link_libraries(sqe_backends PUBLIC sqe::core)
if(SQE_WITH_CHOLMOD)
  target_sources(sqe_backends PRIVATE src/cholmod_solver.cpp)
  target_link_libraries(sqe_backends PRIVATE SuiteSparse::CHOLMOD)
  target_compile_definitions(sqe_backends PRIVATE SQE_WITH_CHOLMOD)
endif()
