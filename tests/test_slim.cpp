// SLIM (Rabinovich et al. 2017): the symmetric Dirichlet energy and its derivative, the SLIM
// weights and proxy, Tutte starts, the flip-free step bound, and the iteration: no flip after
// any iteration, monotone energy, one symbolic analysis, isometric on a flat disk.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <set>

#include "sqe/apps/parametrization.h"
#include "sqe/apps/slim_parametrization.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/energies/symmetric_dirichlet.h"
#include "sqe/energies/tutte.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

Mesh lifted(Mesh planar) {
  planar.vertices.conservativeResize(Eigen::NoChange, 3);
  planar.vertices.col(2).setZero();
  return planar;
}

/// A jittered grid bent over a bump: non-developable, irregular triangles.
Mesh bumpy_grid() {
  Mesh m = lifted(test::jittered_grid(9, 7, 3));
  for (Index v = 0; v < m.vertex_count(); ++v) {
    const double x = m.vertices(v, 0) - 4.5, y = m.vertices(v, 1) - 3.5;
    m.vertices(v, 2) = 2.0 * std::exp(-(x * x + y * y) / 4.0);
  }
  return m;
}

TEST(SymmetricDirichlet, DensityOfRotationsScalingsAndFlips) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(0.7).toRotationMatrix();
  EXPECT_NEAR(symmetric_dirichlet_density(R), 4.0, 1e-14);
  // diag(2, 1/2): 4 + 1/4 + 1/4 + 4.
  EXPECT_NEAR(symmetric_dirichlet_density(R * Eigen::Vector2d(2.0, 0.5).asDiagonal()), 8.5, 1e-13);
  // The closed form against |J|^2 + |J^-1|^2.
  Eigen::Matrix2d J;
  J << 1.3, 0.4, -0.2, 0.7;
  EXPECT_NEAR(symmetric_dirichlet_density(J), J.squaredNorm() + J.inverse().squaredNorm(), 1e-13);
  Eigen::Matrix2d mirror = Eigen::Matrix2d::Identity();
  mirror(1, 1) = -1.0;
  EXPECT_EQ(symmetric_dirichlet_density(mirror), std::numeric_limits<double>::infinity());
  EXPECT_EQ(symmetric_dirichlet_density(Eigen::Matrix2d::Zero()), std::numeric_limits<double>::infinity());
}

TEST(SymmetricDirichlet, SlimWeightIsSmoothAtOneAndMatchesItsDefinition) {
  EXPECT_NEAR(slim_weight(1.0), 2.0, 1e-15);
  for (double s : {0.3, 0.9, 1.0 + 1e-5, 2.0, 7.0}) {
    const double derivative = 2.0 * s - 2.0 / (s * s * s);  // f'(s), f = s^2 + s^-2
    EXPECT_NEAR(slim_weight(s), std::sqrt(derivative / (2.0 * (s - 1.0))), 1e-9 * slim_weight(s)) << s;
  }
}

TEST(SymmetricDirichlet, DirectionalDerivativeMatchesFiniteDifferences) {
  const Mesh patch = curved_patch(6, 0.5);
  const Eigen::MatrixXd uv = tutte_disk_map(patch, TutteWeights::cotan);
  const SlimProxyEnergy sd(patch, uv);
  const Eigen::MatrixXd direction = 0.01 * test::random_matrix(patch.vertex_count(), 2, 5);
  const double h = 1e-6;
  const double numeric = (sd.energy(uv + h * direction) - sd.energy(uv - h * direction)) / (2.0 * h);
  const double analytic = sd.directional_derivative(uv, direction);
  EXPECT_NEAR(analytic, numeric, 1e-6 * std::abs(analytic));
  EXPECT_NEAR(sd.energy(uv), sd.element_energies(uv).sum(), 1e-12 * sd.energy(uv));
}

TEST(SlimProxy, ResidualIsTheWeightedDistanceToTheClosestRotation) {
  const Mesh surface = bumpy_grid();
  const Eigen::MatrixXd uv = tutte_disk_map(surface, TutteWeights::uniform);
  const SlimProxyEnergy proxy(surface, uv);
  const SmoothingNorm area(surface, {});
  // sqe's assembled proxy at U (E_k(U) = sum A_t |(J_t - R_t) W_t|^2) against the definition,
  // with SVDs taken here independently.
  const MinimizerResult at = evaluate_energy(proxy, area, uv);
  const Eigen::VectorXd A = element_measures(surface);
  double expected = 0.0;
  for (Index t = 0; t < surface.element_count(); ++t) {
    const Eigen::Matrix2d J = proxy.jacobian(t, uv);
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix2d R = svd.matrixU() * svd.matrixV().transpose();
    ASSERT_GT(R.determinant(), 0.0);
    const Eigen::Vector2d s = svd.singularValues();
    const Eigen::Matrix2d W =
        svd.matrixV() * Eigen::Vector2d(slim_weight(s(0)), slim_weight(s(1))).asDiagonal() * svd.matrixV().transpose();
    expected += A(t) * ((J - R) * W).squaredNorm();
  }
  EXPECT_NEAR(at.energy, expected, 1e-10 * expected);
  // Near an isometry the proxy is E_SD's second-order model: on a flat disk mapped onto itself
  // E_k = 0 (W_t = 2 I, R_t = I), and reweighted at a small perturbation U of it E_k(U) =
  // sum A_t |(J_t - R_t) W_t|^2 ~ 4 sum A_t (s - 1)^2 agrees with E_SD(U) - 4 A to first order.
  const Mesh flat = lifted(test::jittered_grid(6, 5, 2));
  const Eigen::MatrixXd identity = flat.vertices.leftCols(2);
  const SmoothingNorm flat_area(flat, {});
  const SlimProxyEnergy at_rest(flat, identity);
  EXPECT_LT(evaluate_energy(at_rest, flat_area, identity).energy, 1e-24);
  for (const double size : {1e-3, 1e-4}) {
    const Eigen::MatrixXd bent = identity + size * test::random_matrix(flat.vertex_count(), 2, 8);
    const SlimProxyEnergy at_bent(flat, bent);
    const double excess = at_bent.energy(bent) - 4.0 * element_measures(flat).sum();
    const double model = evaluate_energy(at_bent, flat_area, bent).energy;
    EXPECT_NEAR(excess, model, 20.0 * size * model) << size;
  }
}

TEST(SlimProxy, RefusesAFlippedMap) {
  const Mesh surface = curved_patch(4, 0.3);
  Eigen::MatrixXd uv = tutte_disk_map(surface, TutteWeights::uniform);
  uv.col(1) *= -1.0;  // every triangle mirrored
  EXPECT_THROW(SlimProxyEnergy(surface, uv), InvalidArgument);
  EXPECT_THROW(SlimProxyEnergy(surface, Eigen::MatrixXd::Zero(3, 2)), InvalidArgument);
}

TEST(Tutte, EmbedsWithTheBoundaryOnACircleOfTheSurfaceArea) {
  for (const Mesh& surface : {curved_patch(8, 0.8), bumpy_grid()}) {
    const double radius = std::sqrt(element_measures(surface).sum() / M_PI);
    const std::vector<Index> loop = boundary_loops(surface)[0];
    for (const TutteWeights weights : {TutteWeights::uniform, TutteWeights::cotan}) {
      const Eigen::MatrixXd uv = tutte_disk_map(surface, weights);
      EXPECT_TRUE(uv_flipped_triangles(surface, uv).empty());
      for (Index v : loop) EXPECT_NEAR(uv.row(v).norm(), radius, 1e-12 * radius);
    }
    // Uniform weights: every interior vertex is the average of its neighbours (Tutte's
    // barycentric condition), checked on the edge graph built here.
    const Eigen::MatrixXd uv = tutte_disk_map(surface, TutteWeights::uniform);
    std::vector<std::set<Index>> neighbours(static_cast<size_t>(surface.vertex_count()));
    for (Index t = 0; t < surface.element_count(); ++t)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (a != b) neighbours[static_cast<size_t>(surface.elements(t, a))].insert(surface.elements(t, b));
    std::vector<bool> on_boundary(static_cast<size_t>(surface.vertex_count()), false);
    for (Index v : loop) on_boundary[static_cast<size_t>(v)] = true;
    for (Index v = 0; v < surface.vertex_count(); ++v) {
      if (on_boundary[static_cast<size_t>(v)]) continue;
      Eigen::RowVector2d mean = Eigen::RowVector2d::Zero();
      for (Index n : neighbours[static_cast<size_t>(v)]) mean += uv.row(n);
      mean /= static_cast<double>(neighbours[static_cast<size_t>(v)].size());
      EXPECT_LT((uv.row(v) - mean).norm(), 1e-10 * radius) << v;
    }
  }
}

TEST(Tutte, CotanWeightsAreClampedPositive) {
  Mesh obtuse;
  obtuse.vertices.resize(3, 3);
  obtuse.vertices << 0, 0, 0, 1, 0, 0, 0.5, 0.1, 0;  // angle at vertex 2 is obtuse
  obtuse.elements.resize(1, 3);
  obtuse.elements << 0, 1, 2;
  const TutteEnergy cotan(obtuse, TutteWeights::cotan);
  EXPECT_NEAR(cotan.edge_weight(0, 2), 0.01 / 2.0, 1e-15);  // cot < 0, clamped
  // Angle at vertex 0: cot = 0.5 / 0.1.
  EXPECT_NEAR(cotan.edge_weight(0, 0), 5.0 / 2.0, 1e-12);
  EXPECT_EQ(TutteEnergy(obtuse, TutteWeights::uniform).edge_weight(0, 1), 1.0);
}

TEST(FlipFreeStep, IsTheFirstRootOfEachTrianglesArea) {
  Mesh triangle;
  triangle.vertices.resize(3, 3);
  triangle.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  triangle.elements.resize(1, 3);
  triangle.elements << 0, 1, 2;
  const Eigen::MatrixXd uv = triangle.vertices.leftCols(2);
  Eigen::MatrixXd direction = Eigen::MatrixXd::Zero(3, 2);
  direction(2, 1) = -2.0;  // area(s) = (1 - 2 s) / 2
  EXPECT_NEAR(max_flip_free_step(triangle, uv, direction), 0.5, 1e-15);
  // Both edges shrink: area(s) = (1 - s)(1 - 3 s) / 2, first root 1/3.
  direction.setZero();
  direction(1, 0) = -1.0;
  direction(2, 1) = -3.0;
  EXPECT_NEAR(max_flip_free_step(triangle, uv, direction), 1.0 / 3.0, 1e-15);
  // Growing, or a rigid rotation's velocity that never reaches zero area: no bound.
  direction = uv;
  EXPECT_EQ(max_flip_free_step(triangle, uv, direction), std::numeric_limits<double>::infinity());
  direction << 0, 0, 0, 1, -1, 0;  // area(s) = (1 + s^2) / 2
  EXPECT_EQ(max_flip_free_step(triangle, uv, direction), std::numeric_limits<double>::infinity());
}

TEST(Slim, NeverFlipsAndLowersTheEnergyEveryIteration) {
  for (const Mesh& surface : {curved_patch(10, 0.8), bumpy_grid()}) {
    for (const TutteWeights weights : {TutteWeights::uniform, TutteWeights::cotan}) {
      const Eigen::MatrixXd start = tutte_disk_map(surface, weights);
      const SmoothingNorm area(surface, {});
      int observed = 0;
      LocalGlobalOptions iteration;
      iteration.tolerance = 1e-10;
      const SlimResult r = minimize_slim(surface, start, 0, area, {}, iteration, [&](int k, const Eigen::MatrixXd& uv, double) {
        EXPECT_EQ(k, ++observed);
        EXPECT_TRUE(uv_flipped_triangles(surface, uv).empty()) << "iteration " << k;
        EXPECT_EQ(uv.row(0), start.row(0));  // the pinned vertex stays
      });
      EXPECT_EQ(r.stop_reason, "tolerance");
      EXPECT_TRUE(r.converged);
      EXPECT_EQ(observed, r.iterations);
      ASSERT_EQ(r.energy_history.size(), static_cast<size_t>(r.iterations) + 1);
      for (size_t k = 1; k < r.energy_history.size(); ++k) EXPECT_LT(r.energy_history[k], r.energy_history[k - 1]);
      EXPECT_GE(r.energy_history.back(), 4.0 * element_measures(surface).sum());
      // The proxy's matrix changes every iteration, its pattern never: one analysis, one
      // numeric factorisation per iteration.
      EXPECT_EQ(r.analyses, 1);
      EXPECT_EQ(r.factorizations, r.iterations);
      for (size_t k = 0; k < r.step_lengths.size(); ++k) EXPECT_LE(r.step_lengths[k], r.step_caps[k]);
      EXPECT_EQ(r.result.energy, r.energy_history.back());
      EXPECT_NEAR(r.result.element_energy.sum(), r.result.energy, 1e-12 * r.result.energy);
    }
  }
}

TEST(Slim, FlatDiskBecomesAnIsometry) {
  const Mesh flat = lifted(test::jittered_grid(8, 6, 7, 0.3));
  ParametrizeOptions options;
  options.method = ParametrizeMethod::slim;
  options.iteration.tolerance = 1e-15;
  options.iteration.max_iterations = 500;
  const ParametrizeResult r = parametrize(flat, nullptr, options);
  EXPECT_TRUE(r.flipped.empty());
  const double area = element_measures(flat).sum();
  EXPECT_NEAR(r.result.energy / area, 4.0, 1e-10);
  EXPECT_NEAR(r.distortion.isometric.max, 1.0, 1e-6);
  EXPECT_NEAR(r.distortion.conformal.max, 1.0, 1e-6);
  EXPECT_NEAR(r.distortion.area.min, 1.0, 1e-6);
  // An isometry of a planar mesh is a rigid motion of it: every edge keeps its length.
  for (Index t = 0; t < flat.element_count(); ++t)
    for (int e = 0; e < 3; ++e) {
      const Index a = flat.elements(t, e), b = flat.elements(t, (e + 1) % 3);
      EXPECT_NEAR((r.uv.row(a) - r.uv.row(b)).norm(), (flat.vertices.row(a) - flat.vertices.row(b)).norm(), 1e-6);
    }
  EXPECT_EQ(r.pins.vertices.size(), 1u);
}

TEST(Slim, ParametrizeTakesOnePinAndRefusesMore) {
  const Mesh patch = curved_patch(6, 0.6);
  ParametrizeOptions options;
  options.method = ParametrizeMethod::slim;
  options.iteration.iterations = 3;
  HandleSet pin;
  pin.vertices = {5};
  pin.positions = Eigen::RowVector2d(10.0, -3.0);
  const ParametrizeResult r = parametrize(patch, &pin, options);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_LT((r.uv.row(5) - pin.positions.row(0)).norm(), 1e-12);
  EXPECT_TRUE(r.flipped.empty());
  HandleSet two = default_pins(patch);
  EXPECT_THROW(parametrize(patch, &two, options), InvalidArgument);
  pin.vertices = {patch.vertex_count()};
  EXPECT_THROW(parametrize(patch, &pin, options), InvalidArgument);
  const Eigen::MatrixXd start = tutte_disk_map(patch, TutteWeights::uniform);
  const SmoothingNorm area(patch, {});
  EXPECT_THROW(minimize_slim(patch, start, -1, area), InvalidArgument);
  EXPECT_THROW(minimize_slim(patch, start.leftCols(1), 0, area), InvalidArgument);
}

TEST(Slim, SmoothedProxyStillNeverFlipsAndIsThreadCountIndependent) {
  const Mesh surface = bumpy_grid();
  ParametrizeOptions options;
  options.method = ParametrizeMethod::slim;
  options.iteration.iterations = 8;
  options.norm.beta = 0.3;
  const ParametrizeResult all = parametrize(surface, nullptr, options);
  EXPECT_TRUE(all.flipped.empty());
  for (size_t k = 1; k < all.energy_history.size(); ++k) EXPECT_LT(all.energy_history[k], all.energy_history[k - 1]);
  ParametrizeResult one;
  {
    const ThreadLimit limit(1);
    one = parametrize(surface, nullptr, options);
  }
  EXPECT_EQ(one.uv, all.uv);
  EXPECT_EQ(one.energy_history, all.energy_history);
}

TEST(Slim, RealDiskStaysFlipFreeEveryIteration) {
  SQE_REQUIRE_DATA_FILE(path, "public/disk_mushroom.off");
  const Mesh disk = read_mesh(path).mesh;
  validate_mesh(disk, path);
  const Eigen::MatrixXd start = tutte_disk_map(disk, TutteWeights::uniform);
  const SmoothingNorm area(disk, {});
  LocalGlobalOptions iteration;
  iteration.iterations = 6;
  const SlimResult r = minimize_slim(disk, start, 0, area, {}, iteration, [&](int k, const Eigen::MatrixXd& uv, double) {
    EXPECT_TRUE(uv_flipped_triangles(disk, uv).empty()) << "iteration " << k;
  });
  EXPECT_EQ(r.iterations, 6);
  for (size_t k = 1; k < r.energy_history.size(); ++k) EXPECT_LT(r.energy_history[k], r.energy_history[k - 1]);
}

}  // namespace
}  // namespace sqe
