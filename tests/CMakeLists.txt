find_package(GTest REQUIRED)
include(GoogleTest)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# One test program per part, linking that part and what it depends on. The programs that solve
# also link sqe::backends (the built-in implementations of sqe::solve's solver interface, registered
# by register_builtin_solvers.cpp); the solve and backend tests build their systems from built-in
# energies, and the apps tests read and write meshes with sqe::io. Tests that read ../shared/data
# find it through SQE_DATA_DIR and skip (saying why) without it.
#   sqe_test_program(NAME SOURCES files... LINKS targets... [SOURCE_DIR])
# SOURCE_DIR: the tests read files of the source tree (SQE_SOURCE_DIR).
function(sqe_test_program name)
  cmake_parse_arguments(arg "SOURCE_DIR" "" "SOURCES;LINKS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LINKS} GTest::gtest_main)
  if(TARGET sqe_render_cairo)
    add_dependencies(${name} sqe_render_cairo)  # loaded by sqe::render, not linked
  endif()
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE SQE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  if(arg_SOURCE_DIR)
    target_compile_definitions(${name} PRIVATE SQE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  add_dependencies(sqe_tests ${name})
endfunction()
# Builds every test program (the scripts build this target).
add_custom_target(sqe_tests)

sqe_test_program(sqe_mesh_tests LINKS sqe::mesh SOURCES
  test_planar_mesh.cpp
  test_tet_quality.cpp
  test_topology.cpp)

sqe_test_program(sqe_operator_tests LINKS sqe::operators SOURCES
  test_element_facets.cpp
  test_smoothing_norm.cpp)

sqe_test_program(sqe_solve_tests LINKS sqe::solve sqe::backends sqe::energies SOURCES
  register_builtin_solvers.cpp
  test_quadratic_problem.cpp
  test_editable_quadratic_problem.cpp
  test_energy_interface.cpp
  test_coupled_local_step.cpp
  test_smoothed_normal_matrix.cpp
  test_mesh_part.cpp)

sqe_test_program(sqe_backend_tests LINKS sqe::backends sqe::energies SOURCES
  register_builtin_solvers.cpp
  test_backends.cpp
  test_backend_conformance.cpp
  test_cholmod_openmp.cpp
  test_cholmod_openblas.cpp
  test_petsc_backend.cpp
  test_petsc_shares.cpp)

# CHOLMOD's OpenMP regions (test_cholmod_openmp.cpp) are checked with OpenMP in the test too.
if(SQE_BACKENDS_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(sqe_backend_tests PRIVATE OpenMP::OpenMP_CXX)
  set_source_files_properties(test_cholmod_openmp.cpp test_cli_allocator.cpp PROPERTIES COMPILE_DEFINITIONS SQE_TESTS_CHOLMOD_OPENMP)
endif()

# With PETSc the petsc tests fail, not skip, when its solver cannot be made (a module not found).
if(SQE_WITH_PETSC)
  set_source_files_properties(test_petsc_backend.cpp PROPERTIES COMPILE_DEFINITIONS SQE_TESTS_WITH_PETSC)
endif()

sqe_test_program(sqe_energy_tests LINKS sqe::energies SOURCES
  test_rotation_fit.cpp)

sqe_test_program(sqe_io_tests LINKS sqe::io SOURCE_DIR SOURCES
  test_mesh_io.cpp
  test_mesh_io_hostile.cpp
  test_mesh_io_meshio.cpp
  test_mesh_io_roundtrip.cpp
  test_gmsh_reader.cpp
  test_boundary_surface.cpp
  test_text_tokenizer.cpp
  test_sha256.cpp
  test_handle_regions.cpp)

sqe_test_program(sqe_apps_tests LINKS sqe::apps sqe::io SOURCE_DIR SOURCES
  register_builtin_solvers.cpp
  test_bad_inputs.cpp
  test_assembly.cpp
  test_cholmod_split.cpp
  test_planar_edit_session.cpp
  test_asap.cpp
  test_arap.cpp
  test_tikhonov.cpp
  test_surface.cpp
  test_slim.cpp
  test_giraffe_reference.cpp
  test_akap.cpp
  test_beta_normalization.cpp
  test_energy_registry.cpp
  test_problems.cpp
  test_energy_evaluation.cpp)

if(TARGET sqe::render)
  # test_render reads the PNGs back with Cairo.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  sqe_test_program(sqe_render_tests LINKS sqe::render PkgConfig::CAIRO SOURCE_DIR SOURCES
    test_render.cpp
    test_figure_options.cpp
    test_gltf_validator.cpp)
  # The Khronos glTF validator (npm): tests/node/node_modules, installed by scripts/install-deps.sh.
  target_compile_definitions(sqe_render_tests PRIVATE SQE_GLTF_VALIDATOR_DIR="${PROJECT_SOURCE_DIR}/tests/node")
  # The glTF writer is checked with an independent reader when Debian's libtinygltf-dev is there.
  find_package(TinyGLTF CONFIG QUIET)
  if(TinyGLTF_FOUND)
    target_sources(sqe_render_tests PRIVATE test_gltf.cpp)
    target_link_libraries(sqe_render_tests PRIVATE TinyGLTF::TinyGLTF)
  else()
    message(STATUS "sqe: TinyGLTF not found; the glTF writer is not read back in the tests")
  endif()
endif()

# Nonlinear references (sqe::references) exist only when Ceres was found.
if(TARGET sqe::references)
  sqe_test_program(sqe_reference_tests LINKS sqe::references sqe::apps sqe::io SOURCES
    register_builtin_solvers.cpp
    test_ceres_reference.cpp
    test_injective_reference.cpp)
endif()

# The program's tests run build/cli/sqe and read its JSON reports.
if(TARGET sqe_cli)
  find_package(nlohmann_json 3 REQUIRED)
  sqe_test_program(sqe_cli_tests LINKS sqe::sqe nlohmann_json::nlohmann_json SOURCE_DIR SOURCES
    register_builtin_solvers.cpp
    test_cli.cpp
    test_cli_reliability.cpp
    test_cli_check.cpp
    test_cli_select.cpp
    test_cli_flow.cpp
    test_cli_beta_normalization.cpp
    test_cli_version.cpp
    test_cli_allocator.cpp
    test_beta_search.cpp
    test_per_vertex.cpp
    test_volume.cpp
    test_docs.cpp
    test_docs_options.cpp
    test_tutorial.cpp
    test_cli_mpi.cpp)
  target_compile_definitions(sqe_cli_tests PRIVATE SQE_CLI_PATH="$<TARGET_FILE:sqe_cli>")
  # test_cli_mpi.cpp runs the program under mpirun (skipped when there is none, or no PETSc).
  find_program(SQE_MPIRUN NAMES mpirun mpiexec)
  if(NOT SQE_MPIRUN)
    set(SQE_MPIRUN "")
  endif()
  set_source_files_properties(test_cli_mpi.cpp PROPERTIES COMPILE_DEFINITIONS SQE_MPIRUN_PATH="${SQE_MPIRUN}")
  add_dependencies(sqe_cli_tests sqe_cli)
  # On that file only, so that a version change recompiles nothing else.
  set_source_files_properties(test_cli_version.cpp PROPERTIES COMPILE_DEFINITIONS SQE_PROJECT_VERSION="${PROJECT_VERSION}")
  # `sqe compare` exists when the program links sqe::references.
  if(TARGET sqe::references)
    target_sources(sqe_cli_tests PRIVATE test_cli_compare.cpp)
  endif()
  # The figure options, checked on the PNGs' pixels (read back with Cairo).
  if(TARGET sqe::render)
    target_sources(sqe_cli_tests PRIVATE test_cli_figures.cpp)
    target_link_libraries(sqe_cli_tests PRIVATE PkgConfig::CAIRO)
    if(TARGET sqe_render_cairo)
      target_compile_definitions(sqe_cli_tests PRIVATE SQE_TESTS_RENDER_MODULE)  # Cairo loaded on the first figure
    endif()
  endif()
  # A program that registers its own energy and runs the command line (examples/custom_energy_cli.cpp).
  if(TARGET example_custom_energy_cli)
    target_sources(sqe_cli_tests PRIVATE test_cli_registered_energy.cpp)
    target_compile_definitions(sqe_cli_tests PRIVATE SQE_CUSTOM_ENERGY_CLI_PATH="$<TARGET_FILE:example_custom_energy_cli>")
    add_dependencies(sqe_cli_tests example_custom_energy_cli)
  endif()
endif()

# `sqe edit`: its session and server (sqe_editor_tests), and the page in headless Chromium driven
# by puppeteer-core (tests/node, installed by scripts/install-deps.sh; exit 77: skipped).
if(TARGET sqe::editor)
  pkg_check_modules(SQE_TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  sqe_test_program(sqe_editor_tests LINKS sqe::editor PkgConfig::SQE_TEST_HTTPLIB nlohmann_json::nlohmann_json SOURCES
    register_builtin_solvers.cpp
    test_editor.cpp)
  if(TARGET sqe_editor_http)
    add_dependencies(sqe_editor_tests sqe_editor_http)
  endif()
  if(TARGET sqe_cli)
    target_sources(sqe_cli_tests PRIVATE test_cli_edit.cpp)
    find_program(SQE_NODE node)
    if(SQE_NODE)
      add_test(NAME editor_browser COMMAND ${SQE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/editor_browser_test.mjs
        $<TARGET_FILE:sqe_cli> ${CMAKE_CURRENT_BINARY_DIR}/tmp/editor_browser ${CMAKE_CURRENT_BINARY_DIR}/editor_screenshots)
    else()
      add_test(NAME editor_browser COMMAND sh -c "echo 'SKIP: no node (the browser test drives Chromium from node)'; exit 77")
    endif()
    set_tests_properties(editor_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 LABELS browser)
  endif()
endif()

# No header of a part includes a header of a part above it (framework/CMakeLists.txt).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME part_includes COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_part_includes.py ${PROJECT_SOURCE_DIR})
endif()

# The example run files write what they wrote when run_file_outputs.sha256 was recorded (meshes,
# figures, reports without their timings): a change to sqe must leave them byte-identical, or
# say so by recording them again (tools/run_file_digests.py SQE SOURCE WORK > run_file_outputs.sha256).
if(Python3_Interpreter_FOUND AND TARGET sqe_cli)
  add_test(NAME run_file_outputs
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_file_digests.py $<TARGET_FILE:sqe_cli>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tmp/run_file_outputs
            ${CMAKE_CURRENT_SOURCE_DIR}/run_file_outputs.sha256)
endif()

# The examples run as smoke tests (they must exit 0 and write their figures).
set(SQE_EXAMPLE_OUT ${CMAKE_CURRENT_BINARY_DIR}/tmp/examples)
file(MAKE_DIRECTORY ${SQE_EXAMPLE_OUT})
if(SQE_BUILD_EXAMPLES)
  add_test(NAME example_custom_energy COMMAND example_custom_energy)
  add_test(NAME example_custom_energy_akap COMMAND example_custom_energy_akap)
  add_test(NAME example_custom_backend COMMAND example_custom_backend)
  add_test(NAME example_fig1_bar COMMAND example_fig1 "" ${SQE_EXAMPLE_OUT})
  add_test(NAME example_fig5_bar COMMAND example_fig5 "" ${SQE_EXAMPLE_OUT})
  add_test(NAME example_fig7 COMMAND example_fig7 ${SQE_EXAMPLE_OUT})
  add_test(NAME example_fig2 COMMAND example_fig2 ${SQE_EXAMPLE_OUT})
  add_test(NAME example_fig3 COMMAND example_fig3 ${SQE_EXAMPLE_OUT})
  add_test(NAME example_fig4 COMMAND example_fig4 ${SQE_EXAMPLE_OUT})
  add_test(NAME example_readme COMMAND example_readme WORKING_DIRECTORY ${SQE_EXAMPLE_OUT})
  add_test(NAME example_harmonic_core COMMAND example_harmonic_core)
endif()

# examples/consumer built out of tree against `cmake --install` output: once with the components
# core + backends only (pkg-config disabled, so nothing may need Cairo), once with sqe::sqe.
if(SQE_BUILD_EXAMPLES)
  foreach(parts IN ITEMS "core,backends" "")
    string(REPLACE "," "_" suffix "${parts}")
    if(suffix STREQUAL "")
      set(suffix umbrella)
    endif()
    add_test(NAME consumer_project_${suffix}
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/consumer_${suffix} -DPARTS=${parts}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_project.cmake)
    set_tests_properties(consumer_project_${suffix} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# pip install . and the Debian packages, installed and run (label packaging).
add_subdirectory(packaging)
