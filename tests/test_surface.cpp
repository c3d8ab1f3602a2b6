// Surfaces (sec. 5.3, 5.5): LSCM against an independent complex-valued LSCM, invariances,
// ARAP parametrisation, ARAP surface deformation, refusals of non-disk meshes.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "sqe/apps/parametrization.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/lscm.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/mesh_validation.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

Mesh rotated(const Mesh& m, const Eigen::Matrix3d& R, double scale = 1.0) {
  Mesh out = m;
  out.vertices = scale * m.vertices * R.transpose();
  return out;
}

TEST(SurfaceDeformation, BestRigidFitRecoversARigidMotionAndNeverAReflection) {
  const Eigen::MatrixXd points = test::random_matrix(7, 3, 11);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.3, -1.0, 2.0);
  const Eigen::MatrixXd moved = (points * R.transpose()).rowwise() + t.transpose();
  const auto [fitted_R, fitted_t] = best_rigid_fit(points, moved);
  EXPECT_LT((fitted_R - R).norm(), 1e-12);
  EXPECT_LT((fitted_t - t).norm(), 1e-12);
  // Mirrored targets: the best rotation, not the reflection that would fit them exactly.
  Eigen::MatrixXd mirrored = points;
  mirrored.col(2) *= -1.0;
  EXPECT_NEAR(best_rigid_fit(points, mirrored).first.determinant(), 1.0, 1e-12);
}

TEST(SurfaceGradient, IsEquation17) {
  // G_t = [x_j - x_i; x_k - x_i; n_t]^-1 (-1 1 0; -1 0 1; 0 0 0), written out independently.
  const Mesh patch = curved_patch(4, 0.9);
  for (Index t = 0; t < patch.element_count(); ++t) {
    const Eigen::Vector3d xi = patch.vertices.row(patch.elements(t, 0)), xj = patch.vertices.row(patch.elements(t, 1)),
                          xk = patch.vertices.row(patch.elements(t, 2));
    Eigen::Matrix3d M;
    M.row(0) = (xj - xi).transpose();
    M.row(1) = (xk - xi).transpose();
    M.row(2) = (xj - xi).cross(xk - xi).normalized().transpose();
    Eigen::Matrix3d reference;
    reference << -1, 1, 0, -1, 0, 1, 0, 0, 0;
    const Eigen::Matrix3d expected = M.inverse() * reference;
    EXPECT_LT((element_gradient(patch, t) - expected).norm(), 1e-12 * expected.norm()) << t;
    // Gradients lie in the triangle's plane and reproduce linear functions.
    EXPECT_LT((triangle_normal(patch, t).transpose() * element_gradient(patch, t)).norm(), 1e-12);
  }
}

TEST(Lscm, PlanarMeshPinnedAtItsOwnVerticesIsReproduced) {
  Mesh mesh = test::jittered_grid(7, 5, 4);
  mesh.vertices.conservativeResize(Eigen::NoChange, 3);
  mesh.vertices.col(2).setZero();
  HandleSet pins;
  pins.vertices = {3, 40};
  pins.positions.resize(2, 2);
  for (int p = 0; p < 2; ++p) pins.positions.row(p) = mesh.vertices.row(pins.vertices[p]).head<2>();
  for (double beta : {0.0, 0.3, 0.7}) {
    ParametrizeOptions options;
    options.norm.beta = beta;
    const ParametrizeResult r = parametrize(mesh, &pins, options);
    EXPECT_LT((r.uv - mesh.vertices.leftCols(2)).cwiseAbs().maxCoeff(), 1e-11) << beta;
    EXPECT_LT(r.result.energy, 1e-20);
    EXPECT_TRUE(r.flipped.empty());
    options.method = ParametrizeMethod::arap;
    options.iteration.iterations = 3;
    const ParametrizeResult a = parametrize(mesh, &pins, options);
    EXPECT_LT((a.uv - mesh.vertices.leftCols(2)).cwiseAbs().maxCoeff(), 1e-11) << beta;
  }
}

/// Classic LSCM (Levy et al. 2002) in complex form: per triangle with local complex vertex
/// coordinates z_j, the conformality defect dU/dzbar of U = u + i v, integrated by area; pinned
/// vertices fixed. Solved densely, independently of sqe's operators.
Eigen::MatrixXd classic_lscm(const Mesh& mesh, const HandleSet& pins) {
  using C = std::complex<double>;
  const Index V = mesh.vertex_count();
  Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(mesh.element_count(), V);
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Eigen::Vector3d p0 = mesh.vertices.row(mesh.elements(t, 0)), p1 = mesh.vertices.row(mesh.elements(t, 1)),
                          p2 = mesh.vertices.row(mesh.elements(t, 2));
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized(), e1 = (p1 - p0).normalized(), e2 = n.cross(e1);
    const C z[3] = {C(0, 0), C((p1 - p0).dot(e1), (p1 - p0).dot(e2)), C((p2 - p0).dot(e1), (p2 - p0).dot(e2))};
    // U = a z + b zbar + c through the three vertices: b = sum_j U_j (z_{j+1} - z_{j+2}) / den.
    const C den = std::conj(z[0]) * (z[1] - z[2]) + std::conj(z[1]) * (z[2] - z[0]) + std::conj(z[2]) * (z[0] - z[1]);
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int j = 0; j < 3; ++j) rows(t, mesh.elements(t, j)) += std::sqrt(area) * (z[(j + 1) % 3] - z[(j + 2) % 3]) / den;
  }
  // Real least squares in (Re U, Im U) with the pins eliminated.
  Eigen::MatrixXd A(2 * rows.rows(), 2 * V);
  A << rows.real(), -rows.imag(), rows.imag(), rows.real();
  std::vector<bool> pinned(V, false);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * V);
  for (size_t p = 0; p < pins.vertices.size(); ++p) {
    pinned[pins.vertices[p]] = true;
    x(pins.vertices[p]) = pins.positions(static_cast<Index>(p), 0);
    x(V + pins.vertices[p]) = pins.positions(static_cast<Index>(p), 1);
  }
  std::vector<Index> free;
  for (Index k = 0; k < 2 * V; ++k)
    if (!pinned[k % V]) free.push_back(k);
  Eigen::MatrixXd Af(A.rows(), static_cast<Index>(free.size()));
  for (size_t f = 0; f < free.size(); ++f) Af.col(static_cast<Index>(f)) = A.col(free[f]);
  const Eigen::VectorXd rhs = -A * x;
  const Eigen::VectorXd solution = Af.colPivHouseholderQr().solve(rhs);
  for (size_t f = 0; f < free.size(); ++f) x(free[f]) = solution(static_cast<Index>(f));
  Eigen::MatrixXd uv(V, 2);
  uv.col(0) = x.head(V);
  uv.col(1) = x.tail(V);
  return uv;
}

TEST(Lscm, MatchesClassicComplexLscm) {
  const Mesh patch = curved_patch(8, 0.6);
  validate_mesh(patch, "patch");
  const HandleSet pins = default_pins(patch);
  const ParametrizeResult ours = parametrize(patch, &pins, {});
  const Eigen::MatrixXd classic = classic_lscm(patch, pins);
  const double size = (ours.uv.colwise().maxCoeff() - ours.uv.colwise().minCoeff()).norm();
  EXPECT_LT((ours.uv - classic).cwiseAbs().maxCoeff(), 1e-8 * size);
  EXPECT_TRUE(ours.flipped.empty());
  EXPECT_GT(ours.result.energy, 1e-6);  // curved: not conformally flat with these pins... but small
}

TEST(Lscm, CancellingCouplingsAreZeroInTheAssembledProductAndTheBoundaryOnesOneHalf) {
  // (u_i, v_j) of E^T A_n E sums A_t g_i . (n x g_j) = +-1/2 over the triangles of edge ij: zero
  // across interior edges and for i = j, +-1/2 across boundary edges (one triangle).
  const Mesh patch = curved_patch(12, 0.7);
  const LscmEnergy lscm(patch);
  const SparseMatrix Q = SmoothingNorm(patch).normal_matrix(assemble_operator(lscm));
  const auto cancelling = lscm.cancelling_couplings();
  ASSERT_TRUE(cancelling);
  Index cancelled = 0, kept_cross = 0;
  double largest_cancelled = 0.0;
  for (Index col = 0; col < Q.cols(); ++col)
    for (SparseMatrix::InnerIterator it(Q, col); it; ++it) {
      EXPECT_EQ(cancelling->cancels(it.row(), col), cancelling->cancels(col, it.row()));
      if (cancelling->cancels(it.row(), col)) {
        ++cancelled;
        largest_cancelled = std::max(largest_cancelled, std::abs(it.value()));
      } else if ((it.row() ^ col) & 1) {
        ++kept_cross;
        EXPECT_NEAR(std::abs(it.value()), 0.5, 1e-12) << it.row() << ", " << col;
      }
    }
  EXPECT_LT(largest_cancelled, 1e-13);
  const Index boundary_edges = static_cast<Index>(boundary_loops(patch).front().size());
  EXPECT_EQ(kept_cross, 4 * boundary_edges);  // (u_i, v_j), (u_j, v_i) and their transposes
  EXPECT_GT(cancelled, Q.nonZeros() * 2 / 5);
  for (Index i = 0; i < patch.vertex_count(); ++i) {
    EXPECT_FALSE(cancelling->cancels(2 * i, 2 * i));
    EXPECT_TRUE(cancelling->cancels(2 * i, 2 * i + 1));
  }
}

TEST(Lscm, LeavingOutTheCancellingCouplingsChangesTheMapByRoundOffOnly) {
  const Mesh patch = curved_patch(16, 0.8);
  const LscmEnergy lscm(patch);
  const HandleSet pins = default_pins(patch);
  const SmoothingNorm plain(patch);
  const EnergyMinimizer minimizer(lscm, plain, VertexConstraints::hard(pins.vertices));
  EXPECT_TRUE(minimizer.problem().leaves_out_cancelling());
  const Eigen::MatrixXd uv = minimizer.solve(pins.positions).positions;
  // The same problem with every entry kept.
  const QuadraticProblem whole(minimizer.energy_operator(), plain, minimizer.problem().constraints(),
                               make_linear_solver({}));
  EXPECT_FALSE(whole.leaves_out_cancelling());
  Eigen::MatrixXd hard(4, 1);
  for (int p = 0; p < 2; ++p) hard.middleRows(2 * p, 2) = pins.positions.row(p).transpose();
  const Eigen::MatrixXd u = whole.solve(Eigen::MatrixXd::Zero(minimizer.energy_operator().rows(), 1), hard).solution;
  const double size = (uv.colwise().maxCoeff() - uv.colwise().minCoeff()).norm();
  double apart = 0.0;
  for (Index v = 0; v < patch.vertex_count(); ++v)
    apart = std::max(apart, std::max(std::abs(u(2 * v) - uv(v, 0)), std::abs(u(2 * v + 1) - uv(v, 1))));
  EXPECT_LT(apart, 1e-11 * size);
  EXPECT_GT(apart, 0.0);  // the round-off was there, and is gone
  // Half of the factorised block goes.
  const SparseMatrix& Q = minimizer.problem().normal_matrix();
  const auto cancelling = lscm.cancelling_couplings();
  EXPECT_LT(split_free_fixed(Q, whole.constraints(), cancelling.get()).free_free.nonZeros(),
            split_free_fixed(Q, whole.constraints()).free_free.nonZeros() * 3 / 5);
  // beta > 0 or the pattern of beta > 0 kept at beta = 0: nothing cancels, nothing is left out.
  SmoothingNormOptions smoothed;
  smoothed.beta = 0.2;
  const SmoothingNorm regularised(patch, smoothed);
  EXPECT_FALSE(EnergyMinimizer(lscm, regularised, VertexConstraints::hard(pins.vertices)).problem().leaves_out_cancelling());
  SmoothingNormOptions at_zero;
  at_zero.facet_pattern_at_zero = true;
  const SmoothingNorm patterned(patch, at_zero);
  EXPECT_FALSE(EnergyMinimizer(lscm, patterned, VertexConstraints::hard(pins.vertices)).problem().leaves_out_cancelling());
}

TEST(Lscm, RotationAndUniformScalingGiveTheSameMapUpToTheSameSimilarity) {
  const Mesh patch = curved_patch(8, 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (double beta : {0.0, 0.4}) {
    ParametrizeOptions options;
    options.norm.beta = beta;
    options.norm.scale_invariant = beta > 0;  // beta's meaning is tied to the mesh's units otherwise
    const ParametrizeResult base = parametrize(patch, nullptr, options);
    const ParametrizeResult turned = parametrize(rotated(patch, R), nullptr, options);
    const ParametrizeResult grown = parametrize(rotated(patch, R, 2.5), nullptr, options);
    EXPECT_EQ(turned.pins.vertices, base.pins.vertices);
    EXPECT_LT((turned.uv - base.uv).cwiseAbs().maxCoeff(), 1e-10) << beta;
    EXPECT_LT((grown.uv - 2.5 * base.uv).cwiseAbs().maxCoeff(), 1e-9) << beta;
  }
}

TEST(ArapParametrization, UvDeformationGradientIsTheFrameGradientOfTheUvs) {
  // The closed form from the edges against the definition B_t^T G_t U_t (frame, surface
  // gradient), and the distortion's singular values against the SVD of it.
  const Mesh patch = curved_patch(12, 0.8);
  const Eigen::MatrixXd uv = patch.vertices.leftCols(2) + 0.2 * test::random_matrix(patch.vertex_count(), 2, 31u);
  const UvDistortion distortion = uv_distortion(patch, uv);
  for (Index t = 0; t < patch.element_count(); ++t) {
    Eigen::Matrix<double, 3, 2> U;
    for (int j = 0; j < 3; ++j) U.row(j) = uv.row(patch.elements(t, j));
    Eigen::Matrix<double, 3, 4> gradient;
    element_gradient_into(patch, t, gradient);
    const Eigen::Matrix2d expected = triangle_frame(patch, t).transpose() * gradient.leftCols<3>() * U;
    ASSERT_LT((uv_deformation_gradient(patch, t, uv) - expected).norm(), 1e-13 * expected.norm()) << t;
    const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(expected).singularValues();
    ASSERT_NEAR(distortion.conformal_per_element(t), s(0) / s(1), 1e-12 * s(0) / s(1)) << t;
  }
}

TEST(ArapParametrization, LowersTheArapEnergyOfLscmAndDecreasesMonotonically) {
  const Mesh patch = curved_patch(10, 0.8);
  ParametrizeOptions options;
  options.method = ParametrizeMethod::arap;
  options.iteration.iterations = 25;
  options.iteration.evaluate_every_iteration = true;  // the whole curve (by default the ends only at beta 0)
  const ParametrizeResult r = parametrize(patch, nullptr, options);
  ASSERT_EQ(r.energy_history.size(), 26u);
  for (size_t k = 1; k < r.energy_history.size(); ++k) EXPECT_LE(r.energy_history[k], r.energy_history[k - 1] * (1 + 1e-12));
  const ParametrizeResult lscm = parametrize(patch, nullptr, {});
  EXPECT_LT(r.distortion.isometric.mean, lscm.distortion.isometric.mean);
  // ARAP keeps areas closer to the surface's than LSCM does.
  EXPECT_LT(std::abs(r.distortion.area.mean - 1.0), std::abs(lscm.distortion.area.mean - 1.0));
  EXPECT_EQ(r.factorizations, 1);
}

TEST(ArapParametrization, HarmonicStartIsFlipFreeAndReachesTheSameEnergy) {
  const Mesh patch = curved_patch(10, 0.8);
  const SmoothingNorm norm(patch);
  const Eigen::MatrixXd harmonic = harmonic_disk_map(patch, norm, {});
  EXPECT_TRUE(uv_flipped_triangles(patch, harmonic).empty());
  const double radius = std::sqrt(element_measures(patch).sum() / M_PI);
  const auto loops = boundary_loops(patch);
  for (Index v : loops[0]) EXPECT_NEAR(harmonic.row(v).norm(), radius, 1e-12);
  ParametrizeOptions options;
  options.method = ParametrizeMethod::arap;
  options.iteration.iterations = 60;
  const ParametrizeResult from_lscm = parametrize(patch, nullptr, options);
  options.init = ParametrizeStart::harmonic;
  const ParametrizeResult from_harmonic = parametrize(patch, nullptr, options);
  EXPECT_NEAR(from_harmonic.result.energy, from_lscm.result.energy, 0.01 * from_lscm.result.energy);
  EXPECT_TRUE(from_harmonic.flipped.empty());
}

TEST(SurfaceArap, RigidMotionOfAllHandlesIsReproducedForAnyBeta) {
  const Mesh patch = curved_patch(8, 0.7);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(0.5, -2.0, 1.0);
  const Eigen::MatrixXd expected = (patch.vertices * R.transpose()).rowwise() + shift;
  HandleSet hard, soft;
  hard.vertices = {0, 8, 40};  // two corners and an interior vertex
  soft.vertices = {80};
  hard.positions.resize(3, 3);
  soft.positions.resize(1, 3);
  for (int h = 0; h < 3; ++h) hard.positions.row(h) = expected.row(hard.vertices[h]);
  soft.positions.row(0) = expected.row(80);
  for (double beta : {0.0, 0.3, 0.7}) {
    SurfaceDeformOptions options;
    options.norm.beta = beta;
    options.iteration.iterations = 40;
    const SurfaceDeformResult r = deform_surface(patch, hard, soft, options);
    EXPECT_LT((r.result.positions - expected).cwiseAbs().maxCoeff(), 1e-6) << beta;
    EXPECT_LT(r.result.energy, 1e-10) << beta;
  }
}

TEST(SurfaceArap, EnergyDoesNotIncreaseForBetaZero) {
  const Mesh patch = curved_patch(10, 0.5);
  HandleSet hard, soft;
  hard.vertices = {0, 10, 110, 120};  // the corners stay
  hard.positions.resize(4, 3);
  for (int h = 0; h < 4; ++h) hard.positions.row(h) = patch.vertices.row(hard.vertices[h]);
  soft.vertices = {60};  // the centre is pulled up
  soft.positions = patch.vertices.row(60) + Eigen::RowVector3d(0, 0, 0.8);
  SurfaceDeformOptions options;
  options.iteration.iterations = 20;
  options.iteration.evaluate_every_iteration = true;  // the whole curve
  const SurfaceDeformResult r = deform_surface(patch, hard, soft, options);
  ASSERT_EQ(r.energy_history.size(), 21u);
  for (size_t k = 1; k < r.energy_history.size(); ++k) EXPECT_LE(r.energy_history[k], r.energy_history[k - 1] * (1 + 1e-12));
  EXPECT_GT(r.result.positions(60, 2), patch.vertices(60, 2) + 0.5);
  EXPECT_EQ(r.factorizations, 1);
}

TEST(Parametrization, RefusesMeshesThatAreNotDisks) {
  auto message = [](const Mesh& m) {
    try {
      parametrize(m, nullptr, {});
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(uv_sphere(6, 8)).find("the mesh is closed (no boundary), genus 0"), std::string::npos)
      << message(uv_sphere(6, 8));
  EXPECT_NE(message(torus(12, 8)).find("the mesh is closed (no boundary), genus 1"), std::string::npos) << message(torus(12, 8));
  // An annulus: the grid without its middle cell has two boundary loops.
  Mesh annulus = curved_patch(4, 0.2);
  Mesh cut = annulus;
  cut.elements.resize(annulus.element_count() - 2, 3);
  Index k = 0;
  for (Index t = 0; t < annulus.element_count(); ++t)
    if (t / 2 != 4 * 1 + 1 && t / 2 != 9 && (t != 18 && t != 19)) {
      if (k < cut.element_count()) cut.elements.row(k++) = annulus.elements.row(t);
    }
  cut.elements.conservativeResize(k, 3);
  EXPECT_NE(message(cut).find("boundary loops"), std::string::npos) << message(cut);
  EXPECT_THROW(parse_name<ParametrizeMethod>("conformal"), InvalidArgument);  // an enum cannot hold an unknown method
}

TEST(Parametrization, DiskCheckOnTheValidationsFacetsSaysWhatTheCheckAloneSays) {
  auto message = [](auto&& check) {
    try {
      check();
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  Mesh two_components = curved_patch(3, 0.2);
  const Mesh second = curved_patch(3, 0.2);
  two_components.vertices.conservativeResize(2 * second.vertex_count(), 3);
  two_components.vertices.bottomRows(second.vertex_count()) = second.vertices.rowwise() + Eigen::RowVector3d(5, 0, 0);
  two_components.elements.conservativeResize(2 * second.element_count(), 3);
  two_components.elements.bottomRows(second.element_count()) = second.elements.array() + static_cast<int>(second.vertex_count());
  const std::vector<std::pair<Mesh, std::string>> cases = {{curved_patch(6, 0.3), "(accepted)"},
                                                           {uv_sphere(6, 8), "closed (no boundary), genus 0"},
                                                           {torus(12, 8), "closed (no boundary), genus 1"},
                                                           {two_components, "2 connected components"}};
  for (const auto& [m, expected] : cases) {
    const InteriorFacets facets = validated_interior_facets(m, "m.obj");
    const InteriorFacets again = interior_facets(m);
    EXPECT_EQ(facets.vertices, again.vertices);
    EXPECT_EQ(facets.left, again.left);
    EXPECT_EQ(facets.right, again.right);
    const std::string alone = message([&] { check_disk_topology(m, "m.obj"); });
    EXPECT_EQ(message([&] { check_disk_topology(m, facets, "m.obj"); }), alone);
    EXPECT_NE(alone.find(expected), std::string::npos) << alone;
  }
}

}  // namespace
}  // namespace sqe
