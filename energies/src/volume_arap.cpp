#include "sqe/energies/volume_arap.h"

#include <Eigen/LU>
#include <algorithm>

#include "sqe/errors.h"

namespace sqe {
namespace {

void require_tets(const Mesh& mesh, const char* what) {
  if (!mesh.is_tetrahedral() || mesh.dimension() != 3)
    throw MeshError(std::string(what) + " needs a tetrahedral mesh with 3 coordinates per vertex");
}

}  // namespace

Similarity closest_similarity(const Eigen::Matrix3d& F) {
  Similarity s;
  s.rotation = closest_rotation_3d(F);
  s.scale = std::max(0.0, s.rotation.cwiseProduct(F).sum() / 3.0);  // tr(R^T F) / 3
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

void VolumeArapEnergy::project_target(Index, const LocalMatrix& value, const Eigen::MatrixXd&,
                                      LocalMatrix& target) const {
  target = closest_rotation_3d(Eigen::Matrix3d(value));
}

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

void VolumeAsapEnergy::project_target(Index, const LocalMatrix& value, const Eigen::MatrixXd&,
                                      LocalMatrix& target) const {
  const Similarity s = closest_similarity(Eigen::Matrix3d(value));
  target = s.scale * s.rotation;
}

}  // namespace sqe
