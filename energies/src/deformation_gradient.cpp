#include "sqe/energies/deformation_gradient.h"

#include <Eigen/Dense>

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {

Eigen::Matrix<double, 4, 6> planar_deformation_gradient_operator(const Mesh& mesh, Index t) {
  if (!mesh.is_planar()) throw InvalidArgument("planar deformation gradients need a planar triangle mesh");
  Eigen::Matrix<double, 3, 4> G;  // its top-left 2 x 3 block: G_t
  element_gradient_into(mesh, t, G);
  Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int j = 0; j < 3; ++j) H(a + 2 * b, 2 * j + b) = G(a, j);
  return H;
}

Eigen::Matrix2d planar_deformation_gradient(const Mesh& mesh, Index t, const Eigen::MatrixXd& positions) {
  Eigen::Matrix<double, 3, 4> gradient;
  element_gradient_into(mesh, t, gradient);
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = positions.row(mesh.elements(t, j)).head<2>();
  return gradient.topLeftCorner<2, 3>() * U;
}

}  // namespace sqe
