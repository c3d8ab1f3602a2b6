# Finds the interpreter the module is built for and pybind11; sets pybind11_FOUND. Included by the
# top-level CMakeLists.txt before it decides SQE_BUILD_PYTHON.
# /usr/bin/python3 unless Python3_EXECUTABLE says otherwise: a pyenv shim first in PATH would
# otherwise give a Python without Debian's numpy, scipy and pytest.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the sqe Python module is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
set(pybind11_FOUND FALSE)
if(Python3_FOUND)
  # With Python3 found first, pybind11 uses it (its FindPython mode) instead of searching PATH.
  find_package(pybind11 CONFIG QUIET)
endif()
