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

void SurfaceArapEnergy::project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                                       LocalMatrix& target) const {
  // |P_t R|^2 = 2 for every rotation, so the closest P_t R maximises <R, P_t X>. P_t X has rank
  // <= 2 and its null vector m = y0 x y1 (y the rows of B_t^T X, B_t the rest frame) completes
  // the rotation: R maps n_t to m / |m|, which makes det R = +1 with the largest <R, P_t X>.
  const Eigen::Vector3d n = triangle_normal(mesh_, t);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::Matrix3d X = value;
  const Eigen::Matrix<double, 3, 2> B = triangle_frame(mesh_, t);
  const Eigen::Matrix<double, 2, 3> Y = B.transpose() * X;
  Eigen::Vector3d m = Y.row(0).transpose().cross(Y.row(1).transpose());
  if (m.norm() > 0) {
    m.normalize();
  } else {  // rank < 2: the deformed triangle's normal, as the independent fit takes
    const Eigen::Vector3d a = state.row(mesh_.elements(t, 0)).transpose(), b = state.row(mesh_.elements(t, 1)).transpose(),
                          c = state.row(mesh_.elements(t, 2)).transpose();
    m = (b - a).cross(c - a);
    m = m.norm() > 0 ? m.normalized() : n;
  }
  target = P * closest_surface_rotation(P * X, n, m);
}

}  // namespace sqe
