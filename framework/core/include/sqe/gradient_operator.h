#pragma once
// Gradients of piecewise-linear functions on simplices, in world coordinates (a common coordinate
// system for all elements, which W_n needs: sec. 4.1).
#include <Eigen/Core>

#include "sqe/assembly.h"
#include "sqe/mesh.h"

namespace sqe {

/// G_t of element t: m x k, row a = derivative along world axis a, column j = vertex j of the
/// element (eq. 12 for planar triangles, m = 2; surface triangles and tets: m = 3). For a
/// function with values U_t (k x d) at the element's vertices, G_t U_t is the m x d gradient,
/// the transpose of the Jacobian (NOTES.md convention).
Eigen::MatrixXd element_gradient(const Mesh& mesh, Index t);

/// The global gradient operator G: m|T| x |V|, rows m*t + a.
RowMatrix gradient_operator(const Mesh& mesh);

/// The FEM mass matrix M of piecewise-linear functions: |V| x |V| (A/12 (1 + delta_ij) per
/// triangle, V/20 (1 + delta_ij) per tet).
SparseMatrix mass_matrix(const Mesh& mesh);

}  // namespace sqe
