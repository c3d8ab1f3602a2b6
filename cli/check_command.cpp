// `sqe check MESH`: read and validate a mesh, print what it is.
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/topology.h"

namespace sqe::cli {

int check_command(const std::vector<std::string>& args) {
  const Arguments a(args, {}, {"triangulate", "allow-unreferenced"});
  if (a.positionals().size() != 1) throw UsageError("check needs exactly one MESH argument");
  const std::string path = a.positionals()[0];
  ReadOptions read_options;
  read_options.triangulate_polygons = a.has("triangulate");
  const ReadResult read = read_mesh(path, read_options);
  for (const auto& note : read.notes) std::cout << path << ": note: " << note << "\n";
  ValidationOptions options;
  options.allow_unreferenced_vertices = a.has("allow-unreferenced");
  validate_mesh(read.mesh, path, options);
  const Mesh& mesh = read.mesh;
  const Components components = connected_components(mesh);
  std::cout << path << ": " << mesh.vertex_count() << " vertices, " << mesh.element_count()
            << (mesh.is_tetrahedral() ? " tetrahedra" : " triangles") << ", " << components.count << " component(s)";
  if (!mesh.is_tetrahedral()) std::cout << ", " << boundary_loops(mesh).size() << " boundary loop(s)";
  std::cout << ", " << interior_facets(mesh).count() << (mesh.is_tetrahedral() ? " interior faces" : " interior edges")
            << ", minimum quality " << element_quality(mesh).minCoeff() << ": ok\n";
  return 0;
}

}  // namespace sqe::cli
