#pragma once
// The spokes-and-rims ARAP of surfaces (per-vertex rotations; Sorkine and Alexa 2007 in the form
// of Chao et al. 2010, the default surface energy of libigl's arap and of CGAL's
// Surface_mesh_deformation, SPOKES_AND_RIMS) written as a piecewise-constant energy, so W_n applies.
#include <vector>

#include "sqe/energies/gradient_field.h"

namespace sqe {

/// Spokes-and-rims ARAP surface deformation, local/global.
///
/// The classic energy, with a rotation R_i per vertex (deformed edge ~ R_i rest edge), sums over
/// every vertex i the edges of all triangles at i (its spokes and the rims opposite it):
///
///   E_SR(u, R) = sum_i sum_{t at i} sum_{edges (a,b) of t} c_tab |(u_a - u_b) - R_i (x_a - x_b)|^2,
///
/// c_tab = cot(angle of t opposite ab) / 2 (libigl's cotmatrix_entries). It does not fit the
/// per-vertex form of sec. 4.2 (vertex i's residual lives on a variable number of edges; its
/// components have no common frame to take gradients of), but it is exactly per-triangle: for a
/// function linear on t, sum_ab c_tab |f_a - f_b|^2 = A_t |grad f|^2 (the cotangent formula), so
/// with f = u - R_i x, whose surface gradient is F_t - P_t R_i^T (F_t = G_t U_t, eq. 17, rows =
/// world axes, P_t = I - n_t n_t^T),
///
///   E_SR = sum_t A_t sum_{i in t} ||F_t - P_t R_i^T||^2
///        = 3 sum_t A_t ||F_t - P_t Rbar_t^T||^2 + sum_t A_t sum_{i in t} ||P_t (R_i - Rbar_t)^T||^2,
///
/// Rbar_t = (R_i + R_j + R_k) / 3 (the cross term vanishes because the R_i - Rbar_t sum to zero).
/// The second sum does not depend on u. So this energy is the per-triangle surface ARAP's
/// operator G_t (n = 3 x d = 3 per triangle, world coordinates, so D_n compares like with like
/// across an edge) with the target P_t Rbar_t^T, rotations from the vertices: for beta = 0 every
/// global step solves exactly libigl's global step, and E_SR = 3 E_P + rotation_spread
/// (see below). For beta > 0 the W_n of sec. 4.1 smooths the residual F_t - P_t Rbar_t^T.
///
/// Local step (local_target): R_i from S_i = sum c_tab e_ab e'_ab^T over vertex i's triangles,
/// S_i = U S V^T, R_i = V U^T with det R_i = +1 (the column of the smallest singular value
/// flipped). local_target alone fits the rotations of a triangle's three vertices for that
/// triangle (a rotation recomputed once per incident triangle, about 6 per vertex);
/// assemble_target first fits every vertex's rotation once (target_cache, in parallel) and the
/// targets read them (cached_local_target): the same numbers, bit for bit.
class SpokesAndRimsArapEnergy final : public GradientFieldEnergy {
 public:
  /// Throws MeshError unless the mesh is a triangle mesh with 3 coordinates and no degenerate
  /// triangle.
  explicit SpokesAndRimsArapEnergy(Mesh surface);
  /// P_t Rbar_t^T for the rotations of `state` (|V| x 3); P_t without a state (R_i = I).
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;

  /// The rotations R_i of every vertex for `state` (|V| x 3), fitted in parallel.
  std::unique_ptr<const TargetCache> target_cache(const Eigen::MatrixXd& state) const override;
  /// P_t Rbar_t^T with the rotations of `cache` (target_cache(state)).
  void cached_local_target(Index t, const Eigen::MatrixXd& state, const TargetCache& cache,
                           LocalMatrix& target) const override;

  /// R_i of vertex i for positions `state` (|V| x 3): the closest rotation to S_i, det +1.
  Eigen::Matrix3d vertex_rotation(Index i, const Eigen::MatrixXd& state) const;
  /// R_i of every vertex.   |V| rotations
  std::vector<Eigen::Matrix3d> vertex_rotations(const Eigen::MatrixXd& state) const;
  /// sum_t A_t sum_{i in t} ||P_t (R_i - Rbar_t)^T||^2: E_SR - 3 E_P for beta = 0.
  double rotation_spread(const std::vector<Eigen::Matrix3d>& rotations) const;

 private:
  /// S_i^T: the matrix whose closest rotation is R_i.
  Eigen::Matrix3d vertex_covariance_transposed(Index i, const Eigen::MatrixXd& state) const;

  struct CellEdge {
    Index a, b;              // deformed edge u_a - u_b, a < b
    Eigen::Vector3d rest;    // c_ab (x_a - x_b), c_ab summed over the cell's triangles at ab
  };
  // The distinct edges of the triangles at each vertex: vertex i's are
  // cell_edges_[cell_start_[i] .. cell_start_[i + 1]).
  std::vector<Index> cell_start_;
  std::vector<CellEdge> cell_edges_;
  std::vector<Eigen::Matrix3d> projections_;  // P_t
  Eigen::VectorXd areas_;
};

}  // namespace sqe
