#pragma once
// The smoothing norm of piecewise-linear energies (sec. 4.2):
//   W_n = (1 - beta) M_n + beta G_n^T A_mn G_n,
// for energies whose n components live at the vertices (E: n|V| x unknowns).
#include "sqe/beta_normalization.h"
#include "sqe/norm.h"

namespace sqe {

struct PiecewiseLinearSmoothingNormOptions {
  /// beta in [0, 1); 0 gives the unregularised integration M_n.
  double beta = 0.0;
  /// M_n integrates with areas (length^2) while G_n^T A_mn G_n is dimensionless (gradients are
  /// 1/length, A is length^2), so a given beta weighs the gradient term more on a smaller copy of
  /// a mesh. When true, A_mn is multiplied by h^2, h the rest mesh's mean edge length: both terms
  /// then scale as length^2 and W_n equals, up to a constant factor that changes no minimiser,
  /// the W_n of the mesh scaled to unit mean edge length (as SmoothingNormOptions::scale_invariant
  /// does with B times h for piecewise-constant energies). Tets: M is length^3, G^T A G length^1,
  /// the same h^2 applies.
  bool scale_invariant = false;  // alias of normalization = scale
  /// paper (as is), scale (A_mn times h^2, as scale_invariant) or gradient (A_mn times L^2 =
  /// (total measure)^(2/d), see squared_shape_length: G^T A G already is the gradient energy, so
  /// this only makes beta free of the mesh's units and of its resolution).
  BetaNormalization normalization = BetaNormalization::paper;
};

class PiecewiseLinearSmoothingNorm final : public Norm {
 public:
  /// Throws InvalidArgument when beta is not in [0, 1).
  PiecewiseLinearSmoothingNorm(const Mesh& mesh, double beta);
  /// Throws InvalidArgument when options.beta is not in [0, 1).
  PiecewiseLinearSmoothingNorm(const Mesh& mesh, const PiecewiseLinearSmoothingNormOptions& options);

  double beta() const { return beta_; }
  /// A_m: measure of element t (times h^2 when scale invariant) for each of its m rows.   m|T|
  const Eigen::VectorXd& gradient_weights() const { return gradient_weights_; }
  /// M: FEM mass matrix.                                |V| x |V|
  const SparseMatrix& mass() const { return mass_; }
  /// G: world-space gradient operator.                  m|T| x |V|
  const RowMatrix& gradient() const { return gradient_; }

  Discretization discretization() const override { return Discretization::piecewise_linear; }
  Index sites() const override { return mass_.rows(); }
  Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const override;
  double squared_norm(const Eigen::MatrixXd& r) const override;
  SparseMatrix normal_matrix(const RowMatrix& E) const override;
  /// W_n, rows and columns n*i + a.                     n|V| x n|V|
  SparseMatrix matrix(int n) const override;

  /// ||r||^2_{M_n}.
  double integral_part(const Eigen::MatrixXd& r) const override;
  /// ||G_n r||^2_{A_mn}.
  double variation_part(const Eigen::MatrixXd& r) const override;
  /// r_i . (M_n r)_i for every vertex: sums to ||r||^2_{M_n}.   |V|
  Eigen::VectorXd site_energies(const Eigen::MatrixXd& r) const override;

 private:
  double beta_;
  SparseMatrix mass_;
  RowMatrix gradient_;
  Eigen::VectorXd gradient_weights_;  // A_m: area of element t for each of its m rows
};

}  // namespace sqe
