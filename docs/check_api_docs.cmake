# Runs Doxygen on the API reference's configuration (DOXYFILE) into WORK_DIR and fails, listing
# them, when it warns: cmake -DDOXYGEN=... -DDOXYFILE=... -DWORK_DIR=... -P check_api_docs.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(log ${WORK_DIR}/warnings.log)
# The test's own output folder and warning log; everything else as the sqe_api_docs target has it.
file(WRITE ${WORK_DIR}/Doxyfile "@INCLUDE = ${DOXYFILE}\nOUTPUT_DIRECTORY = ${WORK_DIR}\nWARN_LOGFILE = ${log}\n")
execute_process(COMMAND ${DOXYGEN} ${WORK_DIR}/Doxyfile WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "doxygen failed (exit ${status})")
endif()
file(READ ${log} warnings)
if(NOT warnings STREQUAL "")
  string(REGEX MATCHALL "warning:" count "${warnings}")
  list(LENGTH count count)
  message(FATAL_ERROR "doxygen warned ${count} times:\n${warnings}")
endif()
message(STATUS "doxygen: no warnings (${WORK_DIR}/html/index.html)")
