#pragma once
// Energies on triangulated surfaces in 3D (sec. 5.3, 5.5): ARAP surface deformation, LSCM and
// ARAP parametrisation. All measure residuals in world coordinates (the surface gradient of
// eq. 17), the common coordinate system W_n needs.
#include <Eigen/Core>

#include "sqe/energies/gradient_field.h"
#include "sqe/energy.h"

namespace sqe {

/// Unit normal of triangle t (right-hand rule of its vertex order).
Eigen::Vector3d triangle_normal(const Mesh& mesh, Index t);

/// Orthonormal frame B_t (3 x 2) of triangle t's plane: first column along edge (i, j), second
/// n_t x first, so that (B_t, n_t) is right-handed.
Eigen::Matrix<double, 3, 2> triangle_frame(const Mesh& mesh, Index t);

/// The closest rotation to a surface deformation gradient F (3 x 3, rows = axes, singular along
/// the rest normal) as the paper describes: in the SVD F = S Sigma T^T the columns of the
/// vanishing singular value are replaced by the rest normal (S) and the deformed normal (T),
/// det(S T^T) = +1.
Eigen::Matrix3d closest_surface_rotation(const Eigen::Matrix3d& F, const Eigen::Vector3d& rest_normal,
                                         const Eigen::Vector3d& deformed_normal);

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
};

/// Least-squares conformal maps (sec. 5.5): coupled, n = 3, d = 2 (u, v per vertex), residual
/// G_t u + n_t x G_t v (zero for an orientation-preserving conformal map; NOTES.md), target 0.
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

 private:
  Mesh mesh_;
};

/// ARAP parametrisation (Liu et al. 2008, sec. 5.5): per-coordinate, d = 2 (u, v), operator the
/// surface gradient G_t (3 x 3), target B_t R_t with R_t the closest 2D rotation to the
/// deformation gradient B_t^T G_t U_t in the triangle's own frame (eq. 18). Lifting the 2D
/// residual by B_t to world coordinates leaves E_P unchanged and gives W_n common coordinates.
class ArapParametrizationEnergy final : public GradientFieldEnergy {
 public:
  explicit ArapParametrizationEnergy(Mesh surface);
  /// state: current UVs (|V| x 2); empty means the identity rotation in every frame.
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;
};

/// The 2D deformation gradient of UVs (|V| x 2) on surface triangle t in its frame: 2 x 2.
Eigen::Matrix2d uv_deformation_gradient(const Mesh& surface, Index t, const Eigen::MatrixXd& uv);

}  // namespace sqe
