#pragma once
// Gradients of piecewise-linear functions on simplices, in world coordinates (a common coordinate
// system for all elements, which W_n needs: sec. 4.1).
#include <Eigen/Core>
#include <vector>

#include "sqe/assembly.h"
#include "sqe/mesh.h"

namespace sqe {

/// G_t of element t: m x k, row a = derivative along world axis a, column j = vertex j of the
/// element (eq. 12 for planar triangles, m = 2; surface triangles and tets: m = 3). For a
/// function with values U_t (k x d) at the element's vertices, G_t U_t is the m x d gradient,
/// the transpose of the Jacobian (the convention of eq. 12: rows are derivatives, columns the
/// function's components).
Eigen::MatrixXd element_gradient(const Mesh& mesh, Index t);

/// element_gradient(mesh, t) written to the top-left m x k block of `g` (the rest untouched),
/// with fixed-size math and no heap allocation: for loops over every element. Triangles (planar
/// or surface) and tets.
void element_gradient_into(const Mesh& mesh, Index t, Eigen::Matrix<double, 3, 4>& g);

/// G_t of every element computed once per mesh (in parallel), for hot loops: a local step reads
/// a fixed-size view instead of rebuilding and inverting the element's edge matrix. The values
/// are those of element_gradient, bit for bit.
class ElementGradients {
 public:
  ElementGradients() = default;
  explicit ElementGradients(const Mesh& mesh);
  /// m: rows of each G_t (the mesh's dimension).
  int rows() const { return rows_; }
  /// k: columns of each G_t (vertices per element).
  int cols() const { return cols_; }
  Index size() const { return rows_ * cols_ == 0 ? 0 : static_cast<Index>(values_.size() / (rows_ * cols_)); }
  /// G_t as an M x K view (M, K must equal rows(), cols(); checked in debug builds).
  template <int M, int K>
  Eigen::Map<const Eigen::Matrix<double, M, K>> fixed(Index t) const {
    eigen_assert(M == rows_ && K == cols_);
    return Eigen::Map<const Eigen::Matrix<double, M, K>>(values_.data() + static_cast<size_t>(t) * M * K);
  }
  /// G_t as an m x k view.
  Eigen::Map<const Eigen::MatrixXd> operator[](Index t) const {
    return Eigen::Map<const Eigen::MatrixXd>(values_.data() + static_cast<size_t>(t) * rows_ * cols_, rows_, cols_);
  }

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<double> values_;  // column-major m x k blocks, element after element
};

/// The global gradient operator G: m|T| x |V|, rows m*t + a.
RowMatrix gradient_operator(const Mesh& mesh);

/// The FEM mass matrix M of piecewise-linear functions: |V| x |V| (A/12 (1 + delta_ij) per
/// triangle, V/20 (1 + delta_ij) per tet).
SparseMatrix mass_matrix(const Mesh& mesh);

}  // namespace sqe
