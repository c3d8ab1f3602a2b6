#pragma once
// Least-squares conformal maps (sec. 5.5) with the residual in world coordinates.
#include "sqe/energy.h"

namespace sqe {

/// Least-squares conformal maps (sec. 5.5): coupled, n = 3, d = 2 (u, v per vertex), residual
/// G_t u + n_t x G_t v (zero for an orientation-preserving conformal map, with n_t the outward
/// normal and G_t of eq. 12), target 0.
class LscmEnergy final : public Energy {
 public:
  explicit LscmEnergy(Mesh surface);
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 3; }
  int coordinates() const override { return 2; }
  EnergyForm form() const override { return EnergyForm::coupled; }
  void local_operator(Index t, LocalMatrix& op) const override;
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  /// Similarities of the plane are its kernel: two pins per component.
  int constrained_vertices_needed() const override { return 2; }
  /// The u-v couplings of E^T A_n E that cancel: a triangle adds A_t g_i . (n x g_j) = +-1/2 to
  /// (u_i, v_j), the sign given by the direction of edge ij in it, so the couplings of u_i with
  /// v_i and across every edge that its triangles run both ways (interior edges of an oriented
  /// surface) vanish; only boundary (or unevenly traversed) edges keep theirs. Half of the
  /// stored entries at beta = 0.
  std::shared_ptr<const CancellingCouplings> cancelling_couplings() const override;

 private:
  Mesh mesh_;
};

}  // namespace sqe
