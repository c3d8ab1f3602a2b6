#pragma once
// ARAP parametrisation (Liu et al. 2008, sec. 5.5) with residuals lifted to world coordinates.
#include <Eigen/Core>
#include <vector>

#include "sqe/energies/gradient_field.h"

namespace sqe {

/// ARAP parametrisation (Liu et al. 2008, sec. 5.5): per-coordinate, d = 2 (u, v), operator the
/// surface gradient G_t (3 x 3), target B_t R_t with R_t the closest 2D rotation to the
/// deformation gradient B_t^T G_t U_t in the triangle's own frame (eq. 18). Lifting the 2D
/// residual by B_t to world coordinates leaves E_P unchanged and gives W_n common coordinates.
class ArapParametrizationEnergy final : public GradientFieldEnergy {
 public:
  explicit ArapParametrizationEnergy(Mesh surface);
  /// state: current UVs (|V| x 2); empty means the identity rotation in every frame.
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  bool has_target_projection() const override { return true; }
  /// B_t R with R the closest rotation to B_t^T value (value 3 x 2): the closest point of {B_t R}.
  void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                      LocalMatrix& target) const override;

 private:
  std::vector<Eigen::Matrix<double, 3, 2>> frames_;           // B_t (triangle_frame)
  std::vector<Eigen::Matrix<double, 2, 3>> frame_gradients_;  // B_t^T G_t: the local step's operator
};

/// The 2D deformation gradient of UVs (|V| x 2) on surface triangle t in its frame: 2 x 2.
Eigen::Matrix2d uv_deformation_gradient(const Mesh& surface, Index t, const Eigen::MatrixXd& uv);

}  // namespace sqe
