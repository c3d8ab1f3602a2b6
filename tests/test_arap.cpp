// Planar ARAP (sec. 5.2): closest rotations, zero energy for rigid motions, monotone energy for
// beta = 0, one factorisation for all iterations.
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "sqe/energies/planar_arap.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/energies/gradient_field.h"
#include "sqe/errors.h"
#include "sqe/local_global.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(ClosestRotation, IsARotationAndFixesReflections) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(0.7).toRotationMatrix();
  Eigen::Matrix2d S;
  S << 2.0, 0.3, 0.3, 0.5;  // symmetric positive definite: F = R S has polar factor R
  EXPECT_LT((closest_rotation(R * S) - R).norm(), 1e-14);
  Eigen::Matrix2d reflection;
  reflection << 1.0, 0.0, 0.0, -0.2;  // an inverted triangle: det < 0
  const Eigen::Matrix2d Q = closest_rotation(reflection);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
  EXPECT_LT((Q * Q.transpose() - Eigen::Matrix2d::Identity()).norm(), 1e-14);
  // Among rotations, the identity is closest to diag(1, -0.2): |F - I|^2 = 1.44 vs |F + I|^2 = 4.64.
  EXPECT_LT((Q - Eigen::Matrix2d::Identity()).norm(), 1e-14);
}

class ArapRigid : public ::testing::TestWithParam<double> {};

TEST_P(ArapRigid, RigidMotionOfTheHandlesMovesTheMeshRigidly) {
  const Mesh mesh = test::jittered_grid(10, 7, 8);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(2.5).toRotationMatrix();
  const Eigen::Vector2d shift(3.0, -1.0);
  const Eigen::MatrixXd expected = (mesh.vertices * R.transpose()).rowwise() + shift.transpose();
  HandleSet handles;
  handles.vertices = {0, 40, 87};
  handles.positions.resize(3, 2);
  for (int h = 0; h < 3; ++h) handles.positions.row(h) = expected.row(handles.vertices[h]);
  PlanarDeformOptions options;
  options.energy = "arap";
  options.norm.beta = GetParam();
  options.iteration.iterations = 5;
  const PlanarDeformResult r = deform_planar(mesh, handles, options);
  EXPECT_LT((r.result.positions - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(r.result.energy, 1e-20);
  EXPECT_NEAR(r.distortion.isometric.max, 1.0, 1e-9);
  // The rest pose itself has zero ARAP energy.
  const PlanarArapEnergy arap(mesh);
  const SmoothingNorm norm(mesh, {GetParam(), {}, false});
  const EnergyMinimizer minimizer(arap, norm, {{0}, {}, {}});
  EXPECT_LT(minimizer.evaluate(mesh.vertices, mesh.vertices).energy, 1e-24);
}

INSTANTIATE_TEST_SUITE_P(Betas, ArapRigid, ::testing::Values(0.0, 0.3, 0.8));

TEST(Arap, EnergyNeverIncreasesForBetaZeroAndFactorisesOnce) {
  const Mesh mesh = planar_grid(40, 5, 8.0, 1.0);
  HandleSet handles;
  handles.vertices = {0, 5 * 41, 40, 5 * 41 + 40};
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 0, 1, 5.5, 4.5, 4.5, 4.5;
  for (const char* init : {"asap", "rest", "larap"}) {
    PlanarDeformOptions options;
    options.energy = "arap";
    options.init = parse_name<ArapStart>(init);
    options.iteration.iterations = 30;
    options.iteration.evaluate_every_iteration = true;  // the whole curve
    const PlanarDeformResult r = deform_planar(mesh, handles, options);
    ASSERT_EQ(r.energy_history.size(), 31u);
    EXPECT_EQ(r.iterations, 30);
    for (size_t k = 1; k < r.energy_history.size(); ++k)
      EXPECT_LE(r.energy_history[k], r.energy_history[k - 1] * (1 + 1e-12)) << init << " step " << k;
    EXPECT_LT(r.energy_history.back(), r.energy_history.front()) << init;
    EXPECT_EQ(r.factorizations, 1) << init;  // every global step is back-substitution only
    // By default a fixed number of steps at beta 0 evaluates the start and the last state only.
    options.iteration.evaluate_every_iteration = false;
    const PlanarDeformResult ends = deform_planar(mesh, handles, options);
    EXPECT_EQ(ends.energy_history_steps, (std::vector<int>{0, 30})) << init;
    EXPECT_EQ(ends.energy_history, (std::vector<double>{r.energy_history.front(), r.energy_history.back()})) << init;
  }
}

/// The four corners of planar_grid(20, 4, ...), pulled apart and sheared.
HandleSet stretched_corners() {
  HandleSet handles;
  handles.vertices = {0, 4 * 21, 20, 4 * 21 + 20};
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 0, 1, 4, 2, 3.2, 2.6;
  return handles;
}

TEST(Arap, IteratesToToleranceWithACap) {
  const Mesh mesh = planar_grid(20, 4, 5.0, 1.0);
  const HandleSet handles = stretched_corners();
  PlanarDeformOptions options;
  options.energy = "arap";
  options.iteration.tolerance = 1e-6;
  const PlanarDeformResult converged = deform_planar(mesh, handles, options);
  EXPECT_TRUE(converged.converged);
  ASSERT_GE(converged.energy_history.size(), 2u);
  const double a = converged.energy_history[converged.energy_history.size() - 2], b = converged.energy_history.back();
  EXPECT_LE(std::abs(a - b), 1e-6 * a);
  options.iteration.max_iterations = 2;
  options.iteration.tolerance = 1e-15;
  const PlanarDeformResult capped = deform_planar(mesh, handles, options);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 2);
  // The state it stopped in is evaluated whole: its energy is the last of the history (the
  // states in between had theirs computed alone), and a fixed run of as many steps ends there too.
  EXPECT_EQ(converged.result.energy, converged.energy_history.back());
  EXPECT_GT(converged.result.variation_energy, 0.0);
  // A tolerance evaluates every step; a fixed number of steps at beta 0 the start and the last.
  EXPECT_EQ(converged.energy_history_steps.size(), static_cast<size_t>(converged.iterations) + 1);
  options.iteration.iterations = converged.iterations;
  const PlanarDeformResult fixed = deform_planar(mesh, handles, options);
  EXPECT_EQ(fixed.result.positions, converged.result.positions);
  EXPECT_EQ(fixed.energy_history, (std::vector<double>{converged.energy_history.front(), converged.energy_history.back()}));
  EXPECT_EQ(fixed.energy_history_steps, (std::vector<int>{0, converged.iterations}));
  EXPECT_EQ(fixed.result.element_energy, converged.result.element_energy);
  options.iteration.evaluate_every_iteration = true;
  EXPECT_EQ(deform_planar(mesh, handles, options).energy_history, converged.energy_history);
}

TEST(Arap, FixedIterationsAtBetaZeroEvaluateTheEndsAndGiveTheSameBits) {
  const Mesh mesh = planar_grid(20, 4, 5.0, 1.0);
  const HandleSet handles = stretched_corners();
  PlanarDeformOptions options;
  options.energy = "arap";
  options.iteration.iterations = 12;
  options.iteration.evaluate_every_iteration = true;
  const PlanarDeformResult every = deform_planar(mesh, handles, options);
  options.iteration.evaluate_every_iteration = false;
  const PlanarDeformResult ends = deform_planar(mesh, handles, options);
  EXPECT_EQ(ends.result.positions, every.result.positions);
  EXPECT_EQ(ends.iterations, 12);
  ASSERT_EQ(ends.energy_history.size(), 2u);
  EXPECT_EQ(ends.energy_history.front(), every.energy_history.front());
  EXPECT_EQ(ends.energy_history.back(), every.energy_history.back());
  EXPECT_EQ(ends.result.element_energy, every.result.element_energy);
  EXPECT_EQ(ends.energy_history_steps, (std::vector<int>{0, 12}));
  // The stopping rule or a callback that reads the objective needs every state's energy.
  options.iteration.iterations = -1;
  EXPECT_EQ(deform_planar(mesh, handles, options).energy_history_steps.size(),
            static_cast<size_t>(deform_planar(mesh, handles, options).iterations) + 1);
  options.iteration.iterations = 12;
  std::vector<double> heard;
  options.iteration.on_iteration = [&](int, double objective) { heard.push_back(objective); };
  const PlanarDeformResult watched = deform_planar(mesh, handles, options);
  EXPECT_EQ(watched.energy_history, every.energy_history);
  EXPECT_EQ(std::vector<double>(every.energy_history.begin() + 1, every.energy_history.end()), heard);
  // A step counter needs none: called once a step, the states in between not evaluated.
  options.iteration.on_iteration = nullptr;
  int counted = 0;
  options.iteration.on_step = [&](int step) { EXPECT_EQ(step, ++counted); };
  EXPECT_EQ(deform_planar(mesh, handles, options).energy_history_steps, (std::vector<int>{0, 12}));
  EXPECT_EQ(counted, 12);
}

}  // namespace
}  // namespace sqe

namespace sqe {
namespace {

TEST(PlanarEnergies, HandlesAtRestGiveTheRestMeshForEveryEnergyAndBeta) {
  const Mesh mesh = test::jittered_grid(8, 6, 3);
  HandleSet handles;
  handles.vertices = {0, 8, 30, 62};
  handles.positions.resize(4, 2);
  for (int h = 0; h < 4; ++h) handles.positions.row(h) = mesh.vertices.row(handles.vertices[h]);
  for (const std::string& energy : planar_deformation_energies())
    for (double beta : {0.0, 0.3, 0.7}) {
      PlanarDeformOptions options;
      options.energy = energy;
      options.norm.beta = beta;
      options.iteration.iterations = 3;
      const PlanarDeformResult r = deform_planar(mesh, handles, options);
      EXPECT_LT((r.result.positions - mesh.vertices).cwiseAbs().maxCoeff(), 1e-11) << energy << " " << beta;
      EXPECT_LT(r.result.energy, 1e-20) << energy << " " << beta;
      EXPECT_TRUE(r.flipped.empty());
    }
}

TEST(Poisson, FitsTheGradientsOfALinearFieldExactlyAndIsWnRegularised) {
  // Target gradients of f(x, y) = (2x - y, x + 3y): zero energy at f for any beta; a jump in the
  // target makes W_n matter.
  const Mesh mesh = test::jittered_grid(6, 5, 2);
  Eigen::Matrix2d A;
  A << 2, 1, -1, 3;  // F = G U: row = axis, column = function
  Eigen::MatrixXd targets(2 * mesh.element_count(), 2);
  for (Index t = 0; t < mesh.element_count(); ++t) targets.middleRows(2 * t, 2) = A;
  const PoissonEnergy poisson(mesh, targets);
  const Eigen::MatrixXd f = mesh.vertices * A;
  for (double beta : {0.0, 0.5}) {
    const SmoothingNorm norm(mesh, {beta, {}, false});
    const EnergyMinimizer minimizer(poisson, norm, {{0}, {}, {}});
    const MinimizerResult r = minimizer.solve(f.row(0));
    ASSERT_TRUE(r.status.success);
    EXPECT_LT((r.positions - f).cwiseAbs().maxCoeff(), 1e-11) << beta;
  }
  for (Index t = 0; t < mesh.element_count(); t += 3) targets.middleRows(2 * t, 2) *= 1.5;
  const PoissonEnergy jumpy(mesh, targets);
  const SmoothingNorm plain(mesh), smooth(mesh, {0.5, {}, false});
  const MinimizerResult a = EnergyMinimizer(jumpy, plain, {{0}, {}, {}}).solve(f.row(0));
  const MinimizerResult b = EnergyMinimizer(jumpy, smooth, {{0}, {}, {}}).solve(f.row(0));
  EXPECT_LT(b.variation_energy, a.variation_energy);
  EXPECT_GT(b.integral_energy, a.integral_energy);
  EXPECT_THROW(PoissonEnergy(mesh, Eigen::MatrixXd::Zero(3, 2)), InvalidArgument);
}

}  // namespace
}  // namespace sqe
