#include "sqe/energies/volume_arap.h"

#include <Eigen/LU>
#include <algorithm>
#include <Eigen/SVD>

#include "sqe/errors.h"

namespace sqe {
namespace {

void require_tets(const Mesh& mesh, const char* what) {
  if (!mesh.is_tetrahedral() || mesh.dimension() != 3)
    throw MeshError(std::string(what) + " needs a tetrahedral mesh with 3 coordinates per vertex");
}

/// Of F's SVD F = S Sigma T^T: the closest rotation S D T^T, Sigma (decreasing) and the sign
/// d = sign det(S T^T) that D = diag(1, 1, d) applies to the smallest singular direction.
struct RotationFit {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d sigma;
  double sign = 1.0;
};

RotationFit fit_rotation(const Eigen::Matrix3d& F) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = svd.matrixU();
  const Eigen::Matrix3d T = svd.matrixV();
  RotationFit fit;
  fit.sigma = svd.singularValues();  // decreasing: the smallest is the last
  if ((S * T.transpose()).determinant() < 0.0) {
    S.col(2) *= -1.0;
    fit.sign = -1.0;
  }
  fit.rotation = S * T.transpose();
  return fit;
}

}  // namespace

Eigen::Matrix3d closest_rotation_3d(const Eigen::Matrix3d& F) { return fit_rotation(F).rotation; }

Similarity closest_similarity(const Eigen::Matrix3d& F) {
  const RotationFit fit = fit_rotation(F);
  Similarity s;
  s.rotation = fit.rotation;
  s.scale = std::max(0.0, (fit.sigma(0) + fit.sigma(1) + fit.sign * fit.sigma(2)) / 3.0);
  return s;
}

Eigen::Matrix3d tet_deformation_gradient(const Mesh& tets, const ElementGradients& gradients, Index t,
                                         const Eigen::MatrixXd& positions) {
  Eigen::Matrix<double, 4, 3> U;
  for (int j = 0; j < 4; ++j) U.row(j) = positions.row(tets.elements(t, j));
  return gradients.fixed<3, 4>(t) * U;
}

VolumeArapEnergy::VolumeArapEnergy(Mesh tets) : GradientFieldEnergy(std::move(tets), 3) {
  require_tets(mesh_, "volumetric ARAP");
}

// [snippet:volume-arap-local-step]
void VolumeArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  if (state.size() == 0) {
    target = Eigen::Matrix3d::Identity();
    return;
  }
  target = closest_rotation_3d(tet_deformation_gradient(mesh_, gradients_, t, state));
}
// [/snippet:volume-arap-local-step]

VolumeAsapEnergy::VolumeAsapEnergy(Mesh tets) : GradientFieldEnergy(std::move(tets), 3) {
  require_tets(mesh_, "volumetric ASAP");
}

void VolumeAsapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  if (state.size() == 0) {
    target = Eigen::Matrix3d::Identity();
    return;
  }
  const Similarity s = closest_similarity(tet_deformation_gradient(mesh_, gradients_, t, state));
  target = s.scale * s.rotation;
}

}  // namespace sqe
