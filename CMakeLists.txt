cmake_minimum_required(VERSION 3.20)
project(sqe VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solvers are unusably slow in a Debug build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

set(SQE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(SQE_TOP_LEVEL ON)
endif()
option(SQE_BUILD_TESTS "Build the GoogleTest suite" ${SQE_TOP_LEVEL})
option(SQE_BUILD_EXAMPLES "Build the examples" ${SQE_TOP_LEVEL})
option(SQE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${SQE_TOP_LEVEL})
option(SQE_BUILD_CLI "Build the sqe command-line program" ON)
# libFuzzer targets of the mesh readers; need clang (see fuzz/README.md). Not run by ctest.
option(SQE_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
# CHOLMOD's supernodal module is GPL: OFF builds a binary with permissive dependencies only.
option(SQE_WITH_CHOLMOD "Build the CHOLMOD backend (SuiteSparse)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
if(SQE_WITH_CHOLMOD)
  find_package(CHOLMOD REQUIRED)
endif()
# Ceres provides the nonlinear reference solutions; the core library does not need it.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  message(STATUS "sqe: Ceres Solver ${Ceres_VERSION} found")
else()
  message(STATUS "sqe: Ceres Solver not found; nonlinear references are disabled")
endif()

add_library(sqe
  framework/src/errors.cpp
  framework/src/mesh.cpp
  framework/src/mesh_io_read.cpp
  framework/src/mesh_io_write.cpp
  framework/src/text_tokenizer.cpp
  framework/src/atomic_file.cpp
  framework/src/topology.cpp
  framework/src/mesh_validation.cpp
  framework/src/assembly.cpp
  framework/src/smoothing_norm.cpp
  framework/src/piecewise_linear_norm.cpp
  framework/src/quadratic_problem.cpp
  framework/src/parallelism.cpp
  framework/src/gradient_operator.cpp
  framework/src/mesh_generators.cpp
  framework/src/energy_minimizer.cpp
  framework/src/sparse_products.cpp
  framework/src/local_global.cpp
  framework/src/stacked_norm.cpp
  framework/src/render.cpp
  framework/src/handles_io.cpp
  framework/src/deformation_metrics.cpp
  energies/src/deformation_gradient.cpp
  energies/src/linear_planar_deformation.cpp
  energies/src/gradient_field.cpp
  energies/src/planar_arap.cpp
  energies/src/planar_deformation.cpp
  energies/src/tikhonov.cpp
  energies/src/surface_energies.cpp
  energies/src/parametrization.cpp
  energies/src/surface_deformation.cpp
  backends/src/linear_solver.cpp
  backends/src/ldlt_solver.cpp
  backends/src/cg_solver.cpp
)
add_library(sqe::sqe ALIAS sqe)
target_include_directories(sqe PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/framework/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/energies/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/backends/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sqe PUBLIC Eigen3::Eigen TBB::tbb PRIVATE PkgConfig::CAIRO)
if(SQE_WITH_CHOLMOD)
  target_sources(sqe PRIVATE backends/src/cholmod_solver.cpp)
  target_link_libraries(sqe PRIVATE SuiteSparse::CHOLMOD)
  target_compile_definitions(sqe PRIVATE SQE_WITH_CHOLMOD)
endif()
target_compile_options(sqe PRIVATE -Wall -Wextra -Wpedantic)

if(SQE_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(SQE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SQE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(SQE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SQE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# An installed sqe is found with find_package(sqe) and linked as sqe::sqe.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS sqe EXPORT sqeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY framework/include/ energies/include/ backends/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sqeTargets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
install(FILES cmake/FindCHOLMOD.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
configure_package_config_file(cmake/sqeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sqeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sqeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sqeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sqeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
