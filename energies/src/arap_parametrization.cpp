#include "sqe/energies/arap_parametrization.h"

#include <Eigen/Geometry>

#include "sqe/energies/planar_arap.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"

namespace sqe {

ArapParametrizationEnergy::ArapParametrizationEnergy(Mesh surface) : GradientFieldEnergy(std::move(surface), 2) {
  require_surface(mesh_, "ARAP parametrisation");
  // The rest frames once, not once per local step.
  frames_.resize(static_cast<size_t>(mesh_.element_count()));
  frame_gradients_.resize(frames_.size());
  for (Index t = 0; t < mesh_.element_count(); ++t) {
    frames_[static_cast<size_t>(t)] = triangle_frame(mesh_, t);
    frame_gradients_[static_cast<size_t>(t)] = frames_[static_cast<size_t>(t)].transpose() * gradients_.fixed<3, 3>(t);
  }
}

Eigen::Matrix2d uv_deformation_gradient(const Mesh& surface, Index t, const Eigen::MatrixXd& uv) {
  // In the frame (e1 / |e1|, n x e1 / |e1|) the edges are P = [x1 x2; 0 y2] with x1 = |e1|,
  // x2 = e1 . e2 / |e1|, y2 = |e1 x e2| / |e1|; the UV edges D = [d1 d2] = J^T P.
  const Eigen::Vector3d p0 = surface.vertices.row(surface.elements(t, 0)).transpose();
  const Eigen::Vector3d e1 = surface.vertices.row(surface.elements(t, 1)).transpose() - p0;
  const Eigen::Vector3d e2 = surface.vertices.row(surface.elements(t, 2)).transpose() - p0;
  const double x1 = e1.norm(), x2 = e1.dot(e2) / x1, y2 = e1.cross(e2).norm() / x1;
  const Eigen::RowVector2d u0 = uv.row(surface.elements(t, 0));
  const Eigen::RowVector2d d1 = uv.row(surface.elements(t, 1)) - u0, d2 = uv.row(surface.elements(t, 2)) - u0;
  Eigen::Matrix2d J;  // J^T = D P^-1, P^-1 = [1 / x1, -x2 / (x1 y2); 0, 1 / y2]
  J.row(0) = d1 / x1;
  J.row(1) = (d2 - x2 * J.row(0)) / y2;
  return J;
}

void ArapParametrizationEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  const Eigen::Matrix<double, 3, 2>& B = frames_[static_cast<size_t>(t)];
  if (state.size() == 0) {
    target = B;
    return;
  }
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = state.row(mesh_.elements(t, j));
  target = B * closest_rotation(frame_gradients_[static_cast<size_t>(t)] * U);
}

void ArapParametrizationEnergy::project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd&,
                                               LocalMatrix& target) const {
  // |B_t R|^2 = 2 for every rotation, so the closest B_t R maximises <R, B_t^T value>.
  const Eigen::Matrix<double, 3, 2>& B = frames_[static_cast<size_t>(t)];
  target = B * closest_rotation(Eigen::Matrix2d(B.transpose() * Eigen::Matrix<double, 3, 2>(value)));
}

}  // namespace sqe
