# sqe::solve — the linear-solver interface and registry, the constrained quadratic problem (and
# its editable form), the energy minimizer, local/global iteration with its coupled local step,
# and the energy registry. Depends on sqe::operators (and so sqe::mesh).
sqe_add_component(solve
  src/linear_solver.cpp
  src/quadratic_problem.cpp
  src/editable_quadratic_problem.cpp
  src/energy_minimizer.cpp
  src/local_global.cpp
  src/problem.cpp
  src/coupled_local_step.cpp
  src/energy_registry.cpp
  src/element_partitioner.cpp
)
target_link_libraries(sqe_solve PUBLIC sqe::operators)
