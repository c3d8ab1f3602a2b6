#pragma once
// Row products of a CSR matrix and the weighted squared residual of one row block, shared by
// the sparse kernels (sparse_products.cpp) and the local step that evaluates the energy with
// its targets (assemble_target_and_residual_norms): the same terms in the same order, so the
// same bits wherever they are computed.
#include <Eigen/Core>

#include "sqe/types.h"

namespace sqe::detail {

/// Columns of U whose products one pass over a row computes together.
constexpr Index kFusedColumns = 4;

/// (X U)(i, c): row i's products summed in storage order (Eigen's serial order).
inline double row_product(const RowMatrix& X, const Eigen::MatrixXd& U, Index i, Index c) {
  double sum = 0.0;
  for (int q = X.outerIndexPtr()[i]; q < X.outerIndexPtr()[i + 1]; ++q) sum += X.valuePtr()[q] * U(X.innerIndexPtr()[q], c);
  return sum;
}

/// row_products for exactly `Columns` columns: the sums in registers, not in memory.
template <int Columns>
void row_products_of(const RowMatrix& X, const Eigen::MatrixXd& U, Index i, double* sum) {
  double s[Columns] = {};
  const Index stride = U.rows();
  for (int q = X.outerIndexPtr()[i]; q < X.outerIndexPtr()[i + 1]; ++q) {
    const double x = X.valuePtr()[q];
    const double* u = U.data() + X.innerIndexPtr()[q];
    for (int c = 0; c < Columns; ++c) s[c] += x * u[c * stride];
  }
  for (int c = 0; c < Columns; ++c) sum[c] = s[c];
}

/// row_product(X, U, i, c) into sum[c] for every column c of U (at most kFusedColumns) in one
/// pass over row i: the row is read once, each sum still in storage order (the same bits).
inline void row_products(const RowMatrix& X, const Eigen::MatrixXd& U, Index i, double* sum) {
  switch (U.cols()) {
    case 0: return;
    case 1: return row_products_of<1>(X, U, i, sum);
    case 2: return row_products_of<2>(X, U, i, sum);
    case 3: return row_products_of<3>(X, U, i, sum);
    case 4: return row_products_of<4>(X, U, i, sum);
    default:  // (callers pass at most kFusedColumns; any more are still right, one pass each)
      for (Index c = 0; c < U.cols(); ++c) sum[c] = row_product(X, U, i, c);
  }
}

/// Residual values one block may buffer (n rows x columns).
constexpr int kMaxBuffered = 64;

/// weighted_block_residual for exactly `Columns` columns (n * Columns <= kMaxBuffered).
template <int Columns, class Target>
double weighted_block_residual_of(const RowMatrix& X, const Eigen::MatrixXd& U, Index b, int n, double w,
                                  const Target& target) {
  double r[kMaxBuffered], product[Columns];
  for (int a = 0; a < n; ++a) {
    row_products_of<Columns>(X, U, n * b + a, product);
    for (int c = 0; c < Columns; ++c) r[c * n + a] = product[c] - target(a, c);
  }
  double sum = 0.0;
  for (int k = 0; k < n * Columns; ++k) sum += r[k] * r[k];
  return w * sum;
}

/// w |(X U - C)_b|^2 of row block b (rows n b .. n b + n - 1), the squares column by column;
/// target(a, c) is C(n b + a, c).
template <class Target>
double weighted_block_residual(const RowMatrix& X, const Eigen::MatrixXd& U, Index b, int n, double w,
                               const Target& target) {
  // Small blocks: every row's products for all columns in one pass over the row (kept in `r`),
  // then the squares in the order of the general loop below.
  if (n * U.cols() <= kMaxBuffered) switch (U.cols()) {
      case 1: return weighted_block_residual_of<1>(X, U, b, n, w, target);
      case 2: return weighted_block_residual_of<2>(X, U, b, n, w, target);
      case 3: return weighted_block_residual_of<3>(X, U, b, n, w, target);
      case 4: return weighted_block_residual_of<4>(X, U, b, n, w, target);
      default: break;
    }
  double sum = 0.0;
  for (Index c = 0; c < U.cols(); ++c)
    for (int a = 0; a < n; ++a) {
      const double r = row_product(X, U, n * b + a, c) - target(a, c);
      sum += r * r;
    }
  return w * sum;
}

}  // namespace sqe::detail
