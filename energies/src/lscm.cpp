#include "sqe/energies/lscm.h"

#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"

namespace sqe {

LscmEnergy::LscmEnergy(Mesh surface) : mesh_(std::move(surface)) { require_surface(mesh_, "LSCM"); }

void LscmEnergy::local_operator(Index t, LocalMatrix& op) const {
  const Eigen::MatrixXd G = element_gradient(mesh_, t);  // 3 x 3
  const Eigen::Matrix3d rotated = cross_matrix(triangle_normal(mesh_, t)) * G;
  op.resize(3, 6);
  for (int j = 0; j < 3; ++j) {
    op.col(2 * j) = G.col(j);            // u_j
    op.col(2 * j + 1) = rotated.col(j);  // v_j: n x grad v
  }
}

void LscmEnergy::local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const { target.setZero(3, 1); }

}  // namespace sqe
