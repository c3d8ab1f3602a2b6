#include "sqe/energies/planar_arap.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "sqe/energies/deformation_gradient.h"
#include "sqe/errors.h"

namespace sqe {

PlanarArapEnergy::PlanarArapEnergy(Mesh planar_mesh) : GradientFieldEnergy(std::move(planar_mesh), 2) {
  if (!mesh_.is_planar()) throw MeshError("planar ARAP needs a planar triangle mesh with 2 coordinates per vertex");
}

void PlanarArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  if (state.size() == 0) {
    target = Eigen::Matrix2d::Identity();
    return;
  }
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = state.row(mesh_.elements(t, j)).head<2>();
  target = closest_rotation(gradients_.fixed<2, 3>(t) * U);
}

void PlanarArapEnergy::project_target(Index, const LocalMatrix& value, const Eigen::MatrixXd&,
                                      LocalMatrix& target) const {
  target = closest_rotation(Eigen::Matrix2d(value));
}

}  // namespace sqe
