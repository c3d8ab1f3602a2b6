// Tikhonov baselines (Fig. 5): each minimises its own combined energy; first-order Tikhonov
// changes a zero-energy solution, energy smoothness does not.
#include <Eigen/Geometry>

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Bar {
  Mesh mesh = planar_grid(32, 4, 8.0, 1.0);
  HandleSet handles;
  Bar() {
    handles.vertices = {0, 4 * 33, 32, 4 * 33 + 32};
    handles.positions.resize(4, 2);
    handles.positions << 0, 0, 0, 1, 5.5, 4.5, 4.5, 4.5;
  }
};

class Tikhonov : public ::testing::TestWithParam<std::string> {};

TEST_P(Tikhonov, MinimisesItsCombinedEnergy) {
  const Bar bar;
  const double beta = 0.25;
  PlanarDeformOptions options;
  options.norm.beta = beta;
  options.regularizer = parse_name<Regularizer>(GetParam());
  const PlanarDeformResult regularised = deform_planar(bar.mesh, bar.handles, options);
  options.regularizer = Regularizer::none;
  const PlanarDeformResult plain = deform_planar(bar.mesh, bar.handles, options);
  ASSERT_TRUE(std::isfinite(regularised.result.extra_energy));
  EXPECT_GT(regularised.result.extra_energy, 0.0);
  EXPECT_EQ(plain.result.extra_energy, 0.0);
  // Combined energy (1-beta) E_P + beta E_R^T of the plain solution, under the same regulariser.
  const AsapEnergy asap(bar.mesh);
  const SmoothingNorm area(bar.mesh);
  const ExtraRows extra = tikhonov_rows(asap, parse_tikhonov(GetParam()), beta);
  const EnergyMinimizer minimizer(asap, area, {bar.handles.vertices, {}, {}}, {}, &extra);
  const MinimizerResult at_plain = minimizer.evaluate(plain.result.positions);
  const double combined_min = (1 - beta) * regularised.result.integral_energy + beta * regularised.result.extra_energy;
  const double combined_plain = (1 - beta) * at_plain.integral_energy + beta * at_plain.extra_energy;
  EXPECT_LE(combined_min, combined_plain * (1 + 1e-12));
  EXPECT_NEAR(at_plain.integral_energy, plain.result.integral_energy, 1e-12 * plain.result.integral_energy);
  // E_P rises: the regulariser pulls away from the plain minimiser of E_P.
  EXPECT_GT(regularised.result.integral_energy, plain.result.integral_energy);
}

INSTANTIATE_TEST_SUITE_P(Variants, Tikhonov,
                         ::testing::Values("tikhonov-u1", "tikhonov-u2", "tikhonov-d1", "tikhonov-d2", "tikhonov-identity"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Tikhonov, FirstOrderChangesAZeroEnergySolutionEnergySmoothnessDoesNot) {
  // Handles moved by one similarity (scale 1.5): plain ASAP reproduces it with zero energy.
  const Bar bar;
  const Eigen::Matrix2d S = 1.5 * Eigen::Rotation2Dd(0.4).toRotationMatrix();
  const Eigen::MatrixXd expected = bar.mesh.vertices * S.transpose();
  HandleSet handles = bar.handles;
  for (int h = 0; h < 4; ++h) handles.positions.row(h) = expected.row(handles.vertices[h]);
  PlanarDeformOptions options;
  options.norm.beta = 0.5;
  options.regularizer = Regularizer::energy_smoothness;
  const PlanarDeformResult ours = deform_planar(bar.mesh, handles, options);
  EXPECT_LT((ours.result.positions - expected).cwiseAbs().maxCoeff(), 1e-10);
  options.regularizer = Regularizer::tikhonov_u1;
  const PlanarDeformResult u1 = deform_planar(bar.mesh, handles, options);
  EXPECT_GT((u1.result.positions - expected).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_GT(u1.result.integral_energy, 1e-6);
}

TEST(Tikhonov, LaplacianVanishesOnLinearFunctionsInTheInterior) {
  const Mesh mesh = test::jittered_grid(6, 5);
  const AsapEnergy asap(mesh);
  const ExtraRows rows = tikhonov_rows(asap, parse_tikhonov("tikhonov-u2"), 0.5);
  EXPECT_DOUBLE_EQ(rows.scale, 1.0);
  Eigen::VectorXd u(2 * mesh.vertex_count());
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    u(2 * v) = 2.0 * mesh.vertices(v, 0) - mesh.vertices(v, 1) + 1.0;
    u(2 * v + 1) = 0.5 * mesh.vertices(v, 1);
  }
  const Eigen::VectorXd lap = rows.rows * u;
  for (Index j = 1; j < 5; ++j)
    for (Index i = 1; i < 6; ++i) {
      const Index v = j * 7 + i;
      EXPECT_NEAR(lap(2 * v), 0.0, 1e-10) << v;
      EXPECT_NEAR(lap(2 * v + 1), 0.0, 1e-10) << v;
    }
  EXPECT_THROW(parse_tikhonov("tikhonov-u3"), InvalidArgument);
  EXPECT_THROW(parse_name<Regularizer>("smoothest"), InvalidArgument);
}

}  // namespace
}  // namespace sqe
