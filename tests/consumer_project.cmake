# Installs the build in BUILD_DIR to WORK_DIR/prefix, then configures, builds and runs the
# consumer project SOURCE_DIR against it with the components PARTS (comma-separated, empty: sqe::sqe).
# With PREFIX (and no BUILD_DIR) nothing is installed: the consumer is built against the sqe
# installed in PREFIX (the Debian package: /usr), which must be the one it finds.
# Run by ctest: cmake -DBUILD_DIR=.. -DSOURCE_DIR=.. -DWORK_DIR=.. -DPARTS=.. -P consumer_project.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
if(NOT PREFIX)
  set(PREFIX ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
endif()
set(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(PARTS)
  # A consumer of core + backends must not need pkg-config (and so Cairo) at all.
  list(APPEND configure "-DSQE_PARTS=${PARTS}" -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
endif()
run(${configure})
file(STRINGS ${WORK_DIR}/build/CMakeCache.txt found REGEX "^sqe_DIR:")
if(NOT found MATCHES "=${PREFIX}/")
  message(FATAL_ERROR "the consumer found sqe elsewhere than in ${PREFIX}: ${found}")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
execute_process(COMMAND ${WORK_DIR}/build/consumer WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE code
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "consumer exited with ${code}")
endif()
