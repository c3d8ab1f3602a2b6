#pragma once
// As-Killing-as-possible (AKAP) energies of velocity fields (sec. 5.4 of the paper; Solomon et
// al. 2011): a velocity field v on a shape x(s) is as close as possible to an infinitesimal rigid
// motion (a Killing field), whose Jacobian is skew-symmetric.
//
// Convention (eq. 12): F_t = G_t(x) V_t is the transpose of the Jacobian J_t of v on element t,
// with G_t (M x K) the gradient operator of eq. (12) evaluated on the *current* shape x(s), not on
// the rest mesh. The residual is
//     r_t = vec(F_t + F_t^T)            (column-wise vec, M*M components, symmetric matrix)
// so ||r_t||^2 = ||J_t + J_t^T||_F^2 and A_t ||r_t||^2 is the paper's E_P term. For triangles
// this is exactly the paper's 4 x 6 operator E_t = [2 0 0 0; 0 1 1 0; 0 1 1 0; 0 0 0 2] H_t
// (factor 1, not 1/2); for tets the 9 x 12 analogue, the off-diagonal entries counted twice as
// in the Frobenius norm. A constant factor changes the reported energies, not the minimiser.
//
// mesh() is the rest mesh: the norm W_n (built on the rest mesh, see docs/volumes.md) and the
// kernel check read it; only the local operators use the current shape.
#include <Eigen/Core>
#include <memory>

#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"

namespace sqe {

/// AKAP on M-dimensional simplices: M = 2 planar triangles (n = 4, k = 3, d = 2, a 4 x 6 local
/// operator), M = 3 tets (n = 9, k = 4, d = 3, 9 x 12). Coupled form: unknowns are the velocity
/// coordinates, u(M*i + c) = v_c of vertex i.
template <int M>
class AkapEnergy final : public ResidualEnergy<AkapEnergy<M>, M * M, M + 1, M> {
  using Base = ResidualEnergy<AkapEnergy<M>, M * M, M + 1, M>;

 public:
  /// `rest`: planar triangle mesh (M = 2) or tet mesh (M = 3). `shape`: the current positions
  /// x(s), |V| x M; empty means the rest positions. Throws MeshError for a mesh of the wrong
  /// kind, a shape of the wrong size, non-finite positions, or an element that is degenerate in
  /// the shape (naming it).
  AkapEnergy(Mesh rest, const Eigen::MatrixXd& shape = Eigen::MatrixXd());

  /// r_t = vec(F + F^T), F = G_t(x) U_t (M x M). Affine (linear) in U: the local operator is its
  /// Jacobian (autodiff), the target 0. T: double, a dual number, or ceres::Jet.
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, M + 1, M>& U, const Eigen::MatrixXd& /*state*/,
                Eigen::Matrix<T, M * M, 1>& r) const {
    const Eigen::Matrix<T, M, M> F = gradients_.template fixed<M, M + 1>(t).template cast<T>() * U;
    const Eigen::Matrix<T, M, M> symmetric = F + F.transpose();
    r = Eigen::Map<const Eigen::Matrix<T, M * M, 1>>(symmetric.data());
  }

  /// The kernel is the infinitesimal rigid motions: 3-dimensional in the plane (2 translations,
  /// 1 rotation: 2 distinct vertices fix it), 6-dimensional in space (3 translations, 3
  /// rotations: 3 non-collinear vertices), as check_constraints_fix_kernel reads it.
  int constrained_vertices_needed() const override { return M == 2 ? 2 : 3; }

  /// The shape the operator is discretised on (|V| x M).
  const Eigen::MatrixXd& shape() const { return shape_; }

 private:
  Eigen::MatrixXd shape_;
  ElementGradients gradients_;  // G_t(x) of every element of the current shape
};

using PlanarAkapEnergy = AkapEnergy<2>;
using TetAkapEnergy = AkapEnergy<3>;

extern template class AkapEnergy<2>;
extern template class AkapEnergy<3>;

/// The AKAP energy of `rest` (planar triangles or tets) discretised on `shape` (|V| x dim, empty:
/// rest). Throws MeshError for a surface mesh (AKAP is planar or volumetric) and what the
/// constructors throw.
std::unique_ptr<Energy> make_akap_energy(const Mesh& rest, const Eigen::MatrixXd& shape = Eigen::MatrixXd());

}  // namespace sqe
