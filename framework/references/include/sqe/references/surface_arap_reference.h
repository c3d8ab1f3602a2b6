#pragma once
// The nonlinear energies surface ARAP and ARAP parametrisation approximate, as residuals Ceres can
// minimise exactly.
#include <Eigen/Core>
#include <vector>

#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"

namespace sqe {

/// Surface ARAP with the rotation eliminated in closed form: r_t = F_t - B_t Q_t^T (per
/// coordinate, 3 x 3, as SurfaceArapEnergy), F_t = G_t U_t, B_t the rest triangle's orthonormal
/// frame (3 x 2, triangle_frame), Q_t the matrix with orthonormal columns closest to M_t = F_t^T B_t (3 x 2): the
/// polar factor Q = M (M^T M)^{-1/2}, with the 2 x 2 square root in closed form
/// sqrt(S) = (S + sqrt(det S) I) / sqrt(tr S + 2 sqrt(det S)). B_t Q_t^T is the projected
/// closest rotation P_t R_t that SurfaceArapEnergy's local step fits. Nonlinear: only for Ceres.
class SurfaceArapResidual final : public ResidualEnergy<SurfaceArapResidual, 3, 3, 3, EnergyForm::per_coordinate> {
 public:
  explicit SurfaceArapResidual(Mesh surface) : ResidualEnergy(std::move(surface)), gradients_(mesh_) {
    frames_.resize(static_cast<size_t>(mesh_.element_count()));
    for (Index t = 0; t < mesh_.element_count(); ++t) frames_[static_cast<size_t>(t)] = triangle_frame(mesh_, t);
  }
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 3>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 3, 3>& r) const {
    using std::sqrt;
    const Eigen::Matrix<T, 3, 2> B = frames_[static_cast<size_t>(t)].cast<T>();
    const Eigen::Matrix<T, 3, 3> F = gradients_.fixed<3, 3>(t).cast<T>() * U;
    const Eigen::Matrix<T, 3, 2> M = F.transpose() * B;
    const Eigen::Matrix<T, 2, 2> S = M.transpose() * M;
    const T root_det = sqrt(S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0));
    const T scale = sqrt(S(0, 0) + S(1, 1) + T(2.0) * root_det);
    Eigen::Matrix<T, 2, 2> root = S;  // sqrt(S)
    root(0, 0) += root_det;
    root(1, 1) += root_det;
    root /= scale;
    const T det = root(0, 0) * root(1, 1) - root(0, 1) * root(1, 0);
    Eigen::Matrix<T, 2, 2> inverse;
    inverse << root(1, 1) / det, -root(0, 1) / det, -root(1, 0) / det, root(0, 0) / det;
    const Eigen::Matrix<T, 3, 2> Q = M * inverse;
    r = F - B * Q.transpose();
  }

 private:
  ElementGradients gradients_;
  std::vector<Eigen::Matrix<double, 3, 2>> frames_;
};

/// ARAP parametrisation with the rotation eliminated in closed form: r_t = G_t U_t - B_t R(C_t)
/// (per coordinate, 3 x 2, as ArapParametrizationEnergy), C_t = B_t^T G_t U_t the 2 x 2 gradient
/// of the UVs in the triangle's frame, R(C) = [a -b; b a] / sqrt(a^2 + b^2), a = C00 + C11,
/// b = C10 - C01, the closest rotation. Nonlinear: only for Ceres.
class ArapParametrizationResidual final
    : public ResidualEnergy<ArapParametrizationResidual, 3, 3, 2, EnergyForm::per_coordinate> {
 public:
  explicit ArapParametrizationResidual(Mesh surface) : ResidualEnergy(std::move(surface)), gradients_(mesh_) {
    frames_.resize(static_cast<size_t>(mesh_.element_count()));
    for (Index t = 0; t < mesh_.element_count(); ++t) frames_[static_cast<size_t>(t)] = triangle_frame(mesh_, t);
  }
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 3, 2>& r) const {
    using std::sqrt;
    const Eigen::Matrix<T, 3, 2> B = frames_[static_cast<size_t>(t)].cast<T>();
    const Eigen::Matrix<T, 3, 2> F = gradients_.fixed<3, 3>(t).cast<T>() * U;
    const Eigen::Matrix<T, 2, 2> C = B.transpose() * F;
    const T a = C(0, 0) + C(1, 1), b = C(1, 0) - C(0, 1);
    const T length = sqrt(a * a + b * b);
    Eigen::Matrix<T, 2, 2> R;
    R << a / length, -b / length, b / length, a / length;
    r = F - B * R;
  }

 private:
  ElementGradients gradients_;
  std::vector<Eigen::Matrix<double, 3, 2>> frames_;
};

}  // namespace sqe
