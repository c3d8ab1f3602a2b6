#pragma once
// The program's one way to read a command's input mesh, and to take it as a disk to parametrise.
#include <string>

#include "sqe/io/mesh_io.h"
#include "sqe/topology.h"

namespace sqe::cli {

/// read_mesh with the --triangulate choice; every reader note goes to the log as "PATH: note: ...".
/// Throws what read_mesh throws.
ReadResult read_input_mesh(const std::string& path, bool triangulate_polygons);

/// `mesh` (a triangle mesh read from `path`) as the disk surface a parametrisation maps: a planar
/// mesh becomes a surface in z = 0. Throws MeshError naming `path` unless it has disk topology
/// (check_disk_topology).
Mesh disk_surface(Mesh mesh, const std::string& path);
/// The same with the mesh's interior facets known (validated_interior_facets): no sort of all edges.
Mesh disk_surface(Mesh mesh, const InteriorFacets& facets, const std::string& path);

}  // namespace sqe::cli
