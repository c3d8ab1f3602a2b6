#pragma once
// The nonlinear energy planar ARAP approximates, as a residual Ceres can minimise exactly.
#include <Eigen/Core>

#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"

namespace sqe {

// [snippet:ceres-arap]
/// Planar ARAP with the rotation eliminated in closed form: r_t = F_t - R(F_t), F_t = G_t U_t
/// (per coordinate, as PlanarArapEnergy), R(F) the closest rotation with det +1, which in 2D is
/// [a -b; b a] / sqrt(a^2 + b^2) with a = F00 + F11, b = F10 - F01. Nonlinear: only for Ceres
/// (its linearisation at U = 0, which ResidualEnergy's operator would take, is undefined).
class PlanarArapResidual final : public ResidualEnergy<PlanarArapResidual, 2, 3, 2, EnergyForm::per_coordinate> {
 public:
  explicit PlanarArapResidual(Mesh mesh) : ResidualEnergy(std::move(mesh)), gradients_(mesh_) {}
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 2, 2>& r) const {
    using std::sqrt;
    const Eigen::Matrix<T, 2, 2> F = gradients_.fixed<2, 3>(t).cast<T>() * U;
    const T a = F(0, 0) + F(1, 1), b = F(1, 0) - F(0, 1);
    const T length = sqrt(a * a + b * b);
    Eigen::Matrix<T, 2, 2> R;
    R << a / length, -b / length, b / length, a / length;
    r = F - R;
  }

 private:
  ElementGradients gradients_;
};
// [/snippet:ceres-arap]

}  // namespace sqe
