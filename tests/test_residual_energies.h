#pragma once
// Energies written on sqe::ResidualEnergy that several tests share.
#include <Eigen/Core>

#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"

namespace sqe::test {

/// ASAP written as a residual, P vec(G_t U_t) with the projection of sec. 5.1: automatic
/// differentiation must give AsapEnergy's hand-written operator, and Ceres its solution.
class ResidualAsap final : public ResidualEnergy<ResidualAsap, 4, 3, 2> {
 public:
  explicit ResidualAsap(Mesh mesh) : ResidualEnergy(std::move(mesh)), gradients_(mesh_) {
    projection_ << 1, 0, 0, -1, 0, 1, 1, 0, 0, 1, 1, 0, -1, 0, 0, 1;
    projection_ *= 0.5;
  }
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 4, 1>& r) const {
    const Eigen::Matrix<T, 2, 2> F = gradients_.fixed<2, 3>(t).cast<T>() * U;
    r = projection_.cast<T>() * Eigen::Map<const Eigen::Matrix<T, 4, 1>>(F.data());
  }

 private:
  ElementGradients gradients_;
  Eigen::Matrix4d projection_;
};

}  // namespace sqe::test
