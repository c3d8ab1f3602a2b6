# pytest files, one ctest each, run with the interpreter the module was built for and the module's
# build folder on PYTHONPATH. Without pytest they skip (exit 77) saying so.
set(site ${PROJECT_BINARY_DIR}/python/site)
set(cli "")
if(TARGET sqe_cli)
  set(cli $<TARGET_FILE:sqe_cli>)
endif()
set(env PYTHONPATH=${site} SQE_CLI=${cli} SQE_SOURCE_DIR=${PROJECT_SOURCE_DIR} SQE_DATA_DIR=$ENV{SQE_DATA_DIR})
foreach(topic deform_matches_program program_options problem flow handles render notebook energies smoothing_norm quadratic_problem editable_quadratic_problem array_energy errors mesh_io docs_snippet stubs)
  add_test(NAME python_${topic}
           COMMAND ${CMAKE_COMMAND} -E env ${env} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${topic}.py)
  set_tests_properties(python_${topic} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# cmake --install into a temporary prefix, then `import sqe` from that prefix's site folder alone.
add_test(NAME python_install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install
                 -DPYTHON=${Python3_EXECUTABLE} -DSITE=${SQE_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_module.cmake)
