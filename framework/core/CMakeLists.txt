# sqe::core — types, meshes, topology, the Energy interface, parallel assembly, the norms (W_n),
# the constrained quadratic problem and the linear-solver interface and registry.
# Depends on Eigen and oneTBB only.
sqe_add_component(core
  src/errors.cpp
  src/mesh.cpp
  src/handles.cpp
  src/handle_paths.cpp
  src/topology.cpp
  src/mesh_validation.cpp
  src/boundary_surface.cpp
  src/mesh_generators.cpp
  src/mesh_refinement.cpp
  src/assembly.cpp
  src/gradient_operator.cpp
  src/sparse_products.cpp
  src/smoothing_norm.cpp
  src/smoothed_normal_matrix.cpp
  src/piecewise_linear_norm.cpp
  src/stacked_norm.cpp
  src/linear_solver.cpp
  src/quadratic_problem.cpp
  src/editable_quadratic_problem.cpp
  src/energy_minimizer.cpp
  src/energy_registry.cpp
  src/local_global.cpp
  src/problem.cpp
  src/coupled_local_step.cpp
  src/parallelism.cpp)
target_link_libraries(sqe_core PUBLIC Eigen3::Eigen TBB::tbb)
