// ASAP (sec. 5.1): the local operator, zero-energy solutions for every beta, an analytic energy.
#include <Eigen/Geometry>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/energies/deformation_gradient.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "test_support.h"

namespace sqe {
namespace {

Eigen::MatrixXd transformed(const Eigen::MatrixXd& x, const Eigen::Matrix2d& A, const Eigen::Vector2d& t) {
  return (x * A.transpose()).rowwise() + t.transpose();
}

TEST(DeformationGradient, IsTheTransposedJacobianOfAnAffineMap) {
  const Mesh mesh = test::jittered_grid(3, 3);
  Eigen::Matrix2d A;
  A << 1.3, -0.4, 0.7, 0.9;  // Jacobian of u(x) = A x + t
  const Eigen::MatrixXd u = transformed(mesh.vertices, A, Eigen::Vector2d(2, -1));
  for (Index t = 0; t < mesh.element_count(); ++t) {
    EXPECT_LT((planar_deformation_gradient(mesh, t, u) - A.transpose()).norm(), 1e-13);
    // vec(F) column-wise = (f11, f21, f12, f22).
    Eigen::Matrix<double, 6, 1> ut;
    for (int j = 0; j < 3; ++j) ut.segment<2>(2 * j) = u.row(mesh.elements(t, j)).transpose();
    const Eigen::Vector4d vecF = planar_deformation_gradient_operator(mesh, t) * ut;
    EXPECT_LT((vecF - Eigen::Vector4d(A(0, 0), A(0, 1), A(1, 0), A(1, 1))).norm(), 1e-13);
  }
}

TEST(Asap, ShearHasTheAnalyticEnergy) {
  // u = A x with F = A^T = [[1, s], [0, 1]]: the closest similarity is the identity plus
  // rotation part, |F - S*|^2 = s^2 / 2 per unit area; total area 12.
  const Mesh mesh = test::jittered_grid(4, 3);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh);
  const double s = 0.8;
  Eigen::Matrix2d A;
  A << 1, 0, s, 1;
  const EnergyMinimizer minimizer(asap, norm, {{0, 4}, {}, {}});
  const Eigen::MatrixXd u = transformed(mesh.vertices, A, Eigen::Vector2d::Zero());
  const Eigen::MatrixXd r = minimizer.residual(u);
  EXPECT_NEAR(norm.integral_part(r), 12.0 * s * s / 2.0, 1e-12);
  // A similarity has zero energy.
  const Eigen::Matrix2d similarity = 1.7 * Eigen::Rotation2Dd(0.6).toRotationMatrix();
  EXPECT_LT(norm.integral_part(minimizer.residual(transformed(mesh.vertices, similarity, Eigen::Vector2d(3, 4)))), 1e-24);
}

class AsapZeroEnergy : public ::testing::TestWithParam<double> {};

TEST_P(AsapZeroEnergy, HandlesAtRestGiveTheRestMesh) {
  const Mesh mesh = test::jittered_grid(12, 9, 6);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {GetParam(), {}, false});
  const std::vector<Index> handles = {0, 12, 50, 129};
  Eigen::MatrixXd at_rest(4, 2);
  for (int h = 0; h < 4; ++h) at_rest.row(h) = mesh.vertices.row(handles[h]);
  const MinimizerResult r = EnergyMinimizer(asap, norm, {handles, {}, {}}).solve(at_rest);
  ASSERT_TRUE(r.status.success);
  // Round-off only: 1e-12 of the mesh size (15), and an energy that is zero to double precision.
  EXPECT_LT((r.positions - mesh.vertices).cwiseAbs().maxCoeff(), 15 * 1e-12);
  EXPECT_LT(r.energy, 1e-20);
}

TEST_P(AsapZeroEnergy, OneSimilarityOfTheHandlesMovesTheWholeMesh) {
  const Mesh mesh = test::jittered_grid(12, 9, 6);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {GetParam(), {}, false});
  const std::vector<Index> handles = {3, 77, 129};
  const Eigen::Matrix2d S = 0.6 * Eigen::Rotation2Dd(2.1).toRotationMatrix();
  const Eigen::Vector2d shift(-4.0, 7.5);
  const Eigen::MatrixXd expected = transformed(mesh.vertices, S, shift);
  Eigen::MatrixXd moved(3, 2);
  for (int h = 0; h < 3; ++h) moved.row(h) = expected.row(handles[h]);
  const MinimizerResult r = EnergyMinimizer(asap, norm, {handles, {}, {}}).solve(moved);
  ASSERT_TRUE(r.status.success);
  EXPECT_LT((r.positions - expected).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT(r.energy, 1e-20);
  EXPECT_TRUE(flipped_triangles(mesh, r.positions).empty());
}

INSTANTIATE_TEST_SUITE_P(Betas, AsapZeroEnergy, ::testing::Values(0.0, 0.2, 0.5, 0.9));

TEST(Asap, RegularisationTradesIntegralForVariation) {
  // The paper's trade-off: as beta grows, E_R of the minimiser falls and E_P rises.
  const Mesh mesh = planar_grid(32, 4, 8.0, 1.0);
  const AsapEnergy asap(mesh);
  const std::vector<Index> handles = {0, 4 * 33, 32, 4 * 33 + 32};
  Eigen::MatrixXd bent(4, 2);
  bent << 0, 0, 0, 1, 5.5, 4.5, 4.5, 4.5;
  double last_integral = -1.0, last_variation = 1e300;
  for (double beta : {0.0, 0.2, 0.4, 0.6}) {
    const SmoothingNorm norm(mesh, {beta, {}, false});
    const MinimizerResult r = EnergyMinimizer(asap, norm, {handles, {}, {}}).solve(bent);
    ASSERT_TRUE(r.status.success);
    EXPECT_GT(r.integral_energy, last_integral) << beta;
    EXPECT_LT(r.variation_energy, last_variation) << beta;
    last_integral = r.integral_energy;
    last_variation = r.variation_energy;
  }
}

TEST(Larap, IdentityHasZeroEnergyRotationDoesNot) {
  const Mesh mesh = test::jittered_grid(5, 5);
  const LarapEnergy larap(mesh);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  // Two handles: one would leave LARAP's infinitesimal rotation free (refused).
  const EnergyMinimizer minimizer(larap, norm, VertexConstraints::hard({0, 35}));
  EXPECT_LT(norm.squared_norm(minimizer.residual(mesh.vertices)), 1e-26);
  // A 90 degree rotation is far from the linearised rotation around the identity: |F - R†|^2 = 2
  // per unit area (f11 = f22 = 0, the antisymmetric part is matched): 2 * 25.
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(EIGEN_PI / 2).toRotationMatrix();
  const Eigen::MatrixXd r = minimizer.residual(transformed(mesh.vertices, R, Eigen::Vector2d::Zero()));
  EXPECT_NEAR(norm.integral_part(r), 50.0, 1e-10);
}

}  // namespace
}  // namespace sqe
