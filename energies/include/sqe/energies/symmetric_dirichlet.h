#pragma once
// The symmetric Dirichlet energy of a UV map and SLIM's reweighted quadratic proxy of it
// (Rabinovich, Poranne, Panozzo and Sorkine-Hornung 2017, "Scalable Locally Injective Mappings").
//   E_SD(U) = sum_t A_t (||J_t||_F^2 + ||J_t^{-1}||_F^2),  J_t = B_t^T G_t U_t  (2 x 2),
// A_t the 3D area, B_t the triangle's frame, G_t its surface gradient. E_SD = 4 sum A_t exactly
// for an isometry and is infinite for a flipped or degenerate triangle.
#include <Eigen/Core>
#include <vector>

#include "sqe/energy.h"
#include "sqe/gradient_operator.h"

namespace sqe {

/// ||J||^2 + ||J^{-1}||^2 = ||J||^2 (1 + det(J)^-2) for det J > 0; +infinity for det J <= 0.
double symmetric_dirichlet_density(const Eigen::Matrix2d& J);

/// The SLIM weights of symmetric Dirichlet for singular values s > 0: w(s) = sqrt(f'(s) / (2 (s - 1)))
/// with f(s) = s^2 + s^-2, i.e. sqrt((s + 1)(s^2 + 1) / s^3) (smooth at s = 1, where it is 2:
/// w^2 (s - 1)^2 matches f's second-order term 4 (s - 1)^2).
double slim_weight(double s);

/// SLIM's proxy of symmetric Dirichlet, reweighted at a current map U^k:
///   E_k(U) = sum_t A_t ||(G_t U_t - B_t R_t) W_t||_F^2,
/// with, from the SVD J_t(U^k) = P Sigma Q^T (frame x uv), R_t = P Q^T the closest rotation
/// (2 x 2) and W_t = Q diag(w(sigma_1), w(sigma_2)) Q^T (2 x 2, symmetric, acting on (u, v)). The
/// residual is lifted to world coordinates by B_t (|.|_F unchanged) so that W_n compares the
/// residuals of neighbouring triangles in one frame. Coupled, n = 6 (rows a + 3 c: world axis a,
/// uv coordinate c), d = 2. Its kernel is the translations (one pinned vertex fixes it).
/// reweight() changes the operator's values, never its pattern: EnergyMinimizer::refactorize
/// keeps the symbolic analysis.
class SlimProxyEnergy final : public Energy {
 public:
  /// Reweights at `uv` (|V| x 2). Throws MeshError for a non-surface or degenerate triangles,
  /// InvalidArgument as reweight().
  SlimProxyEnergy(Mesh surface, const Eigen::MatrixXd& uv);

  /// Recomputes W_t and R_t at `uv` (|V| x 2; in parallel). Throws InvalidArgument for a wrong
  /// shape, or naming the first triangle that is flipped or degenerate in `uv` (det J_t <= 0).
  void reweight(const Eigen::MatrixXd& uv);

  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 6; }
  int coordinates() const override { return 2; }
  EnergyForm form() const override { return EnergyForm::coupled; }
  /// G_t (x) W_t: 6 x 6, entry (a + 3 c, 2 j + i) = G_t(a, j) W_t(i, c).
  void local_operator(Index t, LocalMatrix& op) const override;
  /// B_t R_t W_t as 6 x 1 (state ignored: the targets are those of the last reweight()).
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;

  /// J_t = B_t^T G_t U_t of triangle t for UVs U (|V| x 2): 2 x 2, rows frame axes, columns (u, v).
  Eigen::Matrix2d jacobian(Index t, const Eigen::MatrixXd& uv) const;
  /// A_t (||J_t||^2 + ||J_t^{-1}||^2) of every triangle (+inf where flipped).   |T|
  Eigen::VectorXd element_energies(const Eigen::MatrixXd& uv) const;
  /// E_SD(U): the sum of element_energies, added in element order (the same for any thread count).
  double energy(const Eigen::MatrixXd& uv) const;
  /// d/da E_SD(U + a D) at a = 0 for a direction D (|V| x 2); U must be flip-free.
  double directional_derivative(const Eigen::MatrixXd& uv, const Eigen::MatrixXd& direction) const;
  /// The weights W_t and targets R_t of the last reweight().
  const std::vector<Eigen::Matrix2d>& weights() const { return weights_; }
  const std::vector<Eigen::Matrix2d>& rotations() const { return rotations_; }

 private:
  Mesh mesh_;
  ElementGradients gradients_;                                    // G_t: 3 x 3
  std::vector<Eigen::Matrix<double, 3, 2>> frames_;                // B_t
  std::vector<Eigen::Matrix<double, 2, 3>> frame_gradients_;       // B_t^T G_t
  Eigen::VectorXd areas_;                                         // A_t
  std::vector<Eigen::Matrix2d> weights_, rotations_;              // W_t, R_t
};

}  // namespace sqe
