#pragma once
// Volumetric ARAP and ASAP deformation of tetrahedral meshes (sec. 4.1 "Volumetric Domains" with
// the local/global iteration of sec. 5.2): per tet the 3 x 3 deformation gradient F_t = G_t U_t,
// the local step fits a rotation (ARAP) or a similarity (ASAP) to it, the global step is the
// Poisson system with those targets in the W_n norm, factorised once.
#include <Eigen/Core>

#include "sqe/energies/gradient_field.h"
#include "sqe/energies/rotation_fit.h"

namespace sqe {

/// s R, the similarity closest to F in the Frobenius norm (s >= 0, det R = +1).
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// Minimises |F - s R|^2_F over s >= 0 and rotations R. For every s > 0 the best R is
/// the closest rotation to F (closest_rotations_3d, the volume energies' fit) (|F - s R|^2 = |F|^2 - 2 s tr(R^T F) + 3 s^2, and R maximises tr(R^T F)
/// independently of s); then s = tr(R^T F) / 3 = (sigma_1 + sigma_2 + d sigma_3) / 3 with
/// d = sign det(S T^T) — trace(Sigma) / 3 for a non-inverted F, and never negative because
/// sigma_3 <= sigma_1 (clamped at 0 against round-off).
Similarity closest_similarity(const Eigen::Matrix3d& F);

/// Volumetric ARAP's global step as an Energy: per-coordinate, n = 3 components (the rows of G_t,
/// 3 x 4), d = 3 coordinates, target the closest rotation to F_t = G_t U_t of the current state
/// (|V| x 3); an empty state means the rest pose (target identity). The global step's kernel is
/// the translations, so constrained_vertices_needed() is 1, as for planar and surface ARAP (a
/// rotation about too few handles is fixed by the local step, not by the linear system).
/// The rotations come from closest_rotations_3d; assemble_target fits them in batches of tets
/// (target_cache, in parallel) and the targets read them: the bits of local_target.
class VolumeArapEnergy final : public GradientFieldEnergy {
 public:
  /// Throws MeshError unless the mesh is tetrahedral (3 coordinates).
  explicit VolumeArapEnergy(Mesh tets);
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  /// Every tet's rotation for `state`, fitted in batches.
  std::unique_ptr<const TargetCache> target_cache(const Eigen::MatrixXd& state) const override;
  void cached_local_target(Index t, const Eigen::MatrixXd& state, const TargetCache& cache,
                           LocalMatrix& target) const override;
  bool has_target_projection() const override { return true; }
  /// The closest rotation to `value` (3 x 3).
  void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                      LocalMatrix& target) const override;
};

/// Volumetric ASAP: the same operator, target s_t R_t = closest_similarity(F_t) (the similarities
/// of 3D are not a linear space, so unlike planar ASAP this is a local/global iteration too).
/// constrained_vertices_needed() is 2, as for planar ASAP: the scale of every target is free, so
/// one handle (or coincident ones) would let the iteration shrink the mesh toward a point.
/// Its rotations are fitted in batches as VolumeArapEnergy's.
class VolumeAsapEnergy final : public GradientFieldEnergy {
 public:
  /// Throws MeshError unless the mesh is tetrahedral (3 coordinates).
  explicit VolumeAsapEnergy(Mesh tets);
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
  /// Every tet's similarity for `state`, the rotations fitted in batches.
  std::unique_ptr<const TargetCache> target_cache(const Eigen::MatrixXd& state) const override;
  void cached_local_target(Index t, const Eigen::MatrixXd& state, const TargetCache& cache,
                           LocalMatrix& target) const override;
  bool has_target_projection() const override { return true; }
  /// s R, the closest similarity with s >= 0 to `value` (3 x 3).
  void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                      LocalMatrix& target) const override;
  int constrained_vertices_needed() const override { return 2; }
};

/// F_t = G_t U_t of tet t for positions U (|V| x 3): 3 x 3, rows = axes (the transposed
/// Jacobian), G_t read from `gradients` (computed once per mesh).
Eigen::Matrix3d tet_deformation_gradient(const Mesh& tets, const ElementGradients& gradients, Index t,
                                         const Eigen::MatrixXd& positions);

}  // namespace sqe
