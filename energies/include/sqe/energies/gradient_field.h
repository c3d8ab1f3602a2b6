#pragma once
// Poisson-type energies (eq. 15-16): fit per-coordinate functions to target gradients,
//   E(U) = sum_t A_t ||G_t U_t - C_t||^2_F,
// with the world-space gradient operator G (n = m components: 2 planar, 3 surfaces / tets).
#include <Eigen/Core>

#include "sqe/energy.h"
#include "sqe/gradient_operator.h"

namespace sqe {

/// Base of energies whose operator is the gradient and whose target is a gradient per element
/// (Poisson, the global step of ARAP). Per-coordinate form: U is |V| x d.
class GradientFieldEnergy : public Energy {
 public:
  /// Throws MeshError when elements are degenerate (G_t must exist).
  GradientFieldEnergy(Mesh mesh, int coordinates);

  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return mesh_.dimension(); }
  int coordinates() const override { return coordinates_; }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  /// G_t: m x k (eq. 12).
  void local_operator(Index t, LocalMatrix& op) const override;
  /// G_t of every element, computed once with the energy (local steps read it).
  const ElementGradients& gradients() const { return gradients_; }

 protected:
  Mesh mesh_;
  int coordinates_;
  ElementGradients gradients_;
};

/// Fits d functions to prescribed per-element gradients.
class PoissonEnergy final : public GradientFieldEnergy {
 public:
  /// target_gradients: m|T| x d, rows m*t + a = derivative along axis a on element t, one
  /// column per function. Throws InvalidArgument for a wrong shape or non-finite entries.
  PoissonEnergy(Mesh mesh, Eigen::MatrixXd target_gradients);
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;

 private:
  Eigen::MatrixXd targets_;
};

}  // namespace sqe
