# The framework's parts, each its own target; dependencies point one way:
#   core <- backends, energies, io <- apps, render;  sqe::sqe = all of them.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(apps)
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
