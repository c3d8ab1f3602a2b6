#pragma once
// The program's one way to read a command's input mesh.
#include <string>

#include "sqe/io/mesh_io.h"

namespace sqe::cli {

/// read_mesh with the --triangulate choice; every reader note goes to the log as "PATH: note: ...".
/// Throws what read_mesh throws.
ReadResult read_input_mesh(const std::string& path, bool triangulate_polygons);

}  // namespace sqe::cli
