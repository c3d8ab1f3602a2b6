// sqe::references: Ceres on the residual blocks of W_n reproduces the backends' solution of
// quadratic energies written as a ResidualEnergy (coupled ASAP, per-coordinate Poisson), for
// beta = 0 and beta > 0, and its cost is half their energy.
#include <Eigen/Dense>
#include <algorithm>
#include <Eigen/Geometry>

#include "sqe/energies/planar_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"
#include "sqe/local_global.h"
#include "sqe/references/ceres_minimizer.h"
#include "sqe/references/joint_rotation_reference.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/references/surface_arap_reference.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/volume_arap.h"
#include "sqe/mesh_generators.h"
#include "sqe/sparse_products.h"
#include "test_residual_energies.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Per-coordinate Poisson towards a gradient that varies per element: G_t U_t - g_t.
class CeresPoisson final : public ResidualEnergy<CeresPoisson, 2, 3, 2, EnergyForm::per_coordinate> {
 public:
  explicit CeresPoisson(Mesh mesh) : ResidualEnergy(std::move(mesh)), gradients_(mesh_) {}
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 2, 2>& r) const {
    const double s = 0.3 * static_cast<double>(t % 7);
    Eigen::Matrix2d goal;
    goal << 1.0 + s, 0.5, -2.0, 3.0 - s;
    r = gradients_.fixed<2, 3>(t).cast<T>() * U - goal.cast<T>();
  }

 private:
  ElementGradients gradients_;
};

SmoothingNorm norm_of(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

/// The nonlinear reference of planar ARAP, from the library (sqe/references/planar_arap_reference.h).
using CeresPlanarArap = PlanarArapResidual;

struct Agreement {
  double position = 0;  // max |u - u_ref| / bbox diagonal
  double energy = 0;    // |2 cost - energy| / energy
};

template <class E>
Agreement compare_with_ldlt(const E& energy, double beta, const std::vector<Index>& handles,
                            const Eigen::MatrixXd& targets) {
  const Mesh& mesh = energy.mesh();
  const SmoothingNorm norm = norm_of(mesh, beta);
  const VertexConstraints constraints = VertexConstraints::hard(handles);
  const EnergyMinimizer minimizer(energy, norm, constraints, parse_solver_config("ldlt"));
  const MinimizerResult expected = minimizer.solve(targets);
  EXPECT_TRUE(expected.status.success);
  // A quadratic's cost converges to 1e-16 while the positions still move by 1e-8: stop on the
  // step size only.
  CeresOptions options;
  options.function_tolerance = 0;
  options.gradient_tolerance = 0;
  const ReferenceResult ceres =
      minimize_with_ceres(energy, norm, constraints, targets, Eigen::MatrixXd(), mesh.vertices, options);
  EXPECT_TRUE(ceres.converged) << ceres.full_report;
  EXPECT_EQ(ceres.energy, 2 * ceres.cost);
  Agreement a;
  a.position = (ceres.positions - expected.positions).cwiseAbs().maxCoeff() / bounding_box_diagonal(mesh.vertices);
  a.energy = std::abs(ceres.energy - expected.energy) / expected.energy;
  std::cout << "beta " << beta << ": position " << a.position << ", energy " << a.energy << " (" << ceres.iterations
            << " iterations, " << ceres.message << ")\n";
  return a;
}

TEST(CeresReference, ReproducesCoupledAsapWithHardHandles) {
  const Mesh mesh = test::jittered_grid(8, 6, 5);
  const test::ResidualAsap asap(mesh);
  // Two corners held, one interior vertex pulled: a non-trivial deformation.
  const std::vector<Index> handles{0, 8, 3 * 9 + 4};
  Eigen::MatrixXd targets(3, 2);
  targets.row(0) = mesh.vertices.row(0);
  targets.row(1) = mesh.vertices.row(8) + Eigen::RowVector2d(0.5, 1.0);
  targets.row(2) = mesh.vertices.row(3 * 9 + 4) + Eigen::RowVector2d(-1.0, 2.0);
  for (const double beta : {0.0, 0.3}) {
    const Agreement a = compare_with_ldlt(asap, beta, handles, targets);
    EXPECT_LT(a.position, 1e-8) << "beta " << beta;
    EXPECT_LT(a.energy, 1e-8) << "beta " << beta;
  }
}

TEST(CeresReference, ReproducesPerCoordinatePoissonWithHardHandles) {
  const Mesh mesh = test::jittered_grid(7, 5, 11);
  const CeresPoisson poisson(mesh);
  const std::vector<Index> handles{0, 7, 5 * 8 + 3};
  Eigen::MatrixXd targets(3, 2);
  targets << 0.0, 0.0, 3.0, -1.0, 1.0, 4.0;
  for (const double beta : {0.0, 0.3}) {
    const Agreement a = compare_with_ldlt(poisson, beta, handles, targets);
    EXPECT_LT(a.position, 1e-8) << "beta " << beta;
    EXPECT_LT(a.energy, 1e-8) << "beta " << beta;
  }
}

TEST(CeresReference, ClosedFormRotationMatchesClosestRotation) {
  const Mesh mesh = test::jittered_grid(3, 2, 4);
  const CeresPlanarArap arap(mesh);
  const Eigen::MatrixXd U = mesh.vertices * (Eigen::Matrix2d() << 1.3, -0.4, 0.7, -0.9).finished();  // inverts
  const ElementGradients gradients(mesh);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    Eigen::Matrix<double, 3, 2> Ut;
    for (int j = 0; j < 3; ++j) Ut.row(j) = U.row(mesh.elements(t, j));
    Eigen::Matrix2d r;
    arap.residual(t, Ut, Eigen::MatrixXd(), r);
    const Eigen::Matrix2d F = gradients.fixed<2, 3>(t) * Ut;
    EXPECT_LT((r - (F - closest_rotation(F))).cwiseAbs().maxCoeff(), 1e-13) << t;
  }
}

// Local/global ARAP against the Ceres optimum of ||F - R(F)||^2_{W_n}, R(F) the closest rotation.
// beta = 0: local/global converges to it. beta > 0: its fixed point is not a stationary point of
// that energy (the local step fits each R_t alone, but W_n couples neighbouring R_t), so it stops
// above the optimum (measured 1.5e-3 relative on this mesh), never below it.
TEST(CeresReference, LocalGlobalArapReachesTheCeresOptimum) {
  const Mesh mesh = test::jittered_grid(8, 4, 3);
  const PlanarArapEnergy arap(mesh);
  const CeresPlanarArap reference(mesh);
  // Left column held, right column lifted and turned: a bend.
  std::vector<Index> handles;
  for (Index j = 0; j <= 4; ++j) handles.push_back(j * 9), handles.push_back(j * 9 + 8);
  Eigen::MatrixXd targets(static_cast<Index>(handles.size()), 2);
  const double angle = 0.8;
  const Eigen::Matrix2d turn = (Eigen::Matrix2d() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle)).finished();
  for (size_t h = 0; h < handles.size(); ++h) {
    const Eigen::Vector2d p = mesh.vertices.row(handles[h]).transpose();
    targets.row(static_cast<Index>(h)) = (p.x() < 1 ? p : Eigen::Vector2d(turn * p + Eigen::Vector2d(-1.0, 3.0))).transpose();
  }
  for (const double beta : {0.0, 0.2}) {
    const SmoothingNorm norm = norm_of(mesh, beta);
    const VertexConstraints constraints = VertexConstraints::hard(handles);
    const EnergyMinimizer minimizer(arap, norm, constraints, parse_solver_config("ldlt"));
    LocalGlobalOptions iteration;
    iteration.tolerance = 1e-15;
    iteration.max_iterations = 20000;
    const LocalGlobalResult local_global = minimize_local_global(minimizer, mesh.vertices, targets, Eigen::MatrixXd(), iteration);
    const ReferenceResult ceres = minimize_with_ceres(reference, norm, constraints, targets, Eigen::MatrixXd(), mesh.vertices);
    EXPECT_TRUE(ceres.converged) << ceres.full_report;
    const double energy = local_global.result.energy;
    const double gap = (energy - ceres.energy) / ceres.energy;
    const double distance = (local_global.result.positions - ceres.positions).cwiseAbs().maxCoeff() /
                            bounding_box_diagonal(mesh.vertices);
    std::cout << "ARAP beta " << beta << ": local/global " << local_global.iterations << " iterations, energy " << energy
              << "; Ceres " << ceres.iterations << " iterations, energy " << ceres.energy << "; gap " << gap
              << ", distance " << distance << "\n";
    EXPECT_GT(gap, -1e-9) << "local/global went below the Ceres optimum";
    if (beta == 0) {
      EXPECT_LT(gap, 1e-10);
      EXPECT_LT(distance, 1e-6);
    } else {
      EXPECT_LT(gap, 1e-2);
    }
  }
}

TEST(CeresReference, SurfaceResidualIsTheLocalStepsProjectedRotation) {
  const Mesh patch = curved_patch(4, 0.9);
  const SurfaceArapEnergy arap(patch);
  const SurfaceArapResidual reference(patch);
  Eigen::Matrix3d A;
  A << 1.2, -0.3, 0.4, 0.5, 0.9, -0.2, 0.1, 0.3, 1.1;
  const Eigen::MatrixXd U = patch.vertices * A.transpose();
  const ElementGradients gradients(patch);
  LocalMatrix target;
  for (Index t = 0; t < patch.element_count(); ++t) {
    Eigen::Matrix3d Ut;
    for (int j = 0; j < 3; ++j) Ut.row(j) = U.row(patch.elements(t, j));
    Eigen::Matrix3d r;
    reference.residual(t, Ut, Eigen::MatrixXd(), r);
    arap.local_target(t, U, target);
    const Eigen::Matrix3d F = gradients.fixed<3, 3>(t) * Ut;
    EXPECT_LT((r - (F - target)).cwiseAbs().maxCoeff(), 1e-12) << t;
  }
}

// Surface ARAP: local/global reaches the Ceres optimum of ||F - P R(F)||^2_{W_n} at beta 0 and
// never goes below it for beta > 0.
TEST(CeresReference, LocalGlobalSurfaceArapReachesTheCeresOptimum) {
  const Mesh patch = curved_patch(8, 0.6);
  const SurfaceArapEnergy arap(patch);
  const SurfaceArapResidual reference(patch);
  // Two opposite sides held, one of them lifted and turned: a bend of the cap.
  std::vector<Index> handles;
  for (Index j = 0; j <= 8; ++j) handles.push_back(j * 9), handles.push_back(j * 9 + 8);
  Eigen::MatrixXd targets(static_cast<Index>(handles.size()), 3);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (size_t h = 0; h < handles.size(); ++h) {
    const Eigen::Vector3d p = patch.vertices.row(handles[h]).transpose();
    targets.row(static_cast<Index>(h)) = (p.x() < 0 ? p : Eigen::Vector3d(turn * p + Eigen::Vector3d(0, 0, 0.7))).transpose();
  }
  for (const double beta : {0.0, 0.2}) {
    const SmoothingNorm norm = norm_of(patch, beta);
    const VertexConstraints constraints = VertexConstraints::hard(handles);
    const EnergyMinimizer minimizer(arap, norm, constraints, parse_solver_config("ldlt"));
    LocalGlobalOptions iteration;
    iteration.tolerance = 1e-15;
    iteration.max_iterations = 20000;
    const LocalGlobalResult local_global = minimize_local_global(minimizer, patch.vertices, targets, Eigen::MatrixXd(), iteration);
    // The run returns its best step, which for beta > 0 is not where the paper's iteration stalls.
    CeresOptions ceres_options;
    ceres_options.max_iterations = 2000;
    const ReferenceResult ceres = minimize_with_ceres(reference, norm, constraints, targets, Eigen::MatrixXd(),
                                                      local_global.result.positions, ceres_options);
    EXPECT_TRUE(ceres.converged) << ceres.full_report;
    const double gap = (local_global.result.energy - ceres.energy) / ceres.energy;
    const double distance = (local_global.result.positions - ceres.positions).cwiseAbs().maxCoeff() /
                            bounding_box_diagonal(patch.vertices);
    std::cout << "surface ARAP beta " << beta << ": local/global " << local_global.iterations << " iterations, energy "
              << local_global.result.energy << "; Ceres " << ceres.iterations << " iterations, energy " << ceres.energy
              << "; gap " << gap << ", distance " << distance << "\n";
    EXPECT_GT(gap, -1e-9) << "local/global went below the Ceres optimum";
    if (beta == 0) {
      EXPECT_LT(gap, 1e-9);
      EXPECT_LT(distance, 1e-5);
    } else {
      EXPECT_LT(gap, 0.5);
    }
  }
}

/// The coupled local/global run to its tolerance, and J at its end with its own targets.
struct CoupledEnd {
  LocalGlobalResult run;
  Eigen::MatrixXd targets;  // c = E u - r at the end
};

CoupledEnd coupled_to_convergence(const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                                  const Eigen::MatrixXd& targets, LocalStep step = LocalStep::coupled) {
  LocalGlobalOptions iteration;
  iteration.local_step = step;
  iteration.sweeps = 2;
  iteration.tolerance = 1e-14;
  iteration.max_iterations = 20000;
  CoupledEnd end;
  end.run = minimize_local_global(minimizer, start, targets, Eigen::MatrixXd(), iteration);
  end.targets = times(minimizer.energy_operator(), unknowns_from_positions(minimizer.energy(), end.run.result.positions)) -
                end.run.result.residual;
  return end;
}

/// J(u, R) with the rotations as unknowns: the coupled iteration ends where Ceres, started there,
/// finds nothing lower (a stationary point of J), and below the paper's iteration's end.
void expect_stationary_point_of_j(const Energy& energy, const std::vector<Index>& handles, const Eigen::MatrixXd& targets,
                                  const Eigen::MatrixXd& start, double beta, const char* what) {
  const SmoothingNorm norm = norm_of(energy.mesh(), beta);
  const VertexConstraints constraints = VertexConstraints::hard(handles);
  const EnergyMinimizer minimizer(energy, norm, constraints, parse_solver_config("ldlt"));
  const CoupledEnd coupled = coupled_to_convergence(minimizer, start, targets);
  EXPECT_EQ(coupled.run.increases, 0) << what;
  const JointRotationReference joint = minimize_joint_rotations_with_ceres(
      energy, norm, constraints, targets, Eigen::MatrixXd(), coupled.run.result.positions, coupled.targets);
  // Ceres' cost at the start is J at the coupled end, evaluated independently.
  EXPECT_NEAR(joint.result.initial_cost * 2, coupled.run.result.energy, 1e-9 * coupled.run.result.energy) << what;
  const double gap = (coupled.run.result.energy - joint.result.energy) / joint.result.energy;
  EXPECT_LT(gap, 1e-7) << what << " beta " << beta << ": Ceres went lower from the coupled end";
  const CoupledEnd independent = coupled_to_convergence(minimizer, start, targets, LocalStep::independent);
  std::cout << what << " beta " << beta << ": coupled J " << coupled.run.result.energy << " in " << coupled.run.iterations
            << " steps, Ceres from there " << joint.result.energy << " (gap " << gap << "), independent "
            << independent.run.result.energy << " in " << independent.run.iterations << " steps\n";
  EXPECT_LT(coupled.run.result.energy, independent.run.result.energy) << what << " beta " << beta;
}

/// Both ends of jittered_grid(8, 4, ...) held, the right one turned by 1.2 rad and moved: a
/// bend strong enough that the two local steps end apart for beta > 0.
void strongly_bent_strip(const Mesh& mesh, std::vector<Index>& handles, Eigen::MatrixXd& targets) {
  for (Index j = 0; j <= 4; ++j) handles.push_back(j * 9), handles.push_back(j * 9 + 8);
  targets.resize(static_cast<Index>(handles.size()), 2);
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(1.2).toRotationMatrix();
  for (size_t h = 0; h < handles.size(); ++h) {
    const Eigen::Vector2d p = mesh.vertices.row(handles[h]).transpose();
    targets.row(static_cast<Index>(h)) = (p.x() < 1 ? p : Eigen::Vector2d(turn * p + Eigen::Vector2d(-2.0, 4.0))).transpose();
  }
}

/// Started at the optimum of ||F - R(F)||^2_{W_n} (Ceres), the paper's iteration climbs away
/// from it towards its own fixed point for beta > 0: the run returns its best step and says how
/// often the objective rose; the coupled one never rises.
TEST(LocalGlobal, ARisingRunReturnsItsBestStep) {
  const Mesh mesh = test::jittered_grid(8, 4, 3);
  std::vector<Index> handles;
  Eigen::MatrixXd targets;
  strongly_bent_strip(mesh, handles, targets);
  const SmoothingNorm norm = norm_of(mesh, 0.3);
  const VertexConstraints constraints = VertexConstraints::hard(handles);
  const ReferenceResult optimum = minimize_with_ceres(CeresPlanarArap(mesh), norm, constraints, targets, Eigen::MatrixXd(), mesh.vertices);
  ASSERT_TRUE(optimum.converged) << optimum.full_report;
  const PlanarArapEnergy arap(mesh);
  const EnergyMinimizer minimizer(arap, norm, constraints, parse_solver_config("ldlt"));
  LocalGlobalOptions iteration;
  iteration.iterations = 40;
  const LocalGlobalResult paper = minimize_local_global(minimizer, optimum.positions, targets, Eigen::MatrixXd(), iteration);
  const std::vector<double>& history = paper.energy_history;
  EXPECT_NEAR(history.front(), optimum.energy, 1e-9 * optimum.energy);  // the start is the optimum
  EXPECT_GT(paper.increases, 5);
  EXPECT_GT(history.back(), history[1] * 1.001);
  EXPECT_LT(paper.best_step, 40);
  EXPECT_TRUE(paper.returned_best());
  EXPECT_EQ(paper.result.energy, history[static_cast<size_t>(paper.best_step)]);  // the state of that step, evaluated again
  EXPECT_EQ(*std::min_element(history.begin() + 1, history.end()), history[static_cast<size_t>(paper.best_step)]);
  EXPECT_EQ(paper.fitted_objective, paper.result.energy);
  iteration.local_step = LocalStep::coupled;
  const LocalGlobalResult coupled = minimize_local_global(minimizer, optimum.positions, targets, Eigen::MatrixXd(), iteration);
  EXPECT_EQ(coupled.increases, 0);
  EXPECT_EQ(coupled.best_step, 40);
  // J with the run's own rotations ends below the optimum with the rotations eliminated.
  EXPECT_LT(coupled.result.energy, optimum.energy);
}

TEST(JointRotationReference, CoupledPlanarArapEndsAtAStationaryPointOfJ) {
  const Mesh mesh = test::jittered_grid(8, 4, 3);
  std::vector<Index> handles;
  Eigen::MatrixXd targets;
  strongly_bent_strip(mesh, handles, targets);
  const PlanarArapEnergy arap(mesh);
  for (const double beta : {0.1, 0.3}) expect_stationary_point_of_j(arap, handles, targets, mesh.vertices, beta, "planar arap");
}

TEST(JointRotationReference, CoupledSurfaceAndTetArapEndAtAStationaryPointOfJ) {
  const Mesh patch = curved_patch(8, 0.6);
  std::vector<Index> handles;
  for (Index j = 0; j <= 8; ++j) handles.push_back(j * 9), handles.push_back(j * 9 + 8);
  Eigen::MatrixXd targets(static_cast<Index>(handles.size()), 3);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (size_t h = 0; h < handles.size(); ++h) {
    const Eigen::Vector3d p = patch.vertices.row(handles[h]).transpose();
    targets.row(static_cast<Index>(h)) = (p.x() < 0 ? p : Eigen::Vector3d(turn * p + Eigen::Vector3d(0, 0, 0.7))).transpose();
  }
  expect_stationary_point_of_j(SurfaceArapEnergy(patch), handles, targets, patch.vertices, 0.3, "surface arap");

  const Mesh bar = tet_box(4, 1, 1, 2.0, 0.5, 0.5);
  std::vector<Index> ends;
  for (Index v = 0; v < bar.vertex_count(); ++v)
    if (bar.vertices(v, 0) == 0.0 || bar.vertices(v, 0) == 2.0) ends.push_back(v);
  Eigen::MatrixXd end_targets(static_cast<Index>(ends.size()), 3);
  const Eigen::Matrix3d twist = Eigen::AngleAxisd(1.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (size_t h = 0; h < ends.size(); ++h) {
    const Eigen::Vector3d p = bar.vertices.row(ends[h]).transpose();
    const Eigen::Vector3d axis(0, 0.25, 0.25);
    end_targets.row(static_cast<Index>(h)) = (p.x() == 0 ? p : Eigen::Vector3d(twist * (p - axis) + axis - Eigen::Vector3d(0.4, 0, 0))).transpose();
  }
  expect_stationary_point_of_j(VolumeArapEnergy(bar), ends, end_targets, bar.vertices, 0.3, "tet arap");
}

TEST(CeresReference, SoftHandlesAddHalfTheirPenaltyToTheCost) {
  const Mesh mesh = test::jittered_grid(6, 4, 2);
  const test::ResidualAsap asap(mesh);
  const SmoothingNorm norm = norm_of(mesh, 0.2);
  VertexConstraints constraints = VertexConstraints::hard({0, 6});
  constraints.add_soft({2 * 7 + 3}, 10.0);
  Eigen::MatrixXd hard(2, 2), soft(1, 2);
  hard.row(0) = mesh.vertices.row(0);
  hard.row(1) = mesh.vertices.row(6);
  soft.row(0) = mesh.vertices.row(2 * 7 + 3) + Eigen::RowVector2d(0.0, 1.5);
  const EnergyMinimizer minimizer(asap, norm, constraints, parse_solver_config("ldlt"));
  const MinimizerResult expected = minimizer.solve(hard, soft);
  const ReferenceResult ceres = minimize_with_ceres(asap, norm, constraints, hard, soft, mesh.vertices);
  ASSERT_TRUE(ceres.converged) << ceres.full_report;
  EXPECT_LT((ceres.positions - expected.positions).cwiseAbs().maxCoeff() / bounding_box_diagonal(mesh.vertices), 1e-8);
  const double total = expected.energy + minimizer.soft_penalty(expected.positions, soft);
  EXPECT_NEAR(ceres.energy, total, 1e-8 * total);
}

TEST(CeresReference, RefusesBadInputsAndOptions) {
  const Mesh mesh = test::jittered_grid(4, 3, 1);
  const test::ResidualAsap asap(mesh);
  const SmoothingNorm norm = norm_of(mesh, 0.1);
  const SmoothingNorm other = norm_of(test::jittered_grid(5, 3, 1), 0.1);
  const VertexConstraints constraints = VertexConstraints::hard({0, 4});
  const Eigen::MatrixXd hard = mesh.vertices.topRows(2);
  EXPECT_THROW(minimize_with_ceres(asap, other, constraints, hard, Eigen::MatrixXd(), mesh.vertices), InvalidArgument);
  EXPECT_THROW(minimize_with_ceres(asap, norm, constraints, hard.topRows(1), Eigen::MatrixXd(), mesh.vertices),
               InvalidArgument);
  EXPECT_THROW(minimize_with_ceres(asap, norm, VertexConstraints::hard({0, 99}), hard, Eigen::MatrixXd(), mesh.vertices),
               InvalidArgument);
  CeresOptions options;
  options.linear_solver = "BOGUS";
  std::string error;
  EXPECT_FALSE(options.is_valid(&error));
  EXPECT_NE(error.find("linear_solver 'BOGUS'"), std::string::npos) << error;
  EXPECT_THROW(minimize_with_ceres(asap, norm, constraints, hard, Eigen::MatrixXd(), mesh.vertices, options),
               InvalidArgument);
  options = CeresOptions();
  options.threads = 0;
  EXPECT_EQ(options.validate(), "threads must be >= 1, got 0");
}

}  // namespace
}  // namespace sqe
