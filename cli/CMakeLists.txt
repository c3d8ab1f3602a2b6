# The sqe program. Its libraries (CLI11, nlohmann-json, fmt, spdlog) are the program's only: the
# sqe library targets do not link them.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_executable(sqe_cli main.cpp run_options.cpp run_file.cpp report.cpp deform_command.cpp parametrize_command.cpp
  render_command.cpp demo_command.cpp check_command.cpp progress.cpp input_mesh.cpp
  flow_command.cpp select_command.cpp)
set_target_properties(sqe_cli PROPERTIES OUTPUT_NAME sqe)
if(TARGET CLI11::CLI11)
  target_link_libraries(sqe_cli PRIVATE CLI11::CLI11)
else()  # header-only; some distributions ship no CMake config
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  target_include_directories(sqe_cli SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
endif()
target_link_libraries(sqe_cli PRIVATE sqe::sqe nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
# `sqe compare` runs the Ceres references: only in a build that has them.
if(TARGET sqe::references)
  target_sources(sqe_cli PRIVATE compare_command.cpp method_spec.cpp reference_gap.cpp)
  target_link_libraries(sqe_cli PRIVATE sqe::references)
  target_compile_definitions(sqe_cli PRIVATE SQE_WITH_REFERENCES)
endif()
target_compile_options(sqe_cli PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS sqe_cli RUNTIME DESTINATION bin)
