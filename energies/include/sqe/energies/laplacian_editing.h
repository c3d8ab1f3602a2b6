#pragma once
// Laplacian (differential-coordinate) editing of planar and surface meshes as a piecewise-linear
// energy (sec. 4.2): one residual per vertex, integrated by the FEM mass matrix M_n and
// regularised by W_n = (1-beta) M_n + beta G_n^T A_mn G_n (PiecewiseLinearSmoothingNorm).
#include <vector>

#include "sqe/energy.h"

namespace sqe {

/// Laplacian editing (Sorkine et al. 2004, Botsch and Sorkine 2008) with the cotangent Laplacian.
///
///   r_i = (Delta u)_i - delta_i,   Delta = M_l^-1 L,   delta = Delta x (rest positions x),
///
/// per-coordinate (n = 1 component per vertex, d = 2 or 3 columns). L is the cotangent matrix,
/// (L u)_i = sum_j w_ij (u_j - u_i) with w_ij = (cot alpha_ij + cot beta_ij) / 2 over the
/// triangles at edge ij (one cotangent at a boundary edge); M_l the lumped (barycentric) mass,
/// a third of the areas of the triangles at vertex i.
///
/// Normalisation: L u alone is an *integrated* quantity (its row i is the integral of the
/// Laplacian over vertex i's barycentric cell, length^0 for coordinates), while sec. 4.2
/// integrates residuals that are *pointwise* nodal values with M_n. Dividing by the cell area
/// gives the pointwise Laplacian Delta x_i, the mean-curvature normal -2 H n_i of a surface
/// (zero at interior vertices of a planar mesh): then ||r||^2_{M_n} approximates
/// int |Delta u - Delta x|^2 dA and G_n r is the gradient of that nodal field, so beta > 0 asks
/// the Laplacian's error to vary smoothly. For beta = 0 the minimiser solves the classic normal
/// equations L^T M_l^-1 M M_l^-1 L u = L^T M_l^-1 M M_l^-1 L x with handles eliminated (M the
/// consistent FEM mass matrix).
///
/// Kernel: translations (1 constrained vertex per component). delta is fixed in world
/// coordinates (not rotated with the handles): the classic linear method, whose details
/// shear under large rotations of the handles.
///
/// Stencil: the vertex and its 1-ring, sorted, so at most kMaxLocalColumns - 1 = 15 neighbours.
class LaplacianEditingEnergy final : public Energy {
 public:
  /// Throws MeshError unless the mesh has triangles with 2 or 3 coordinates, every vertex lies
  /// in a triangle with nonzero area and has at most 15 neighbours (the message names the first
  /// offending vertex or triangle).
  explicit LaplacianEditingEnergy(Mesh mesh);

  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 1; }
  int coordinates() const override { return mesh_.dimension(); }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  Discretization discretization() const override { return Discretization::piecewise_linear; }
  /// Vertex i, then its neighbours in increasing order.
  void stencil(Index i, Stencil& vertices) const override;
  /// Row i of M_l^-1 L on the stencil: 1 x (1 + neighbours).
  void local_operator(Index i, LocalMatrix& op) const override;
  /// delta_i = (M_l^-1 L x)_i: 1 x d, from the rest mesh.
  void local_target(Index i, const Eigen::MatrixXd& state, LocalMatrix& target) const override;

  /// Lumped (barycentric) vertex areas M_l.   |V|
  const Eigen::VectorXd& lumped_mass() const { return lumped_mass_; }
  /// delta = M_l^-1 L x of the rest mesh.     |V| x d
  const Eigen::MatrixXd& differential_coordinates() const { return delta_; }

 private:
  Mesh mesh_;
  std::vector<std::vector<Index>> neighbours_;       // sorted 1-ring of every vertex
  std::vector<std::vector<double>> weights_;         // w_ij in the order of neighbours_
  Eigen::VectorXd lumped_mass_;
  Eigen::MatrixXd delta_;
};

}  // namespace sqe
