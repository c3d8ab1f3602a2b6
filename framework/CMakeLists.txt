# The framework's parts, each its own target; dependencies point one way:
#   mesh <- operators <- solve <- backends, energies <- apps;
#   mesh <- io <- render;  solve, energies <- references (with Ceres);
#   sqe::core = mesh + operators + solve (an interface target);
#   sqe::sqe = all of them but references.
# tests/check_part_includes.py checks that no header of a part includes one of a part above it.
add_subdirectory(mesh)
add_subdirectory(operators)
add_subdirectory(solve)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(apps)
# Nonlinear references (Ceres Solver): not part of the umbrella sqe::sqe, so that consumers of it
# need no Ceres; link sqe::references explicitly.
if(Ceres_FOUND)
  add_subdirectory(references)
endif()
if(SQE_WITH_RENDER)
  add_subdirectory(render)
endif()

# The umbrella target and its header <sqe/sqe.h>.
add_library(sqe INTERFACE)
add_library(sqe::sqe ALIAS sqe)
set_target_properties(sqe PROPERTIES EXPORT_NAME sqe)
target_include_directories(sqe INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sqe INTERFACE sqe::core sqe::io sqe::backends sqe::energies sqe::apps)
if(SQE_WITH_RENDER)
  target_link_libraries(sqe INTERFACE sqe::render)
endif()
install(TARGETS sqe EXPORT sqe-sqe-targets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sqe-sqe-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
