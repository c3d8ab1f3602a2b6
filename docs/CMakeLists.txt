# The API reference of the public headers (Doxygen, docs/Doxyfile.in), not part of ALL:
#   cmake --build build --target sqe_api_docs   ->  build/docs/api/html/index.html
# The test api_docs (label docs) runs Doxygen on the same configuration and fails on any warning.
find_package(Doxygen QUIET)

set(SQE_API_DOCS_DIR ${CMAKE_CURRENT_BINARY_DIR}/api)
# The include/ folders of the parts, stripped from the header names the reference shows.
file(GLOB SQE_API_INCLUDE_DIRS LIST_DIRECTORIES true
  ${PROJECT_SOURCE_DIR}/framework/include ${PROJECT_SOURCE_DIR}/framework/*/include
  ${PROJECT_SOURCE_DIR}/backends/include ${PROJECT_SOURCE_DIR}/backends/*/include
  ${PROJECT_SOURCE_DIR}/energies/include ${PROJECT_SOURCE_DIR}/energies/*/include
  ${PROJECT_SOURCE_DIR}/cli/include)
list(JOIN SQE_API_INCLUDE_DIRS " " SQE_API_INCLUDE_DIRS)
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

if(DOXYGEN_FOUND)
  add_custom_target(sqe_api_docs
    COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "API reference: ${SQE_API_DOCS_DIR}/html/index.html"
    VERBATIM)
endif()

if(SQE_BUILD_TESTS)
  if(DOXYGEN_FOUND)
    add_test(NAME api_docs
      COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/api_test -P ${CMAKE_CURRENT_SOURCE_DIR}/check_api_docs.cmake)
  else()
    add_test(NAME api_docs COMMAND ${CMAKE_COMMAND} -E echo
      "api_docs skipped: doxygen not found (scripts/install-deps.sh installs it; then reconfigure)")
    set_tests_properties(api_docs PROPERTIES SKIP_REGULAR_EXPRESSION "api_docs skipped")
  endif()
  set_tests_properties(api_docs PROPERTIES LABELS docs)
endif()
