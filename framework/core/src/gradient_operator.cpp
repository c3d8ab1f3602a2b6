#include "sqe/gradient_operator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <vector>

#include "sqe/errors.h"

namespace sqe {

Eigen::MatrixXd element_gradient(const Mesh& mesh, Index t) {
  const int k = mesh.simplex_size(), dim = mesh.dimension();
  // Edge vectors from vertex 0, as rows: (k-1) x dim.
  Eigen::MatrixXd edges(k - 1, dim);
  for (int j = 1; j < k; ++j) edges.row(j - 1) = mesh.vertices.row(mesh.elements(t, j)) - mesh.vertices.row(mesh.elements(t, 0));
  Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(k - 1, k);  // (-1 1 0; -1 0 1) of eq. 12
  for (int j = 1; j < k; ++j) {
    reference(j - 1, 0) = -1.0;
    reference(j - 1, j) = 1.0;
  }
  if (edges.rows() == edges.cols()) return edges.inverse() * reference;  // planar triangles, tets
  // Surface triangle: the gradient lies in the triangle's plane: pseudo-inverse of the edge rows.
  const Eigen::MatrixXd gram = edges * edges.transpose();  // 2 x 2
  return edges.transpose() * gram.inverse() * reference;    // 3 x 3
}

ElementGradients::ElementGradients(const Mesh& mesh)
    : rows_(mesh.dimension()), cols_(mesh.simplex_size()),
      values_(static_cast<size_t>(mesh.element_count()) * mesh.dimension() * mesh.simplex_size()) {
  const size_t block = static_cast<size_t>(rows_) * cols_;
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.element_count()), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) {
      const Eigen::MatrixXd g = element_gradient(mesh, t);
      std::copy(g.data(), g.data() + block, values_.begin() + static_cast<std::ptrdiff_t>(block * t));
    }
  });
}

RowMatrix gradient_operator(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  const int m = mesh.dimension();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(mesh.element_count()) * m * k);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Eigen::MatrixXd g = element_gradient(mesh, t);
    for (int a = 0; a < m; ++a)
      for (int j = 0; j < k; ++j) entries.emplace_back(m * t + a, mesh.elements(t, j), g(a, j));
  }
  RowMatrix G(static_cast<Index>(m) * mesh.element_count(), mesh.vertex_count());
  G.setFromTriplets(entries.begin(), entries.end());
  return G;
}

SparseMatrix mass_matrix(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  const double denominator = k == 3 ? 12.0 : 20.0;
  const Eigen::VectorXd measure = element_measures(mesh);
  std::vector<Eigen::Triplet<double>> entries;
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        entries.emplace_back(mesh.elements(t, i), mesh.elements(t, j), measure(t) / denominator * (i == j ? 2.0 : 1.0));
  SparseMatrix M(mesh.vertex_count(), mesh.vertex_count());
  M.setFromTriplets(entries.begin(), entries.end());
  return M;
}

}  // namespace sqe
