# `cpack -G DEB` in the build folder: two Debian packages made from the install components,
#   sqe      (runtime)  the program and the shared libraries,
#   sqe-dev  (dev)      the headers, the CMake package files (find_package(sqe)) and the namelinks;
# the Python module is installed by pip (pyproject.toml), not packaged here. The packages'
# library dependencies come from dpkg-shlibdeps (dpkg-dev); sqe-dev depends on sqe of the same
# version and on the -dev packages sqeConfig.cmake finds.
set(CPACK_PACKAGE_NAME sqe)
set(CPACK_PACKAGE_VENDOR "sqe developers")
set(CPACK_PACKAGE_CONTACT "sqe developers <sqe@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Smoothed quadratic energies on meshes: deformation and parametrisation")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)  # the symbol tables only: a Release build has no debug information
set(CPACK_PACKAGE_FILE_NAME sqe)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENT_DEV_DEPENDS runtime)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # NAME_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME sqe)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME sqe-dev)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "Smoothed quadratic energies on meshes: the sqe program and libraries
 Deformation (planar, surface, volume), parametrisation and flows of triangle and tetrahedral
 meshes with smoothed quadratic energies; the program sqe and the shared libraries libsqe_*.")
set(CPACK_DEBIAN_DEV_DESCRIPTION "Smoothed quadratic energies on meshes: headers and CMake files
 The C++ headers of the sqe libraries and their CMake package (find_package(sqe)).")
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# The shared libraries' dependencies (libtbb12, libcholmod3, libcairo2, ...) from the ELF files;
# the package's own libraries are looked up in its staging folder.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
# What sqeConfig.cmake looks for (find_dependency) and its compiler.
set(_sqe_dev_depends "libeigen3-dev (>= 3.4), libtbb-dev")
if(SQE_WITH_CHOLMOD)
  string(APPEND _sqe_dev_depends ", libsuitesparse-dev")
endif()
if(Ceres_FOUND)
  string(APPEND _sqe_dev_depends ", libceres-dev")
endif()
if(SQE_WITH_RENDER)
  string(APPEND _sqe_dev_depends ", libcairo2-dev, pkg-config")
endif()
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "${_sqe_dev_depends}")
include(CPack)
