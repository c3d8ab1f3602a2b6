#include "input_mesh.h"

#include <spdlog/spdlog.h>

#include "sqe/apps/parametrization.h"

namespace sqe::cli {

ReadResult read_input_mesh(const std::string& path, bool triangulate_polygons) {
  ReadOptions options;
  options.triangulate_polygons = triangulate_polygons;
  ReadResult read = read_mesh(path, options);
  for (const auto& note : read.notes) spdlog::info("{}: note: {}", path, note);
  return read;
}

Mesh disk_surface(Mesh mesh, const std::string& path) {
  if (mesh.dimension() == 2) {
    mesh.vertices.conservativeResize(Eigen::NoChange, 3);
    mesh.vertices.col(2).setZero();
  }
  check_disk_topology(mesh, path);
  return mesh;
}

}  // namespace sqe::cli
