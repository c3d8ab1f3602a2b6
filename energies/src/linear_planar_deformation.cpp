#include "sqe/energies/linear_planar_deformation.h"

#include "sqe/energies/deformation_gradient.h"
#include "sqe/errors.h"
#include "uneven_edge_couplings.h"

namespace sqe {

LinearPlanarDeformationEnergy::LinearPlanarDeformationEnergy(Mesh planar_mesh, const Eigen::Matrix4d& projection,
                                                             const Eigen::Vector4d& target)
    : LocalEnergy(std::move(planar_mesh)), projection_(projection), target_(target) {
  if (!mesh_.is_planar())
    throw MeshError("planar deformation energies need a planar triangle mesh with 2 coordinates per vertex");
}

LinearPlanarDeformationEnergy::Operator LinearPlanarDeformationEnergy::element_operator(Index t) const {
  return projection_ * planar_deformation_gradient_operator(mesh_, t);
}

namespace {
Eigen::Matrix4d asap_projection() {
  Eigen::Matrix4d p;
  p << 1, 0, 0, -1, 0, 1, 1, 0, 0, 1, 1, 0, -1, 0, 0, 1;
  return 0.5 * p;
}
Eigen::Matrix4d larap_projection() {
  Eigen::Matrix4d p;
  p << 2, 0, 0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 2;
  return 0.5 * p;
}
}  // namespace

AsapEnergy::AsapEnergy(Mesh planar_mesh)
    : LinearPlanarDeformationEnergy(std::move(planar_mesh), asap_projection(), Eigen::Vector4d::Zero()) {}

std::shared_ptr<const CancellingCouplings> AsapEnergy::cancelling_couplings() const {
  // g_i x g_j follows the triangle's orientation in the plane, not its vertex order alone.
  std::vector<signed char> orientation(static_cast<size_t>(mesh_.element_count()));
  for (Index t = 0; t < mesh_.element_count(); ++t) {
    const auto corner = [&](int k) { return Eigen::Vector2d(mesh_.vertices.row(mesh_.elements(t, k))); };
    orientation[static_cast<size_t>(t)] = signed_area(corner(0), corner(1), corner(2)) < 0.0 ? -1 : 1;
  }
  return uneven_edge_couplings(mesh_, orientation, true);
}

LarapEnergy::LarapEnergy(Mesh planar_mesh)
    : LinearPlanarDeformationEnergy(std::move(planar_mesh), larap_projection(), Eigen::Vector4d(1, 0, 0, 1)) {}

}  // namespace sqe
