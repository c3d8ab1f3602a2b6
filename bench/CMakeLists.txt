find_package(benchmark REQUIRED)
add_executable(sqe_bench bench_pipeline.cpp)
target_link_libraries(sqe_bench PRIVATE sqe::sqe benchmark::benchmark TBB::tbb)
# Not part of the test run: build with `cmake --build build --target sqe_bench`, run
# ./build/bench/sqe_bench (see docs/benchmarks.md).
set_target_properties(sqe_bench PROPERTIES EXCLUDE_FROM_ALL ON)

# Time per ARAP local/global iteration (planar, surface, parametrisation; 20k and 160k triangles).
add_executable(sqe_bench_arap_iteration bench_arap_iteration.cpp)
target_link_libraries(sqe_bench_arap_iteration PRIVATE sqe::sqe)
set_target_properties(sqe_bench_arap_iteration PROPERTIES EXCLUDE_FROM_ALL ON)

# Set-up (E^T N E, handle elimination) and right-hand side of QuadraticProblem at 160k triangles,
# the factorisation excluded (a solver that does nothing).
add_executable(sqe_bench_setup bench_setup.cpp)
target_link_libraries(sqe_bench_setup PRIVATE sqe::sqe)
set_target_properties(sqe_bench_setup PROPERTIES EXCLUDE_FROM_ALL ON)

# Time to the Ceres optimum of planar ARAP vs local/global to the same energy (10k, 100k triangles).
if(TARGET sqe::references)
  add_executable(sqe_bench_references bench_references.cpp)
  target_link_libraries(sqe_bench_references PRIVATE sqe::sqe sqe::references)
  set_target_properties(sqe_bench_references PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# Volumetric ARAP on a twisted bar (12k generated tets, tet_bar.mesh, 98k with --large): the
# beta table of docs/volumes.md.
add_executable(sqe_bench_volume_twist bench_volume_twist.cpp)
target_link_libraries(sqe_bench_volume_twist PRIVATE sqe::sqe)
set_target_properties(sqe_bench_volume_twist PROPERTIES EXCLUDE_FROM_ALL ON)

# Continuous deformation (AKAP) of tet boxes of about 10k and 100k tets: time per step, analysis
# and factorisation counts (docs/volumes.md).
add_executable(sqe_bench_flow bench_flow.cpp)
target_link_libraries(sqe_bench_flow PRIVATE sqe::sqe)
set_target_properties(sqe_bench_flow PROPERTIES EXCLUDE_FROM_ALL ON)

# Creases of surface ARAP run to convergence on a closed mesh: per-triangle vs spokes-and-rims,
# beta 0 / 0.2 / 0.4 (docs/per-vertex.md).
add_executable(sqe_bench_surface_creases bench_surface_creases.cpp)
target_link_libraries(sqe_bench_surface_creases PRIVATE sqe::sqe)
set_target_properties(sqe_bench_surface_creases PROPERTIES EXCLUDE_FROM_ALL ON)

# The cost of beta > 0 (issue 9): E^T W_n E through D_n E vs direct vs refill, CHOLMOD orderings
# (fill, flops, analyse, factorise), the whole ASAP run at beta 0 and 0.4 (docs/benchmarks.md).
if(SQE_WITH_CHOLMOD)
  add_executable(sqe_bench_beta_cost bench_beta_cost.cpp)
  target_link_libraries(sqe_bench_beta_cost PRIVATE sqe::sqe SuiteSparse::CHOLMOD)
  set_target_properties(sqe_bench_beta_cost PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
