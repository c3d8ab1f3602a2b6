#include "sqe/energies/surface_geometry.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "sqe/energies/rotation_fit.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

Eigen::Vector3d vertex(const Mesh& mesh, Index v) { return mesh.vertices.row(v).transpose(); }

}  // namespace

void require_surface(const Mesh& mesh, const char* what) {
  if (mesh.simplex_size() != 3 || mesh.dimension() != 3)
    throw MeshError(std::string(what) + " needs a triangle mesh with 3 coordinates per vertex");
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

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
  // F + n n'^T has the singular vectors of F and the pair (n, n') with singular value 1: where it
  // is well conditioned with det > 0 its polar factor (then its closest rotation) is the rotation
  // below, found without an SVD.
  const Eigen::Matrix3d completed = F + rest_normal * deformed_normal.transpose();
  Eigen::Matrix3d R;
  if (try_polar_rotation_3d(completed, R)) return R;
  if (completed.determinant() > 0.0 && try_quaternion_rotation_3d(completed, R)) return R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = svd.matrixU(), T = svd.matrixV();
  S.col(2) = rest_normal;      // the vanishing singular value is the last one
  T.col(2) = deformed_normal;
  R = S * T.transpose();
  if (R.determinant() < 0.0) {  // flip the smallest non-vanishing direction
    S.col(1) *= -1.0;
    R = S * T.transpose();
  }
  return R;
}

}  // namespace sqe
