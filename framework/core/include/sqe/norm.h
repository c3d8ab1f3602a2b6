#pragma once
// The integration norm ||r||^2_N = Tr(r^T N r) of energy residuals r = E u - c, the part of the
// energy that regularisation swaps (A_n -> W_n). One interface for the piecewise-constant
// (sec. 4.1) and piecewise-linear (sec. 4.2) variants.
#include <Eigen/Sparse>

#include "sqe/assembly.h"

namespace sqe {

class Norm {
 public:
  virtual ~Norm() = default;

  /// Number of residual rows per energy component: |T| (piecewise constant) or |V| (piecewise linear).
  virtual Index sites() const = 0;

  /// N r for a residual of n*sites() rows and any number of columns.
  virtual Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const = 0;

  /// Tr(r^T N r).
  virtual double squared_norm(const Eigen::MatrixXd& r) const = 0;

  /// E^T N E for E of n*sites() rows: N x N symmetric, both triangles stored.
  virtual SparseMatrix normal_matrix(const RowMatrix& E) const = 0;

  /// The matrix N_n = N ⊗ I_n itself: n sites() x n sites().
  virtual SparseMatrix matrix(int n) const = 0;

  /// n from the row count of a residual; throws InvalidArgument when it is not a multiple of sites().
  int components_of(Index rows) const;
};

}  // namespace sqe
