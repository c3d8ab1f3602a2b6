#pragma once
// The scalar, index and sparse-matrix types every part of sqe shares.
#include <Eigen/Core>
#include <Eigen/Sparse>

namespace sqe {

/// Vertex, element and unknown indices (meshes up to 2^31 - 1 entries).
using Index = int;
/// Row-major sparse matrix: the assembled operator E (each element owns a block of rows).
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
/// Column-major sparse matrix: normal matrices E^T W_n E and the norms' own matrices.
using SparseMatrix = Eigen::SparseMatrix<double>;

}  // namespace sqe
