#include "sqe/energies/symmetric_dirichlet.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <string>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/energies/surface_geometry.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

/// d det(J) / dJ.
Eigen::Matrix2d cofactor(const Eigen::Matrix2d& J) {
  Eigen::Matrix2d c;
  c << J(1, 1), -J(1, 0), -J(0, 1), J(0, 0);
  return c;
}

template <typename Body>
void for_each_triangle(Index count, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<Index>(0, count), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) body(t);
  });
}

}  // namespace

double symmetric_dirichlet_density(const Eigen::Matrix2d& J) {
  const double det = J.determinant();
  if (!(det > 0.0)) return std::numeric_limits<double>::infinity();
  return J.squaredNorm() * (1.0 + 1.0 / (det * det));
}

double slim_weight(double s) { return std::sqrt((s + 1.0) * (s * s + 1.0) / (s * s * s)); }

SlimProxyEnergy::SlimProxyEnergy(Mesh surface, const Eigen::MatrixXd& uv)
    : mesh_(std::move(surface)), gradients_(mesh_) {
  require_surface(mesh_, "SLIM");
  const Index T = mesh_.element_count();
  frames_.resize(static_cast<size_t>(T));
  frame_gradients_.resize(static_cast<size_t>(T));
  for (Index t = 0; t < T; ++t) {
    frames_[static_cast<size_t>(t)] = triangle_frame(mesh_, t);
    frame_gradients_[static_cast<size_t>(t)] = frames_[static_cast<size_t>(t)].transpose() * gradients_.fixed<3, 3>(t);
  }
  areas_ = element_measures(mesh_);
  weights_.assign(static_cast<size_t>(T), Eigen::Matrix2d::Identity());
  rotations_.assign(static_cast<size_t>(T), Eigen::Matrix2d::Identity());
  reweight(uv);
}

Eigen::Matrix2d SlimProxyEnergy::jacobian(Index t, const Eigen::MatrixXd& uv) const {
  Eigen::Matrix<double, 3, 2> U;
  for (int j = 0; j < 3; ++j) U.row(j) = uv.row(mesh_.elements(t, j));
  return frame_gradients_[static_cast<size_t>(t)] * U;
}

void SlimProxyEnergy::reweight(const Eigen::MatrixXd& uv) {
  if (uv.rows() != mesh_.vertex_count() || uv.cols() != 2)
    throw InvalidArgument("SLIM: the UVs must be |V| x 2 (" + std::to_string(mesh_.vertex_count()) + " x 2), got " +
                          std::to_string(uv.rows()) + " x " + std::to_string(uv.cols()));
  const Index T = mesh_.element_count();
  std::vector<char> bad(static_cast<size_t>(T), 0);
  for_each_triangle(T, [&](Index t) {
    const Eigen::Matrix2d J = jacobian(t, uv);
    if (!(J.determinant() > 0.0)) {
      bad[static_cast<size_t>(t)] = 1;
      return;
    }
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix2d& P = svd.matrixU();
    const Eigen::Matrix2d& Q = svd.matrixV();
    const Eigen::Vector2d s = svd.singularValues();
    // det J > 0: det(P) det(Q) = +1, so P Q^T is a rotation.
    rotations_[static_cast<size_t>(t)] = P * Q.transpose();
    weights_[static_cast<size_t>(t)] = Q * Eigen::Vector2d(slim_weight(s(0)), slim_weight(s(1))).asDiagonal() * Q.transpose();
  });
  for (Index t = 0; t < T; ++t)
    if (bad[static_cast<size_t>(t)])
      throw InvalidArgument("SLIM: triangle " + std::to_string(t) +
                            " is flipped or degenerate in the map (det J <= 0); SLIM needs a flip-free map");
}

void SlimProxyEnergy::local_operator(Index t, LocalMatrix& op) const {
  const auto G = gradients_.fixed<3, 3>(t);
  const Eigen::Matrix2d& W = weights_[static_cast<size_t>(t)];
  op.resize(6, 6);
  for (int c = 0; c < 2; ++c)
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 2; ++i) op(a + 3 * c, 2 * j + i) = G(a, j) * W(i, c);
}

void SlimProxyEnergy::local_target(Index t, const Eigen::MatrixXd&, LocalMatrix& target) const {
  const Eigen::Matrix<double, 3, 2> BRW =
      frames_[static_cast<size_t>(t)] * rotations_[static_cast<size_t>(t)] * weights_[static_cast<size_t>(t)];
  target.resize(6, 1);
  for (int c = 0; c < 2; ++c)
    for (int a = 0; a < 3; ++a) target(a + 3 * c, 0) = BRW(a, c);
}

Eigen::VectorXd SlimProxyEnergy::element_energies(const Eigen::MatrixXd& uv) const {
  Eigen::VectorXd e(mesh_.element_count());
  for_each_triangle(mesh_.element_count(), [&](Index t) { e(t) = areas_(t) * symmetric_dirichlet_density(jacobian(t, uv)); });
  return e;
}

double SlimProxyEnergy::energy(const Eigen::MatrixXd& uv) const {
  const Eigen::VectorXd e = element_energies(uv);
  double sum = 0.0;
  for (Index t = 0; t < e.size(); ++t) sum += e(t);
  return sum;
}

double SlimProxyEnergy::directional_derivative(const Eigen::MatrixXd& uv, const Eigen::MatrixXd& direction) const {
  Eigen::VectorXd e(mesh_.element_count());
  for_each_triangle(mesh_.element_count(), [&](Index t) {
    const Eigen::Matrix2d J = jacobian(t, uv);
    const Eigen::Matrix2d dJ = jacobian(t, direction);
    const double det = J.determinant();
    // f = |J|^2 (1 + det^-2): df = 2 <J, dJ> (1 + det^-2) - 2 |J|^2 det^-3 <cof J, dJ>.
    e(t) = areas_(t) * (2.0 * (J.array() * dJ.array()).sum() * (1.0 + 1.0 / (det * det)) -
                        2.0 * J.squaredNorm() / (det * det * det) * (cofactor(J).array() * dJ.array()).sum());
  });
  double sum = 0.0;
  for (Index t = 0; t < e.size(); ++t) sum += e(t);
  return sum;
}

}  // namespace sqe
