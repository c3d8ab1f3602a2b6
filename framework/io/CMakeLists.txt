# sqe::io — mesh files (OBJ, OFF, PLY, Medit, TetGen, Gmsh, STL, VTK legacy and XML), handle files, atomic writes.
sqe_add_component(io
  src/atomic_file.cpp
  src/file_names.cpp
  src/input_file.cpp
  src/sha256.cpp
  src/mesh_io_read.cpp
  src/gmsh_reader.cpp
  src/gmsh_binary_reader.cpp
  src/file_bytes.cpp
  src/vtk_content.cpp
  src/vtk_reader.cpp
  src/vtu_reader.cpp
  src/stl_reader.cpp
  src/mesh_io_write.cpp
  src/text_tokenizer.cpp
  src/handles_io.cpp
  src/handle_regions.cpp
  src/handle_paths_io.cpp
  src/vtk_collection.cpp)
target_link_libraries(sqe_io PUBLIC sqe::mesh)
