# The sqe program: the library sqe::cli (every command, entered by sqe::cli::run in <sqe/cli.h>)
# and the thin main of `sqe`. A program that registers its own energies or solvers links
# sqe::cli and calls run() to get every command for them (examples/custom_energy_cli.cpp). Its
# libraries (CLI11, nlohmann-json, fmt, spdlog) are the program's only: the sqe library targets
# do not link them.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_library(sqe_cli_library STATIC run.cpp run_options.cpp run_file.cpp report.cpp command_run.cpp iteration_options.cpp deform_command.cpp parametrize_command.cpp
  render_command.cpp figure_options.cpp demo_command.cpp check_command.cpp mesh_quality_options.cpp progress.cpp input_mesh.cpp
  flow_command.cpp select_command.cpp registry_commands.cpp version.cpp allocator_policy.cpp)
add_library(sqe::cli ALIAS sqe_cli_library)
target_include_directories(sqe_cli_library PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
if(TARGET CLI11::CLI11)
  target_link_libraries(sqe_cli_library PRIVATE CLI11::CLI11)
else()  # header-only; some distributions ship no CMake config
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  target_include_directories(sqe_cli_library SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
endif()
target_link_libraries(sqe_cli_library PUBLIC sqe::sqe PRIVATE nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
# `sqe compare` and --reference ceres run the Ceres references: only in a build that has them.
if(TARGET sqe::references)
  target_sources(sqe_cli_library PRIVATE compare_command.cpp method_spec.cpp reference_gap.cpp)
  target_link_libraries(sqe_cli_library PUBLIC sqe::references)
  target_compile_definitions(sqe_cli_library PUBLIC SQE_WITH_REFERENCES)
endif()
# `sqe edit`: only in a build with the editor (cpp-httplib, three.js).
if(TARGET sqe::editor)
  target_sources(sqe_cli_library PRIVATE edit_command.cpp)
  target_link_libraries(sqe_cli_library PUBLIC sqe::editor)
  # Its web server is a module the library loads (shared builds): built with the program.
  if(TARGET sqe_editor_http)
    add_dependencies(sqe_cli_library sqe_editor_http)
  endif()
  target_compile_definitions(sqe_cli_library PUBLIC SQE_WITH_EDITOR)
endif()
target_compile_options(sqe_cli_library PRIVATE -Wall -Wextra -Wpedantic)

if(BUILD_SHARED_LIBS)
  # `sqe` is a small launcher (libc and the allocator policy) that loads the program,
  # libsqe_program, after choosing the allocator: the one exec it may make then costs the load of
  # a small executable, not of the program's libraries (launcher.cpp).
  sqe_add_module(sqe_program program.cpp)
  target_link_libraries(sqe_program PRIVATE sqe::cli)
  set_target_properties(sqe_cli_library PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_executable(sqe_cli launcher.cpp allocator_policy.cpp)
  target_include_directories(sqe_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  file(RELATIVE_PATH bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  target_compile_definitions(sqe_cli PRIVATE "SQE_PROGRAM_LIBRARY=\"$<TARGET_SONAME_FILE_NAME:sqe_program>\""
                                             "SQE_BIN_TO_LIB=\"${bin_to_lib}/\"")
  target_link_libraries(sqe_cli PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(sqe_cli sqe_program)
  # The build tree's launcher finds the program beside it; the installed one in the library folder.
  set_target_properties(sqe_cli PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:sqe_program>")
else()
  add_executable(sqe_cli main.cpp)
  target_link_libraries(sqe_cli PRIVATE sqe::cli)
endif()
set_target_properties(sqe_cli PROPERTIES OUTPUT_NAME sqe)
target_compile_options(sqe_cli PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS sqe_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
