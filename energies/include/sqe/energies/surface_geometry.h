#pragma once
// Per-triangle geometry of surfaces in 3D that the surface energies share: normals, tangent
// frames, the closest rotation to a surface deformation gradient.
#include <Eigen/Core>

#include "sqe/mesh.h"

namespace sqe {

/// Throws MeshError unless `mesh` is a triangle mesh with 3 coordinates; `what` names the energy.
void require_surface(const Mesh& mesh, const char* what);

/// [n]_x: the matrix of the cross product n x (.).
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& n);

/// Unit normal of triangle t (right-hand rule of its vertex order).
Eigen::Vector3d triangle_normal(const Mesh& mesh, Index t);

/// Orthonormal frame B_t (3 x 2) of triangle t's plane: first column along edge (i, j), second
/// n_t x first, so that (B_t, n_t) is right-handed.
Eigen::Matrix<double, 3, 2> triangle_frame(const Mesh& mesh, Index t);

/// The closest rotation to a surface deformation gradient F (3 x 3, rows = axes, singular along
/// the rest normal) as the paper describes: in the SVD F = S Sigma T^T the columns of the
/// vanishing singular value are replaced by the rest normal (S) and the deformed normal (T),
/// det(S T^T) = +1.
Eigen::Matrix3d closest_surface_rotation(const Eigen::Matrix3d& F, const Eigen::Vector3d& rest_normal,
                                         const Eigen::Vector3d& deformed_normal);

}  // namespace sqe
