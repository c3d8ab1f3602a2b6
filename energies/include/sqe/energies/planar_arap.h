#pragma once
// Nonlinear as-rigid-as-possible planar deformation (sec. 5.2): the local step fits the closest
// rotation R_t (det = +1) to each deformation gradient F_t = G_t U_t; the global step is the
// Poisson system with targets R_t, in the W_n norm, factorised once.
#include <Eigen/Core>

#include "sqe/energies/gradient_field.h"
#include "sqe/energies/rotation_fit.h"

namespace sqe {

/// ARAP's global step as an Energy: operator G_t (n = 2, per-coordinate, d = 2), target the
/// closest rotation to F_t of the current state (|V| x 2); an empty state means the rest pose
/// (target identity). Evaluated in parallel by assemble_target: that is the local step.
class PlanarArapEnergy final : public GradientFieldEnergy {
 public:
  /// Throws MeshError when the mesh is not planar.
  explicit PlanarArapEnergy(Mesh planar_mesh);
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  bool has_target_projection() const override { return true; }
  /// The closest rotation to `value` (2 x 2).
  void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                      LocalMatrix& target) const override;
};

}  // namespace sqe
