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

namespace {

/// A planar mesh as a surface in z = 0 (its connectivity unchanged).
Mesh in_3d(Mesh mesh) {
  if (mesh.dimension() == 2) {
    mesh.vertices.conservativeResize(Eigen::NoChange, 3);
    mesh.vertices.col(2).setZero();
  }
  return mesh;
}

}  // namespace

Mesh disk_surface(Mesh mesh, const std::string& path) {
  mesh = in_3d(std::move(mesh));
  check_disk_topology(mesh, path);
  return mesh;
}

Mesh disk_surface(Mesh mesh, const InteriorFacets& facets, const std::string& path) {
  mesh = in_3d(std::move(mesh));
  check_disk_topology(mesh, facets, path);
  return mesh;
}

}  // namespace sqe::cli
