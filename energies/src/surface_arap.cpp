#include "sqe/energies/surface_arap.h"

#include <Eigen/Geometry>

#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"

namespace sqe {

SurfaceArapEnergy::SurfaceArapEnergy(Mesh surface) : GradientFieldEnergy(std::move(surface), 3) {
  require_surface(mesh_, "ARAP surface deformation");
}

void SurfaceArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  const Eigen::Vector3d n = triangle_normal(mesh_, t);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  if (state.size() == 0) {
    target = P;
    return;
  }
  Eigen::Matrix3d U;
  for (int j = 0; j < 3; ++j) U.row(j) = state.row(mesh_.elements(t, j));
  const Eigen::Matrix3d F = gradients_.fixed<3, 3>(t) * U;
  const Eigen::Vector3d a = U.row(0).transpose(), b = U.row(1).transpose(), c = U.row(2).transpose();
  Eigen::Vector3d deformed = (b - a).cross(c - a);
  deformed = deformed.norm() > 0 ? deformed.normalized() : n;
  target = P * closest_surface_rotation(F, n, deformed);
}

}  // namespace sqe
