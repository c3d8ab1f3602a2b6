#include "sqe/energies/lscm.h"

#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"
#include "uneven_edge_couplings.h"

namespace sqe {

LscmEnergy::LscmEnergy(Mesh surface) : mesh_(std::move(surface)) { require_surface(mesh_, "LSCM"); }

void LscmEnergy::local_operator(Index t, LocalMatrix& op) const {
  Eigen::Matrix<double, 3, 4> gradient;
  element_gradient_into(mesh_, t, gradient);
  const Eigen::Matrix3d G = gradient.leftCols<3>();
  const Eigen::Matrix3d rotated = cross_matrix(triangle_normal(mesh_, t)) * G;
  op.resize(3, 6);
  for (int j = 0; j < 3; ++j) {
    op.col(2 * j) = G.col(j);            // u_j
    op.col(2 * j + 1) = rotated.col(j);  // v_j: n x grad v
  }
}

void LscmEnergy::local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const { target.setZero(3, 1); }

std::shared_ptr<const CancellingCouplings> LscmEnergy::cancelling_couplings() const {
  // n x g_j follows the vertex order: every triangle counts its edges as it runs them.
  return uneven_edge_couplings(mesh_, {}, false);
}

}  // namespace sqe
