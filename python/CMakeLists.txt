# The Python module `sqe` (pybind11): numpy arrays in and out, scipy.sparse for sparse matrices.
# Interpreter and pybind11: see find_python.cmake (included by the top-level CMakeLists.txt).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(sqe_python
  src/module.cpp
  src/array_checks.cpp
  src/arrays_out.cpp
  src/progress_bridge.cpp
  src/call_options.cpp
  src/mesh_arrays.cpp
  src/report_dict.cpp
  src/array_energy.cpp
  src/bind_errors.cpp
  src/bind_mesh_io.cpp
  src/bind_pipelines.cpp
  src/bind_problems.cpp
  src/bind_flow.cpp
  src/bind_handles.cpp
  src/bind_norm.cpp
  src/bind_minimizers.cpp
  src/bind_builtin_energy.cpp
  src/bind_generators.cpp)
# The package sqe/: the extension sqe._sqe beside __init__.py, py.typed and the stubs _sqe.pyi,
# laid out in the build tree as it is installed (PYTHONPATH=build/python/site).
set(SQE_PYTHON_PACKAGE_FILES __init__.py py.typed _sqe.pyi)
set_target_properties(sqe_python PROPERTIES OUTPUT_NAME _sqe
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/site/sqe)
foreach(file IN LISTS SQE_PYTHON_PACKAGE_FILES)
  configure_file(sqe/${file} ${CMAKE_CURRENT_BINARY_DIR}/site/sqe/${file} COPYONLY)
endforeach()
# Figures and glTF (sqe.render, render_panels, write_gltf) when sqe::render is built (Cairo).
if(TARGET sqe::render)
  target_sources(sqe_python PRIVATE src/bind_render.cpp)
  target_compile_definitions(sqe_python PRIVATE SQE_PYTHON_WITH_RENDER)
  target_link_libraries(sqe_python PRIVATE sqe::render)
  if(TARGET sqe_render_cairo)
    add_dependencies(sqe_python sqe_render_cairo)
  endif()
endif()
target_compile_options(sqe_python PRIVATE -Wall -Wextra)
sqe_add_version(sqe_python)  # sqe.__version__
target_link_libraries(sqe_python PRIVATE sqe::apps sqe::io sqe::energies sqe::backends sqe::core)

# Debian's interpreters look in PREFIX/lib/python3.X/dist-packages (/usr/local included), others
# in site-packages.
if(NOT SQE_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(any(p.endswith('dist-packages') for p in sys.path))"
                  OUTPUT_VARIABLE debian_layout OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(debian_layout STREQUAL "True")
    set(site_name dist-packages)
  else()
    set(site_name site-packages)
  endif()
  set(SQE_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${site_name}
      CACHE STRING "Where cmake --install puts the sqe module, relative to the prefix")
endif()
set(package_dir ${SQE_PYTHON_INSTALL_DIR}/sqe)
install(TARGETS sqe_python LIBRARY DESTINATION ${package_dir} COMPONENT python)
list(TRANSFORM SQE_PYTHON_PACKAGE_FILES PREPEND sqe/ OUTPUT_VARIABLE package_files)
install(FILES ${package_files} DESTINATION ${package_dir} COMPONENT python)
# The installed module finds the shared parts in the prefix's library folder, or beside it: a
# wheel (setup.py) installs the component "python" alone, which then carries the parts it links
# (not in a full install, where they are in the library folder already).
file(RELATIVE_PATH package_to_lib /prefix/${package_dir} /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(sqe_python PROPERTIES INSTALL_RPATH "$ORIGIN;$ORIGIN/${package_to_lib}")
if(BUILD_SHARED_LIBS)
  sqe_linked_components(sqe_python parts)
  if(TARGET sqe_backend_petsc)
    list(APPEND parts sqe_backend_petsc)  # loaded by sqe::backends from its own folder, not linked
  endif()
  if(TARGET sqe_render_cairo)
    list(APPEND parts sqe_render_cairo)  # loaded by sqe::render from its own folder, not linked
  endif()
  install(TARGETS ${parts} LIBRARY DESTINATION ${package_dir} COMPONENT python NAMELINK_SKIP EXCLUDE_FROM_ALL)
endif()
message(STATUS "sqe: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}); "
               "build tree: PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/site, installs to PREFIX/${SQE_PYTHON_INSTALL_DIR}/sqe")

if(SQE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
