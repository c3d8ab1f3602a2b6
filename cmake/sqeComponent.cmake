# sqe_add_component(NAME SOURCES...): the static library sqe_NAME, exported as sqe::NAME in its own
# export set (so a consumer can find_package(sqe COMPONENTS NAME) without the other parts), with
# the part's include/ folder as its public include directory.
function(sqe_add_component name)
  add_library(sqe_${name} ${ARGN})
  add_library(sqe::${name} ALIAS sqe_${name})
  set_target_properties(sqe_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(sqe_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(sqe_${name} PUBLIC cxx_std_17)
  target_compile_options(sqe_${name} PRIVATE -Wall -Wextra -Wpedantic)
  install(TARGETS sqe_${name} EXPORT sqe-${name}-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sqe-${name}-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
endfunction()

# sqe_add_interface_component(NAME PARTS...): the interface target sqe_NAME, exported as sqe::NAME
# in its own export set, linking the parts PARTS (sqe::...) and with the folder's include/ (its
# header <sqe/NAME.h>) as its include directory.
function(sqe_add_interface_component name)
  add_library(sqe_${name} INTERFACE)
  add_library(sqe::${name} ALIAS sqe_${name})
  set_target_properties(sqe_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(sqe_${name} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sqe_${name} INTERFACE ${ARGN})
  install(TARGETS sqe_${name} EXPORT sqe-${name}-targets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sqe-${name}-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
endfunction()
