#pragma once
// ARAP surface deformation (sec. 5.3) in world coordinates (the surface gradient of eq. 17).
#include "sqe/energies/gradient_field.h"

namespace sqe {

/// ARAP surface deformation (sec. 5.3): per-coordinate, n = 3, d = 3, operator G_t of eq. 17,
/// target P_t R_t with P_t = I - n_t n_t^T. G_t U_t has no component along n_t, so the normal
/// row of R_t is a constant residual; left in, W_n would see it across curved edges for beta > 0
/// and a rigid motion would no longer have zero energy. Dropping it changes no minimiser for
/// beta = 0.
class SurfaceArapEnergy final : public GradientFieldEnergy {
 public:
  /// Throws MeshError unless the mesh is a triangle mesh with 3 coordinates.
  explicit SurfaceArapEnergy(Mesh surface);
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  bool has_target_projection() const override { return true; }
  /// P_t R with R the rotation that maximises <P_t R, value> (3 x 3): the closest point of {P_t R}.
  void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                      LocalMatrix& target) const override;
};

}  // namespace sqe
