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
# CHOLMOD's supernodal module is GPL: OFF builds a binary with permissive dependencies only.
option(SQE_WITH_CHOLMOD "Build the CHOLMOD backend (SuiteSparse)" ON)
# The "petsc" backend (Krylov + AMG, MUMPS, under MPI): on when PETSc (Debian petsc-dev) is found.
option(SQE_WITH_PETSC "Build the PETSc backend when PETSc is found" ON)

# libFuzzer targets of the mesh readers; need clang (see fuzz/README.md). Not run by ctest.
option(SQE_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(SQE_WITH_RENDER "Build sqe::render (PNG / SVG figures, needs Cairo)" ON)
# The parts as shared libraries with SONAMEs (what the Debian package ships), or static archives.
option(BUILD_SHARED_LIBS "Build the sqe parts as shared libraries" ON)

# The Python module `import sqe` (python/): on by default when pybind11 is installed
# (Debian: pybind11-dev python3-pybind11); built for /usr/bin/python3 unless Python3_EXECUTABLE is set.
include(python/find_python.cmake)
option(SQE_BUILD_PYTHON "Build the Python module sqe (pybind11)" ${pybind11_FOUND})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(sqeVersion)
include(sqeComponent)
# Installed programs find the installed parts beside them ($ORIGIN/../lib) unless the library
# folder is one the loader searches anyway; build-tree programs and tests use the build folders.
list(FIND CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES "${CMAKE_INSTALL_FULL_LIBDIR}" _sqe_system_libdir)
if(_sqe_system_libdir EQUAL -1 AND NOT DEFINED CMAKE_INSTALL_RPATH)
  file(RELATIVE_PATH _sqe_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set(CMAKE_INSTALL_RPATH "$ORIGIN/${_sqe_bin_to_lib}")
endif()
# What has no install component of its own (the umbrella target's files) belongs to the headers
# and CMake files, "dev" (cmake/packaging.cmake).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME dev)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
if(SQE_WITH_CHOLMOD)
  find_package(CHOLMOD REQUIRED)
endif()
if(SQE_WITH_PETSC)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc)
  endif()
  find_package(MPI QUIET COMPONENTS CXX)
  if(PETSC_FOUND AND MPI_CXX_FOUND)
    message(STATUS "sqe: PETSc ${PETSC_VERSION} found: the petsc backend is built")
  else()
    message(STATUS "sqe: PETSc or MPI not found; the petsc backend is disabled")
    set(SQE_WITH_PETSC OFF)
  endif()
endif()
# Ceres provides the nonlinear reference solutions; the core library does not need it.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  message(STATUS "sqe: Ceres Solver ${Ceres_VERSION} found")
  # Ceres's package names the BLAS Ceres was built with, ATLAS's libf77blas and libatlas, on its
  # own target, on CHOLMOD's and on CMake's BLAS and LAPACK targets. Linked into a part, they
  # would bind CHOLMOD's BLAS calls to ATLAS whatever libblas.so.3 the system's alternatives
  # choose, and make the package depend on ATLAS. liblapack.so.3 (Ceres's and sqe's LAPACK calls)
  # and libblas.so.3 (CHOLMOD's) stay.
  foreach(target Ceres::ceres SuiteSparse::CHOLMOD BLAS::BLAS LAPACK::LAPACK)
    if(TARGET ${target})
      get_target_property(linked ${target} INTERFACE_LINK_LIBRARIES)
      if(linked)
        list(FILTER linked EXCLUDE REGEX "/lib(f77blas|atlas|ptf77blas)\\.so$")
        set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${linked}")
      endif()
    endif()
  endforeach()
else()
  message(STATUS "sqe: Ceres Solver not found; nonlinear references are disabled")
endif()

# One target per part (see framework/CMakeLists.txt for the direction of dependencies).
add_subdirectory(backends)
add_subdirectory(energies)
add_subdirectory(framework)

if(SQE_BUILD_CLI)
  add_subdirectory(cli)
  sqe_add_version(sqe_cli_library REVISION)  # `sqe --version`, the reports' "version"
endif()
if(SQE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SQE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The API reference (Doxygen): target sqe_api_docs, test api_docs.
add_subdirectory(docs)
if(SQE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SQE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SQE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# An installed sqe is found with find_package(sqe [COMPONENTS core backends ...]).
install(FILES cmake/FindCHOLMOD.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe COMPONENT dev)
configure_package_config_file(cmake/sqeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sqeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sqeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sqeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sqeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe COMPONENT dev)

# cpack -G DEB: the packages sqe and sqe-dev.
include(packaging)
