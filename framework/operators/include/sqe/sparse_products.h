#pragma once
// Sparse kernels behind E^T W_n E, in parallel (oneTBB) and bit-identical for any thread count:
// every output row or column is computed by one task in a fixed order.
#include <Eigen/Core>
#include <vector>

#include "sqe/assembly.h"
#include "sqe/topology.h"

namespace sqe {

/// One term X^T diag(w) X of a weighted Gram matrix: X is r x c (CSR), w has r entries.
struct GramTerm {
  const RowMatrix& rows;
  const Eigen::VectorXd& weights;
};

/// sum over terms of X^T diag(w) X: c x c, symmetric, both triangles stored, sorted columns.
/// Columns are summed term by term, row by row in increasing order.
SparseMatrix weighted_gram(const std::vector<GramTerm>& terms);

/// D_n X without forming D_n: row n*e + a is row n*l(e) + a minus row n*r(e) + a of X
/// (X: n|T| x c, result n|Ei| x c, CSR with sorted columns).
RowMatrix facet_differences(const InteriorFacets& facets, const RowMatrix& X, int n);

/// M ⊗ I_n: entry (i, j) of M becomes the n x n block at rows n*i .. and columns n*j .. .
SparseMatrix kron_identity(const SparseMatrix& m, int n);

/// X U - C (the residual E u - c): X is r x c (CSR), U c x m, C r x m. Every row by one task,
/// its products summed in storage order (as Eigen's serial product does).      r x m
Eigen::MatrixXd product_minus(const RowMatrix& X, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C);

/// w_i |(X U - C)_i|^2 for every row block i (rows n i .. n i + n - 1), without forming X U - C:
/// each block's squares column by column, every product summed in storage order, so the terms
/// are those of the same weights applied to product_minus(X, U, C), bit for bit. Blocks in
/// parallel. X: (n |w|) x c (CSR), U: c x m, C: (n |w|) x m.                            |w|
Eigen::VectorXd weighted_residual_block_norms(const RowMatrix& X, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C,
                                              const Eigen::VectorXd& w, int n);

/// The sum of `terms` in index order (not Eigen's vectorised sum): the energies' reduction, the
/// same bits for any thread count.
double ordered_sum(const Eigen::VectorXd& terms);

/// X U: X is r x c (CSR), U c x m. Every row by one task, in storage order.        r x m
Eigen::MatrixXd times(const RowMatrix& X, const Eigen::MatrixXd& U);

/// X^T Y (the right-hand side E^T (N c)): X is r x c (CSR), Y r x m. One task per column of Y,
/// each scattering the rows of X in increasing order: Eigen's serial product, bit for bit.   c x m
Eigen::MatrixXd transpose_times(const RowMatrix& X, const Eigen::MatrixXd& Y);

/// Rows of `top` followed by the rows of `bottom` (same column count).
RowMatrix stack_rows(const RowMatrix& top, const RowMatrix& bottom);

}  // namespace sqe
