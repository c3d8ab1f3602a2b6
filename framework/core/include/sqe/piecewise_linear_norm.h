#pragma once
// The smoothing norm of piecewise-linear energies (sec. 4.2):
//   W_n = (1 - beta) M_n + beta G_n^T A_mn G_n,
// for energies whose n components live at the vertices (E: n|V| x unknowns).
#include "sqe/norm.h"

namespace sqe {

class PiecewiseLinearSmoothingNorm final : public Norm {
 public:
  /// Throws InvalidArgument when beta is not in [0, 1).
  PiecewiseLinearSmoothingNorm(const Mesh& mesh, double beta);

  double beta() const { return beta_; }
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
