#include "sqe/energies/arap_parametrization.h"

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
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = uv.row(surface.elements(t, j));
  Eigen::Matrix<double, 3, 4> gradient;
  element_gradient_into(surface, t, gradient);
  return triangle_frame(surface, t).transpose() * gradient.leftCols<3>() * U;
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

}  // namespace sqe
