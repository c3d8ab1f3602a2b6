# libFuzzer targets over the mesh readers (with validate_mesh) and the handle-file parser, and over
# the handle path files and run files (configure with clang: CXX=clang++ and -DSQE_BUILD_FUZZERS=ON).
# Only the reader sources are compiled with the fuzzer and sanitizer instrumentation, so the
# targets build in seconds and fuzz what they feed.
add_executable(sqe_fuzz_mesh_readers
  fuzz_mesh_readers.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/mesh_io_read.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/gmsh_reader.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/gmsh_binary_reader.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/file_bytes.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/vtk_content.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/vtk_reader.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/vtu_reader.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/stl_reader.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/text_tokenizer.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/file_names.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/input_file.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/handle_regions.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/mesh_validation.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/topology.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/boundary_surface.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/mesh_generators.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/errors.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/mesh.cpp)
target_include_directories(sqe_fuzz_mesh_readers PRIVATE ${PROJECT_SOURCE_DIR}/framework/mesh/include ${PROJECT_SOURCE_DIR}/framework/io/include)
# TBB: the facet sort and the element measures of the mesh sources run in parallel.
target_link_libraries(sqe_fuzz_mesh_readers PRIVATE Eigen3::Eigen TBB::tbb)
set(SQE_FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_compile_options(sqe_fuzz_mesh_readers PRIVATE ${SQE_FUZZ_FLAGS})
target_link_options(sqe_fuzz_mesh_readers PRIVATE ${SQE_FUZZ_FLAGS})

find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
add_executable(sqe_fuzz_text_inputs
  fuzz_text_inputs.cpp
  ${PROJECT_SOURCE_DIR}/cli/run_file.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/handle_paths_io.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/text_tokenizer.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/src/input_file.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/mesh_generators.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/errors.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/src/mesh.cpp)
target_include_directories(sqe_fuzz_text_inputs PRIVATE ${PROJECT_SOURCE_DIR}/cli
  ${PROJECT_SOURCE_DIR}/framework/mesh/include ${PROJECT_SOURCE_DIR}/framework/io/include)
target_link_libraries(sqe_fuzz_text_inputs PRIVATE Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(sqe_fuzz_text_inputs PRIVATE ${SQE_FUZZ_FLAGS})
target_link_options(sqe_fuzz_text_inputs PRIVATE ${SQE_FUZZ_FLAGS})
