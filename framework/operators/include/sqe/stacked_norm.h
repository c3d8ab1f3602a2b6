#pragma once
// A norm on a stacked residual [r_energy; r_extra]: the energy's own norm on the first rows and
// a diagonal weighting on extra rows (Tikhonov regularisers, penalty terms).
#include "sqe/norm.h"

namespace sqe {

/// Extra least-squares rows appended to an energy: sum_r w_r ((X u)_r - g_r)^2, scaled by
/// `scale` in the system (the reported extra energy is unscaled).
///   rows     R' x unknowns     X
///   weights  R'                w >= 0
///   target   R' x columns      g (one column per right-hand side)
struct ExtraRows {
  RowMatrix rows;
  Eigen::VectorXd weights;
  Eigen::MatrixXd target;
  double scale = 1.0;
};

class StackedNorm final : public Norm {
 public:
  /// `top` (kept by reference) measures the first top_rows rows; `bottom_weights` the rest.
  StackedNorm(const Norm& top, Index top_rows, Eigen::VectorXd bottom_weights);
  Discretization discretization() const override { return top_.discretization(); }
  Index sites() const override { return top_rows_ + bottom_.size(); }
  Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const override;
  double squared_norm(const Eigen::MatrixXd& r) const override;
  SparseMatrix normal_matrix(const RowMatrix& E) const override;
  /// The top norm's parts of the first top_rows rows (the extra rows are neither).
  double integral_part(const Eigen::MatrixXd& r) const override { return top_.integral_part(r.topRows(top_rows_)); }
  double variation_part(const Eigen::MatrixXd& r) const override { return top_.variation_part(r.topRows(top_rows_)); }
  Eigen::VectorXd site_energies(const Eigen::MatrixXd& r) const override { return top_.site_energies(r.topRows(top_rows_)); }
  /// Not available for a stacked norm (throws InvalidArgument).
  SparseMatrix matrix(int n) const override;

 private:
  const Norm& top_;
  Index top_rows_;
  Eigen::VectorXd bottom_;
};

}  // namespace sqe
