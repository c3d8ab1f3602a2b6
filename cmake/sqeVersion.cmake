# The version of sqe in the sources: the header <sqe/version.h> (SQE_VERSION_STRING, from
# project(sqe VERSION ...)), installed with the headers; in the build tree a target includes it
# after sqe_add_version(TARGET [REVISION]) (the parts do not, so that a version change recompiles
# only what prints it). REVISION also compiles into TARGET the function `const char* sqe_revision()`:
# `git describe --always --dirty` of the source tree at build time, "" outside a git checkout.
set(SQE_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.h.in ${SQE_GENERATED_INCLUDE_DIR}/sqe/version.h @ONLY)
install(FILES ${SQE_GENERATED_INCLUDE_DIR}/sqe/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sqe COMPONENT dev)

set(_sqe_revision_script ${CMAKE_CURRENT_LIST_DIR}/write_revision.cmake)
function(sqe_add_version target)
  target_include_directories(${target} PRIVATE ${SQE_GENERATED_INCLUDE_DIR})
  if(NOT "REVISION" IN_LIST ARGN)
    return()
  endif()
  set(source ${PROJECT_BINARY_DIR}/generated/revision.cpp)
  # Run on every build (cheap), rewritten only when the revision changed, so an unchanged
  # checkout recompiles nothing.
  if(NOT TARGET sqe_revision)
    find_package(Git QUIET)
    execute_process(COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                            -DOUTPUT=${source} -P ${_sqe_revision_script})
    add_custom_target(sqe_revision BYPRODUCTS ${source}
      COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
              -DOUTPUT=${source} -P ${_sqe_revision_script}
      COMMENT "sqe: git revision" VERBATIM)
  endif()
  target_sources(${target} PRIVATE ${source})
  add_dependencies(${target} sqe_revision)
endfunction()
