#include "sqe/gradient_operator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <string>
#include <vector>

#include "sqe/errors.h"

namespace sqe {

void element_gradient_into(const Mesh& mesh, Index t, Eigen::Matrix<double, 3, 4>& g) {
  const int k = mesh.simplex_size(), dim = mesh.dimension();
  auto edge = [&](int j, int a) { return mesh.vertices(mesh.elements(t, j), a) - mesh.vertices(mesh.elements(t, 0), a); };
  // G = (edge rows)^-1 (-1 1 0; -1 0 1) of eq. 12: columns 1.. are the columns of the edges'
  // inverse (pseudo-inverse for a surface triangle), column 0 minus their sum.
  if (k == 3 && dim == 2) {  // planar triangle
    Eigen::Matrix2d edges;
    for (int j = 1; j < 3; ++j)
      for (int a = 0; a < 2; ++a) edges(j - 1, a) = edge(j, a);
    const Eigen::Matrix2d inverse = edges.inverse();
    g.block<2, 2>(0, 1) = inverse;
    g.block<2, 1>(0, 0) = -inverse.col(0) - inverse.col(1);
  } else if (k == 4 && dim == 3) {  // tet
    Eigen::Matrix3d edges;
    for (int j = 1; j < 4; ++j)
      for (int a = 0; a < 3; ++a) edges(j - 1, a) = edge(j, a);
    const Eigen::Matrix3d inverse = edges.inverse();
    g.block<3, 3>(0, 1) = inverse;
    g.block<3, 1>(0, 0) = -inverse.col(0) - inverse.col(1) - inverse.col(2);
  } else if (k == 3 && dim == 3) {  // surface triangle: the gradient lies in the triangle's plane
    Eigen::Matrix<double, 2, 3> edges;
    for (int j = 1; j < 3; ++j)
      for (int a = 0; a < 3; ++a) edges(j - 1, a) = edge(j, a);
    const Eigen::Matrix2d gram = edges * edges.transpose();
    const Eigen::Matrix<double, 3, 2> pseudo_inverse = edges.transpose() * gram.inverse();
    g.block<3, 2>(0, 1) = pseudo_inverse;
    g.block<3, 1>(0, 0) = -pseudo_inverse.col(0) - pseudo_inverse.col(1);
  } else {
    throw InvalidArgument("element_gradient: elements of " + std::to_string(k) + " vertices in " +
                          std::to_string(dim) + " dimensions are neither triangles nor tets");
  }
}

Eigen::MatrixXd element_gradient(const Mesh& mesh, Index t) {
  Eigen::Matrix<double, 3, 4> g;
  element_gradient_into(mesh, t, g);
  return g.topLeftCorner(mesh.dimension(), mesh.simplex_size());
}

ElementGradients::ElementGradients(const Mesh& mesh)
    : rows_(mesh.dimension()), cols_(mesh.simplex_size()),
      values_(static_cast<size_t>(mesh.element_count()) * mesh.dimension() * mesh.simplex_size()) {
  const size_t block = static_cast<size_t>(rows_) * cols_;
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.element_count()), [&](const tbb::blocked_range<Index>& range) {
    Eigen::Matrix<double, 3, 4> g;
    for (Index t = range.begin(); t != range.end(); ++t) {
      element_gradient_into(mesh, t, g);
      Eigen::Map<Eigen::MatrixXd>(values_.data() + block * static_cast<size_t>(t), rows_, cols_) =
          g.topLeftCorner(rows_, cols_);
    }
  });
}

RowMatrix gradient_operator(const Mesh& mesh) {
  const int k = mesh.simplex_size();
  const int m = mesh.dimension();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(mesh.element_count()) * m * k);
  Eigen::Matrix<double, 3, 4> g;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    element_gradient_into(mesh, t, g);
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
