#include "sqe/energies/surface_energies.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "sqe/energies/planar_arap.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {
namespace {

void require_surface(const Mesh& mesh, const char* what) {
  if (mesh.simplex_size() != 3 || mesh.dimension() != 3)
    throw MeshError(std::string(what) + " needs a triangle mesh with 3 coordinates per vertex");
}

Eigen::Vector3d vertex(const Mesh& mesh, Index v) { return mesh.vertices.row(v).transpose(); }

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

}  // namespace

Eigen::Vector3d triangle_normal(const Mesh& mesh, Index t) {
  const Eigen::Vector3d a = vertex(mesh, mesh.elements(t, 0)), b = vertex(mesh, mesh.elements(t, 1)),
                        c = vertex(mesh, mesh.elements(t, 2));
  return (b - a).cross(c - a).normalized();
}

Eigen::Matrix<double, 3, 2> triangle_frame(const Mesh& mesh, Index t) {
  const Eigen::Vector3d n = triangle_normal(mesh, t);
  const Eigen::Vector3d e1 = (vertex(mesh, mesh.elements(t, 1)) - vertex(mesh, mesh.elements(t, 0))).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = e1;
  B.col(1) = n.cross(e1);
  return B;
}

Eigen::Matrix3d closest_surface_rotation(const Eigen::Matrix3d& F, const Eigen::Vector3d& rest_normal,
                                         const Eigen::Vector3d& deformed_normal) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = svd.matrixU(), T = svd.matrixV();
  S.col(2) = rest_normal;      // the vanishing singular value is the last one
  T.col(2) = deformed_normal;
  Eigen::Matrix3d R = S * T.transpose();
  if (R.determinant() < 0.0) {  // flip the smallest non-vanishing direction
    S.col(1) *= -1.0;
    R = S * T.transpose();
  }
  return R;
}

SurfaceArapEnergy::SurfaceArapEnergy(Mesh surface) : GradientFieldEnergy(std::move(surface), 3) {
  require_surface(mesh_, "ARAP surface deformation");
}

void SurfaceArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  const Eigen::Vector3d n = triangle_normal(mesh_, t);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  if (state.size() == 0) {
    target = P;
    return;
  }
  Eigen::Matrix3d U;
  for (int j = 0; j < 3; ++j) U.row(j) = state.row(mesh_.elements(t, j));
  const Eigen::Matrix3d F = element_gradient(mesh_, t) * U;
  const Eigen::Vector3d a = U.row(0).transpose(), b = U.row(1).transpose(), c = U.row(2).transpose();
  Eigen::Vector3d deformed = (b - a).cross(c - a);
  deformed = deformed.norm() > 0 ? deformed.normalized() : n;
  target = P * closest_surface_rotation(F, n, deformed);
}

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

ArapParametrizationEnergy::ArapParametrizationEnergy(Mesh surface) : GradientFieldEnergy(std::move(surface), 2) {
  require_surface(mesh_, "ARAP parametrisation");
}

Eigen::Matrix2d uv_deformation_gradient(const Mesh& surface, Index t, const Eigen::MatrixXd& uv) {
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = uv.row(surface.elements(t, j));
  return triangle_frame(surface, t).transpose() * element_gradient(surface, t) * U;
}

void ArapParametrizationEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  const Eigen::Matrix<double, 3, 2> B = triangle_frame(mesh_, t);
  if (state.size() == 0) {
    target = B;
    return;
  }
  target = B * closest_rotation(uv_deformation_gradient(mesh_, t, state));
}

}  // namespace sqe
