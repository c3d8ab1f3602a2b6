#pragma once
// Deformation gradients of planar piecewise-linear maps (sec. 5.1).
#include <Eigen/Core>

#include "sqe/mesh.h"

namespace sqe {

/// H_t (sec. 5.1): 4 x 6 with vec(F_t) = H_t u_t, where u_t = (u_i, u_j, u_k) stacks the 2D
/// positions of the element's vertices, F_t = G_t U_t (eq. 12; row a = spatial axis, column b =
/// coordinate, the transpose of the Jacobian) and vec is column-wise: (f11, f21, f12, f22).
/// Needs a planar mesh (2 coordinates); throws InvalidArgument otherwise.
Eigen::Matrix<double, 4, 6> planar_deformation_gradient_operator(const Mesh& mesh, Index t);

/// F_t = G_t U_t of element t for deformed positions U (|V| x 2): 2 x 2, transposed Jacobian.
Eigen::Matrix2d planar_deformation_gradient(const Mesh& mesh, Index t, const Eigen::MatrixXd& positions);

}  // namespace sqe
