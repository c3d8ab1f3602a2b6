#include "sqe/piecewise_linear_norm.h"

#include "sqe/gradient_operator.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"

namespace sqe {
namespace {

/// Rows of r as a |sites| x (n * columns) matrix: component a of site i, column c -> (i, a + n c).
Eigen::MatrixXd by_site(const Eigen::MatrixXd& r, int n) {
  Eigen::MatrixXd out(r.rows() / n, n * r.cols());
  for (Index i = 0; i < out.rows(); ++i)
    for (Index c = 0; c < r.cols(); ++c)
      for (int a = 0; a < n; ++a) out(i, a + n * c) = r(n * i + a, c);
  return out;
}

Eigen::MatrixXd from_site(const Eigen::MatrixXd& s, int n, Index columns) {
  Eigen::MatrixXd out(s.rows() * n, columns);
  for (Index i = 0; i < s.rows(); ++i)
    for (Index c = 0; c < columns; ++c)
      for (int a = 0; a < n; ++a) out(n * i + a, c) = s(i, a + n * c);
  return out;
}

}  // namespace

PiecewiseLinearSmoothingNorm::PiecewiseLinearSmoothingNorm(const Mesh& mesh, double beta)
    : PiecewiseLinearSmoothingNorm(mesh, PiecewiseLinearSmoothingNormOptions{beta, false}) {}

PiecewiseLinearSmoothingNorm::PiecewiseLinearSmoothingNorm(const Mesh& mesh,
                                                           const PiecewiseLinearSmoothingNormOptions& options)
    : Norm(sqe::mesh_fingerprint(mesh)), beta_(options.beta) {
  check_beta(options.beta);
  mass_ = mass_matrix(mesh);
  gradient_ = gradient_operator(mesh);
  Eigen::VectorXd measure = element_measures(mesh);
  const BetaNormalization normalization = effective_normalization(options.scale_invariant, options.normalization);
  if (normalization == BetaNormalization::scale) {
    const double h = mean_edge_length(mesh);
    measure *= h * h;
  } else if (normalization == BetaNormalization::gradient) {
    measure *= squared_shape_length(mesh);
  }
  const int m = mesh.dimension();
  gradient_weights_.resize(static_cast<Index>(m) * mesh.element_count());
  for (Index t = 0; t < mesh.element_count(); ++t) gradient_weights_.segment(m * t, m).setConstant(measure(t));
}

double PiecewiseLinearSmoothingNorm::integral_part(const Eigen::MatrixXd& r) const {
  const Eigen::MatrixXd s = by_site(r, components_of(r.rows()));
  return (s.transpose() * (mass_ * s)).trace();
}

double PiecewiseLinearSmoothingNorm::variation_part(const Eigen::MatrixXd& r) const {
  const Eigen::MatrixXd g = gradient_ * by_site(r, components_of(r.rows()));
  return (g.transpose() * gradient_weights_.asDiagonal() * g).trace();
}

Eigen::VectorXd PiecewiseLinearSmoothingNorm::site_energies(const Eigen::MatrixXd& r) const {
  const Eigen::MatrixXd s = by_site(r, components_of(r.rows()));
  return s.cwiseProduct(mass_ * s).rowwise().sum();
}

double PiecewiseLinearSmoothingNorm::squared_norm(const Eigen::MatrixXd& r) const {
  return (1.0 - beta_) * integral_part(r) + beta_ * variation_part(r);
}

Eigen::MatrixXd PiecewiseLinearSmoothingNorm::apply(const Eigen::MatrixXd& r) const {
  const int n = components_of(r.rows());
  const Eigen::MatrixXd s = by_site(r, n);
  const Eigen::MatrixXd w = (1.0 - beta_) * (mass_ * s) +
                            beta_ * (gradient_.transpose() * (gradient_weights_.asDiagonal() * (gradient_ * s)));
  return from_site(w, n, r.cols());
}

SparseMatrix PiecewiseLinearSmoothingNorm::matrix(int n) const {
  const RowMatrix weighted = gradient_weights_.asDiagonal() * gradient_;
  const SparseMatrix stiffness = SparseMatrix(gradient_.transpose() * weighted);
  return (1.0 - beta_) * kron_identity(mass_, n) + beta_ * kron_identity(stiffness, n);
}

SparseMatrix PiecewiseLinearSmoothingNorm::normal_matrix(const RowMatrix& E) const {
  const SparseMatrix W = matrix(components_of(E.rows()));
  return SparseMatrix(E.transpose() * (W * E));
}

}  // namespace sqe
