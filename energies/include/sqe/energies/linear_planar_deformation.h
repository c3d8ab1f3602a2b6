#pragma once
// Linear planar deformation energies of sec. 5.1: sum_t A_t ||F_t - T(F_t)||^2_F with a prototype
// T linear in F_t, i.e. local energies P vec(F_t) - c_t (n = 4, coupled, d = 2).
#include <Eigen/Core>

#include "sqe/local_energy.h"

namespace sqe {

/// Base of ASAP and LARAP: local operator P H_t (4 x 6), constant target c_t (4 x 1), written on
/// the typed helper (shapes checked at compile time).
class LinearPlanarDeformationEnergy : public LocalEnergy<LinearPlanarDeformationEnergy, 4, 3, 2> {
 public:
  /// Throws MeshError when the mesh is not a planar triangle mesh (2 coordinates; see to_planar).
  LinearPlanarDeformationEnergy(Mesh planar_mesh, const Eigen::Matrix4d& projection, const Eigen::Vector4d& target);
  /// P H_t with H_t the 4 x 6 map from the element's unknowns to vec(F_t).
  Operator element_operator(Index t) const;
  Target element_target(Index, const Eigen::MatrixXd&) const { return target_; }

 private:
  Eigen::Matrix4d projection_;
  Eigen::Vector4d target_;
};

/// As-similar-as-possible (ASAP, sec. 5.1): F_t - S*_t with the closest similarity S*_t;
/// P = 1/2 [1 0 0 -1; 0 1 1 0; 0 1 1 0; -1 0 0 1], c_t = 0. Zero exactly on similarity transforms.
class AsapEnergy final : public LinearPlanarDeformationEnergy {
 public:
  explicit AsapEnergy(Mesh planar_mesh);
  /// A similarity has 4 degrees of freedom: two vertices per component.
  int constrained_vertices_needed() const override { return 2; }
  /// The u-v couplings that cancel, at every beta: a triangle adds -A_t (g_i x g_j) / 2 = +-1/4 to
  /// (u_i, v_j), the sign given by the direction of edge ij in it times the sign of its area,
  /// so only boundary edges keep theirs; and across an interior edge the jumps of grad u and
  /// grad v are both normal to it, so the variation term adds no u-v coupling at all. Half of
  /// the stored entries of E^T W_n E, and a factorisation with markedly fewer flops
  /// (docs/benchmarks.md for what the orderings cost).
  std::shared_ptr<const CancellingCouplings> cancelling_couplings() const override;
};

/// Linearised as-rigid-as-possible (LARAP, sec. 5.1): F_t - R†_t with the linearised rotation;
/// P = 1/2 [2 0 0 0; 0 1 1 0; 0 1 1 0; 0 0 0 2], c_t = (1, 0, 0, 1). Zero on the identity.
class LarapEnergy final : public LinearPlanarDeformationEnergy {
 public:
  explicit LarapEnergy(Mesh planar_mesh);
  /// Translations and the infinitesimal rotation are its kernel: two vertices per component.
  int constrained_vertices_needed() const override { return 2; }
};

}  // namespace sqe
