# The packages users install (label packaging; both reuse this build, nothing is compiled twice):
#   packaging_pip  `pip install .` into a virtual environment, packing this build's module
#   packaging_deb  cpack -G DEB, apt-get install of sqe and sqe-dev, the program and the consumer
#                  project against /usr, apt-get remove (root only; skipped otherwise)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
if(SQE_BUILD_PYTHON)  # python/ is configured after tests/
  add_test(NAME packaging_pip
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${work}/pip ${PROJECT_VERSION})
  set_tests_properties(packaging_pip PROPERTIES LABELS packaging SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
if(TARGET sqe_cli)
  add_test(NAME packaging_deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${work}/deb ${PROJECT_VERSION})
  # apt-get waits (up to 5 min) for the lock of another install on the machine.
  set_tests_properties(packaging_deb PROPERTIES LABELS packaging SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
