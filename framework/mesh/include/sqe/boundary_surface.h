#pragma once
// The boundary surface of a tetrahedral mesh: the faces that belong to one tet only, as a
// triangle mesh, for writing tet results to surface formats (OBJ, OFF, PLY) and for rendering.
#include <Eigen/Core>

#include "sqe/mesh.h"

namespace sqe {

/// The boundary of a tet mesh as a triangle mesh on the vertices the boundary uses.
///   surface  |Vb| x 3 vertices (copied from the tet mesh, with their uv when it has uv) and
///            |F| x 3 triangles, oriented outward for positively oriented tets (their normals
///            (b - a) x (c - a) point out of the volume)
///   tet      |F|   the tet each face belongs to (per-tet values become per-face values through it)
///   vertex   |Vb|  the tet-mesh index of each surface vertex, increasing
/// Faces are sorted by their sorted vertex indices, so the order depends on the connectivity only.
struct BoundarySurface {
  Mesh surface;
  Eigen::VectorXi tet;
  Eigen::VectorXi vertex;
  Index face_count() const { return surface.element_count(); }
};

/// The boundary surface of `tets`. Throws MeshError when the mesh is not tetrahedral (or its
/// vertices are not 3D), or when a face is shared by more than two tets (non-manifold; the
/// message names the face and its tets). Indices must be in range (validate_mesh checks that).
BoundarySurface boundary_surface(const Mesh& tets);

/// `values` per tet (|T|) as values per boundary face (|F|): values(boundary.tet(f)).
Eigen::VectorXd per_boundary_face(const BoundarySurface& boundary, const Eigen::VectorXd& values);

}  // namespace sqe
