# Installs the build in BUILD_DIR to WORK_DIR/prefix, then configures, builds and runs the
# consumer project SOURCE_DIR against it with the components PARTS (comma-separated, empty: sqe::sqe).
# Run by ctest: cmake -DBUILD_DIR=.. -DSOURCE_DIR=.. -DWORK_DIR=.. -DPARTS=.. -P consumer_project.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
set(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
if(PARTS)
  # A consumer of core + backends must not need pkg-config (and so Cairo) at all.
  list(APPEND configure "-DSQE_PARTS=${PARTS}" -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
endif()
run(${configure})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
execute_process(COMMAND ${WORK_DIR}/build/consumer WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE code
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "consumer exited with ${code}")
endif()
