# sqe::references — nonlinear references with Ceres Solver: the exact minimiser, in W_n, of an
# energy written as a ResidualEnergy (header template, so Ceres is a public dependency).
# Built only when Ceres is found.
sqe_add_component(references
  src/ceres_minimizer.cpp
  src/energy_reference.cpp
  src/injective_deformation.cpp
  src/joint_rotation_reference.cpp)
target_link_libraries(sqe_references PUBLIC sqe::solve sqe::energies Ceres::ceres)
