# Installs BUILD_DIR into WORK_DIR/prefix and imports sqe with PYTHON, PYTHONPATH = prefix/SITE only
# (the module must not come from the build tree). Run by ctest:
# cmake -DBUILD_DIR=.. -DWORK_DIR=.. -DPYTHON=.. -DSITE=.. -P install_module.cmake
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${code}): ${err}")
endif()
set(check "import sqe, numpy as np; assert sqe.__file__.startswith('${WORK_DIR}/prefix/${SITE}'), sqe.__file__; \
V = np.array([[0., 0.], [1., 0.], [0., 1.], [1., 1.]]); F = np.array([[0, 1, 2], [1, 3, 2]]); \
U, r = sqe.deform(V, F, [0, 3], [[0., 0.], [2., 2.]]); assert np.allclose(U, 2 * V), U; print(sqe.__file__)")
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${WORK_DIR}/prefix/${SITE} ${PYTHON} -c "${check}"
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "import sqe from the installed prefix failed (${code})")
endif()
