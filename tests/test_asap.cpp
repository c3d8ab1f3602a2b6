// ASAP (sec. 5.1): the local operator, zero-energy solutions for every beta, an analytic energy.
#include <Eigen/Geometry>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/energies/deformation_gradient.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/topology.h"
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

/// A jittered grid with one interior vertex pushed past its neighbours: the triangles around it
/// fold over (clockwise in the plane, counter-clockwise in their vertex order), so the couplings
/// must follow each triangle's orientation in the plane, not its vertex order.
Mesh folded_grid() {
  Mesh mesh = test::jittered_grid(10, 7, 4, 0.1);
  mesh.vertices.row(3 * 11 + 4) += Eigen::RowVector2d(1.7, 0.4);
  return mesh;
}

TEST(Asap, CancellingCouplingsAreZeroAtEveryBetaAndTheBoundaryOnesAQuarter) {
  // (u_i, v_j) of E^T A_n E sums -A_t (g_i x g_j) / 2 = +-1/4 over the triangles of edge ij: zero
  // across interior edges and for i = j; the variation term adds none (jumps of grad u and
  // grad v across an edge are both normal to it), whatever the facet weights.
  const Mesh mesh = folded_grid();
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  const auto cancelling = asap.cancelling_couplings();
  ASSERT_TRUE(cancelling);
  EXPECT_TRUE(cancelling->cancel_in_facet_jumps());
  // Kept: boundary edges (one triangle: 1/4) and the edges between a folded and an unfolded
  // triangle (the two add up: 1/2).
  const Index boundary_edges = static_cast<Index>(boundary_loops(mesh).front().size());
  const InteriorFacets facets = interior_facets(mesh);
  const auto area = [&](Index t) {
    const auto corner = [&](int k) { return Eigen::Vector2d(mesh.vertices.row(mesh.elements(t, k))); };
    return signed_area(corner(0), corner(1), corner(2));
  };
  Index fold_edges = 0;
  for (Index e = 0; e < facets.count(); ++e) fold_edges += (area(facets.left(e)) < 0) != (area(facets.right(e)) < 0);
  ASSERT_GE(fold_edges, 3);
  for (double beta : {0.0, 0.4}) {
    SmoothingNormOptions options;
    options.beta = beta;
    options.facet_weights = (test::random_matrix(facets.count(), 1, 17).col(0).array().abs() + 0.5).matrix();
    const SparseMatrix Q = SmoothingNorm(mesh, options).normal_matrix(E);
    Index cancelled = 0, kept_boundary = 0, kept_fold = 0;
    double largest_cancelled = 0.0, largest = 0.0;
    for (Index col = 0; col < Q.cols(); ++col)
      for (SparseMatrix::InnerIterator it(Q, col); it; ++it) {
        largest = std::max(largest, std::abs(it.value()));
        EXPECT_EQ(cancelling->cancels(it.row(), col), cancelling->cancels(col, it.row()));
        if (cancelling->cancels(it.row(), col)) {
          ++cancelled;
          largest_cancelled = std::max(largest_cancelled, std::abs(it.value()));
        } else if ((it.row() ^ col) & 1) {
          const double kept = std::abs(it.value());
          kept_boundary += std::abs(kept - (1.0 - beta) / 4.0) < 1e-13;
          kept_fold += std::abs(kept - (1.0 - beta) / 2.0) < 1e-13;
        }
      }
    EXPECT_LT(largest_cancelled, 1e-15 * largest) << beta;
    // (u_i, v_j), (u_j, v_i) and their transposes.
    EXPECT_EQ(kept_boundary, 4 * boundary_edges) << beta;
    EXPECT_EQ(kept_fold, 4 * fold_edges) << beta;
    EXPECT_GT(cancelled, Q.nonZeros() * 2 / 5) << beta;
  }
  // LARAP's u-v terms (u_y v_x) do not cancel: it names none.
  EXPECT_FALSE(LarapEnergy(mesh).cancelling_couplings());
}

TEST(Asap, LeavingOutTheCancellingCouplingsChangesTheSolutionByRoundOffOnlyAtEveryBeta) {
  const Mesh mesh = folded_grid();
  const AsapEnergy asap(mesh);
  const std::vector<Index> handles = {0, 10, 70, 87};
  Eigen::MatrixXd moved(4, 2);
  moved << 0, 0, 11, 1, -1, 8, 12, 9;
  for (double beta : {0.0, 0.4}) {
    const SmoothingNorm norm(mesh, {beta, {}, false});
    const EnergyMinimizer minimizer(asap, norm, VertexConstraints::hard(handles));
    EXPECT_TRUE(minimizer.problem().leaves_out_cancelling()) << beta;
    const Eigen::MatrixXd x = minimizer.solve(moved).positions;
    // The same problem with every entry kept.
    const QuadraticProblem whole(minimizer.energy_operator(), norm, minimizer.problem().constraints(),
                                 make_linear_solver({}));
    EXPECT_FALSE(whole.leaves_out_cancelling());
    Eigen::MatrixXd hard(8, 1);
    for (int h = 0; h < 4; ++h) hard.middleRows(2 * h, 2) = moved.row(h).transpose();
    const Eigen::MatrixXd u =
        whole.solve(Eigen::MatrixXd::Zero(minimizer.energy_operator().rows(), 1), hard).solution;
    double apart = 0.0;
    for (Index v = 0; v < mesh.vertex_count(); ++v)
      apart = std::max(apart, std::max(std::abs(u(2 * v) - x(v, 0)), std::abs(u(2 * v + 1) - x(v, 1))));
    EXPECT_LT(apart, 1e-11 * 12) << beta;
    // The assembled product holds round-off at the cancelling pairs: what was left out.
    const SparseMatrix& Q = minimizer.problem().normal_matrix();
    const auto cancelling = asap.cancelling_couplings();
    Index round_off = 0;
    for (Index col = 0; col < Q.cols(); ++col)
      for (SparseMatrix::InnerIterator it(Q, col); it; ++it)
        round_off += cancelling->cancels(it.row(), col) && it.value() != 0.0;
    EXPECT_GT(round_off, 0) << beta;
    EXPECT_LT(split_free_fixed(Q, whole.constraints(), cancelling.get()).free_free.nonZeros(),
              split_free_fixed(Q, whole.constraints()).free_free.nonZeros() * 3 / 5)
        << beta;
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

TEST(PlanarPipeline, TheNormOptionsReachW_nWholeFacetWeightsIncluded) {
  // The pipeline's one SmoothingNormOptions goes to W_n as given: facet weights of zero leave
  // (1 - beta) A_n, whose minimiser with hard handles is beta = 0's; weights of one are W_n's.
  const Mesh mesh = test::jittered_grid(8, 6, 4);
  HandleSet handles;
  handles.vertices = {0, 8, 54, 62};
  handles.positions = mesh.vertices(handles.vertices, Eigen::all);
  handles.positions.row(3) += Eigen::RowVector2d(1.0, 2.0);
  PlanarDeformOptions plain;
  const Eigen::MatrixXd unsmoothed = deform_planar(mesh, handles, plain).result.positions;
  PlanarDeformOptions options;
  options.norm.beta = 0.5;
  const Eigen::MatrixXd smoothed = deform_planar(mesh, handles, options).result.positions;
  const Index facets = interior_facets(mesh).count();
  options.norm.facet_weights = Eigen::VectorXd::Ones(facets);
  EXPECT_EQ(deform_planar(mesh, handles, options).result.positions, smoothed);
  options.norm.facet_weights = Eigen::VectorXd::Zero(facets);
  EXPECT_LT((deform_planar(mesh, handles, options).result.positions - unsmoothed).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT((smoothed - unsmoothed).cwiseAbs().maxCoeff(), 1e-3);
  // --beta auto keeps the weights in every trial: with zero weights no beta changes the result.
  const PlanarBetaSearch found = deform_planar_auto_beta(mesh, handles, options);
  EXPECT_LT((found.result.result.positions - unsmoothed).cwiseAbs().maxCoeff(), 1e-10);
  options.norm.facet_weights(0) = -1.0;
  EXPECT_THROW(deform_planar(mesh, handles, options), InvalidArgument);
  options.norm.facet_weights = {};
  options.norm.beta = 1.0;
  EXPECT_THROW(check_norm_options(options.norm), InvalidArgument);
}

}  // namespace
}  // namespace sqe
