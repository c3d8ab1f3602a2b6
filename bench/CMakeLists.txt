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

# Flips and distortion of LSCM, local/global ARAP and SLIM on generated and real disks
# (docs/surfaces.md).
add_executable(sqe_bench_parametrize_flips bench_parametrize_flips.cpp)
target_link_libraries(sqe_bench_parametrize_flips PRIVATE sqe::sqe)
set_target_properties(sqe_bench_parametrize_flips PROPERTIES EXCLUDE_FROM_ALL ON)

# --beta auto: a trial refactorised with the kept analysis vs a new minimizer per beta (ASAP,
# 10k and 160k triangles; docs/cli.md "--beta auto").
add_executable(sqe_bench_beta_refactorize bench_beta_refactorize.cpp)
target_link_libraries(sqe_bench_beta_refactorize PRIVATE sqe::sqe)
set_target_properties(sqe_bench_beta_refactorize PROPERTIES EXCLUDE_FROM_ALL ON)

# Does beta mean the same on every tessellation? Spread of planar ASAP / ARAP results between
# tessellations and refinement levels of Fig. 7's bar and of planar_woody.obj for the paper, scale
# and gradient normalisations of B (docs/smoothing-norm.md).
add_executable(sqe_bench_beta_normalization bench_beta_normalization.cpp)
target_link_libraries(sqe_bench_beta_normalization PRIVATE sqe::sqe)
set_target_properties(sqe_bench_beta_normalization PROPERTIES EXCLUDE_FROM_ALL ON)

# Handle edits without refactorising (EditableQuadraticProblem) vs a new QuadraticProblem: add 1,
# 10, 100 / remove 1, 10 handle vertices, planar ASAP at 100k and 1M triangles (docs/handles.md).
add_executable(sqe_bench_edits bench_edits.cpp)
target_link_libraries(sqe_bench_edits PRIVATE sqe::sqe)
set_target_properties(sqe_bench_edits PROPERTIES EXCLUDE_FROM_ALL ON)

# Peer comparison with CGAL's Surface_mesh_deformation: set-up and time per iteration of
# CGAL SPOKES_AND_RIMS / ORIGINAL_ARAP (SparseLU, CHOLMOD) against sqe surface ARAP on the same
# mesh, handles and iteration count (docs/benchmarks.md). Only when CGAL (header-only, Debian
# libcgal-dev) and CHOLMOD are found; configuring without them skips this target.
find_package(CGAL QUIET)
if(CGAL_FOUND AND TARGET SuiteSparse::CHOLMOD)
  include(CGAL_Eigen3_support)
  if(TARGET CGAL::Eigen3_support)
    add_executable(sqe_bench_cgal_peer bench_cgal_peer.cpp)
    target_link_libraries(sqe_bench_cgal_peer PRIVATE sqe::sqe CGAL::CGAL CGAL::Eigen3_support SuiteSparse::CHOLMOD)
    set_target_properties(sqe_bench_cgal_peer PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()
if(NOT TARGET sqe_bench_cgal_peer)
  message(STATUS "sqe: CGAL not found; sqe_bench_cgal_peer is disabled")
endif()

# The cost of beta > 0: E^T W_n E through D_n E vs direct vs refill, CHOLMOD orderings
# (fill, flops, analyse, factorise), the whole ASAP run at beta 0 and 0.4 (docs/benchmarks.md).
if(SQE_WITH_CHOLMOD)
  add_executable(sqe_bench_beta_cost bench_beta_cost.cpp)
  target_link_libraries(sqe_bench_beta_cost PRIVATE sqe::sqe SuiteSparse::CHOLMOD)
  set_target_properties(sqe_bench_beta_cost PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# LSCM end to end at beta 0 with the cancelling u-v couplings left out vs kept (caps of 160k and
# 640k triangles, or given meshes subdivided; docs/benchmarks.md).
add_executable(sqe_bench_lscm bench_lscm.cpp)
target_link_libraries(sqe_bench_lscm PRIVATE sqe::sqe)
set_target_properties(sqe_bench_lscm PROPERTIES EXCLUDE_FROM_ALL ON)

# Peer comparison with libigl: LSCM end to end, ARAP parametrisation and surface ARAP
# per iteration against igl::lscm / igl::arap on the same meshes, pins and handles
# (docs/benchmarks.md). libigl is not a Debian package: the target exists only when configured
# with -DSQE_LIBIGL_INCLUDE_DIR=<a libigl checkout>/include (header-only use).
set(SQE_LIBIGL_INCLUDE_DIR "" CACHE PATH "libigl's include directory, for sqe_bench_libigl_peer (optional)")
if(SQE_LIBIGL_INCLUDE_DIR)
  if(NOT EXISTS "${SQE_LIBIGL_INCLUDE_DIR}/igl/arap.h")
    message(FATAL_ERROR "SQE_LIBIGL_INCLUDE_DIR=${SQE_LIBIGL_INCLUDE_DIR} has no igl/arap.h")
  endif()
  add_executable(sqe_bench_libigl_peer bench_libigl_peer.cpp)
  target_include_directories(sqe_bench_libigl_peer SYSTEM PRIVATE "${SQE_LIBIGL_INCLUDE_DIR}")
  target_link_libraries(sqe_bench_libigl_peer PRIVATE sqe::sqe)
  set_target_properties(sqe_bench_libigl_peer PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# `sqe edit` latency: drag frames in process and through the server, 10k-1M triangles and tets
# (docs/editor.md).
if(TARGET sqe::editor)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SQE_BENCH_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  add_executable(sqe_bench_editor bench_editor.cpp)
  target_link_libraries(sqe_bench_editor PRIVATE sqe::editor PkgConfig::SQE_BENCH_HTTPLIB)
  set_target_properties(sqe_bench_editor PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# The PETSc table of docs/scaling.md: one row per run, under mpirun or not (bench/petsc_table.sh).
if(SQE_WITH_PETSC)
  add_executable(sqe_bench_petsc bench_petsc.cpp)
  target_link_libraries(sqe_bench_petsc PRIVATE sqe::sqe MPI::MPI_CXX)
  set_target_properties(sqe_bench_petsc PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# The library call of `sqe parametrize --method lscm`, one run per process (bench/program_table.py
# --library interleaves it with the program's runs).
add_executable(sqe_bench_parametrize_call bench_parametrize_call.cpp)
target_link_libraries(sqe_bench_parametrize_call PRIVATE sqe::sqe)
set_target_properties(sqe_bench_parametrize_call PROPERTIES EXCLUDE_FROM_ALL ON)

# libigl's whole LSCM run (read, lscm, write: one process per run), the peer row of
# bench/program_table.py --libigl-run. Only with -DSQE_LIBIGL_INCLUDE_DIR, like the peer bench.
if(SQE_LIBIGL_INCLUDE_DIR)
  add_executable(sqe_bench_libigl_lscm_run bench_libigl_lscm_run.cpp)
  target_include_directories(sqe_bench_libigl_lscm_run SYSTEM PRIVATE "${SQE_LIBIGL_INCLUDE_DIR}")
  target_link_libraries(sqe_bench_libigl_lscm_run PRIVATE Eigen3::Eigen)
  set_target_properties(sqe_bench_libigl_lscm_run PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# The cholmod backend's fixed choices (split, ordering) against split=auto on LSCM's free block,
# in process (docs/benchmarks.md, "The factorisation choice").
if(TARGET SuiteSparse::CHOLMOD)
  add_executable(sqe_bench_cholmod_choice bench_cholmod_choice.cpp)
  target_link_libraries(sqe_bench_cholmod_choice PRIVATE sqe::sqe SuiteSparse::CHOLMOD)
  set_target_properties(sqe_bench_cholmod_choice PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# The volume ARAP local step on a 96k-tet box: per-tet vs batched rotation fits, and
# assemble_target on 1 and 2 threads (docs/benchmarks.md, "Program level").
add_executable(sqe_bench_tet_local_step bench_tet_local_step.cpp)
target_link_libraries(sqe_bench_tet_local_step PRIVATE sqe::sqe)
set_target_properties(sqe_bench_tet_local_step PROPERTIES EXCLUDE_FROM_ALL ON)

# Every state evaluated against the states the stopping rule needs: 10 steps of surface and volume
# ARAP at beta 0 (docs/benchmarks.md, "Program level").
add_executable(sqe_bench_energy_evaluation bench_energy_evaluation.cpp)
target_link_libraries(sqe_bench_energy_evaluation PRIVATE sqe::sqe)
set_target_properties(sqe_bench_energy_evaluation PROPERTIES EXCLUDE_FROM_ALL ON)
