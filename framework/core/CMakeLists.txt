# sqe::core — mesh geometry, the operator framework and the solve stack together, with the
# header <sqe/core.h>: an interface target linking sqe::mesh, sqe::operators and sqe::solve, so
# that a consumer of core (and find_package(sqe COMPONENTS core)) gets all three.
add_library(sqe_core INTERFACE)
add_library(sqe::core ALIAS sqe_core)
set_target_properties(sqe_core PROPERTIES EXPORT_NAME core)
target_include_directories(sqe_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sqe_core INTERFACE sqe::mesh sqe::operators sqe::solve)
install(TARGETS sqe_core EXPORT sqe-core-targets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sqe-core-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
